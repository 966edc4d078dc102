//! One pose of a scene: every part's shape, its labelled numbers and the parts in collision.

use serde::Serialize;

use super::{MAX_NUMBERS, MAX_PARTS, Result, Shape, count, finite, name};

/// One labelled number of a pose (a length, an angle, a torque).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Number {
    pub(super) name: String,
    pub(super) value: f64,
    pub(super) unit: String,
}

impl Number {
    /// A number: a non-empty name, a finite value, a unit (may be empty for a pure number).
    pub fn new(name_: &str, value: f64, unit: &str) -> Result<Self> {
        let name_ = name("number name", name_, false)?;
        let value = finite(|| format!("number {name_:?}"), value)?;
        Ok(Self { name: name_, value, unit: name("unit", unit, true)? })
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// The unit.
    pub fn unit(&self) -> &str {
        &self.unit
    }
}

/// One pose: a shape per part (the scene's part order), its numbers, and the parts in collision.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pose {
    pub(super) name: String,
    pub(super) shapes: Vec<Shape>,
    pub(super) numbers: Vec<Number>,
    pub(super) colliding: Vec<usize>,
}

impl Pose {
    /// A pose with no part in collision. Errors: an empty or long name, more than
    /// [`MAX_PARTS`] shapes or [`MAX_NUMBERS`] numbers.
    pub fn new(name_: &str, shapes: Vec<Shape>, numbers: Vec<Number>) -> Result<Self> {
        count("pose shapes", shapes.len(), 1, MAX_PARTS)?;
        count("pose numbers", numbers.len(), 0, MAX_NUMBERS)?;
        Ok(Self { name: name("pose name", name_, false)?, shapes, numbers, colliding: Vec::new() })
    }

    /// The same pose with these parts (indices into the scene's parts) flagged as colliding;
    /// checked against the scene's parts by [`Scene::push_pose`](super::Scene::push_pose).
    pub fn with_colliding(mut self, mut parts: Vec<usize>) -> Result<Self> {
        count("colliding parts", parts.len(), 0, MAX_PARTS)?;
        parts.sort_unstable();
        parts.dedup();
        self.colliding = parts;
        Ok(self)
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The shapes, one per part.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// The numbers.
    pub fn numbers(&self) -> &[Number] {
        &self.numbers
    }

    /// The colliding parts (sorted indices).
    pub fn colliding(&self) -> &[usize] {
        &self.colliding
    }
}
