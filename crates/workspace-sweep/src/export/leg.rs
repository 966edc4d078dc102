//! The telescopic leg of both closed-loop models: a housing on a ball joint at its base anchor
//! and a rod on a slide joint along the housing's axis, its tip a site that an
//! `equality connect` ties to the moving body.
//!
//! Frames: the housing body sits at the anchor with its local z along the leg's neutral
//! direction (the shortest rotation from z, [`super::mjcf::z_to`]); the rod body sits on that axis
//! at the neutral length, and the slide joint's `ref` is the neutral length, so **the slide's
//! joint value is the leg length** (anchor to tip) in the model's unit. A pose sets the ball
//! joint to `z_to(neutral)ᵀ z_to(current)` ([`Leg::qpos`]) and the slide to the length.
//!
//! Inertias: housing and rod are uniform solid cylinders of the leg's density
//! ([`super::mjcf::cylinder_inertial`]), the housing from the anchor outwards, the rod from the tip
//! inwards. A telescopic leg spins freely about its own axis (a ball at one end, a point
//! contact at the other); the spin carries no load and the cylinders' axial inertia keeps it
//! well-posed.

use nalgebra::{Rotation3, Vector3};

use super::ExportError;
use super::mjcf::{arr, capsule, cylinder_inertial, quat, site, z_to};
use super::xml::Element;

/// One telescopic leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// Name prefix: bodies `{name}_housing`, `{name}_rod`, joints `{name}_ball`, `{name}_slide`,
    /// the tip site `{name}_tip`.
    pub name: String,
    /// The ball joint's centre, parent-body coordinates.
    pub anchor: Vector3<f64>,
    /// The leg vector (anchor to tip) at the model's default configuration, parent coordinates.
    pub neutral: Vector3<f64>,
    /// The slide joint's range (leg lengths).
    pub range: (f64, f64),
    /// Housing and rod length (each at most the shortest leg, so the rod never pokes through
    /// the ball).
    pub part_length: f64,
    /// Housing radius; the rod is 0.6 of it.
    pub radius: f64,
    /// Density of both parts (kg per unit³).
    pub density: f64,
    /// The slide's armature: the actuator's reflected drive inertia (kg).
    pub armature: f64,
}

/// The names of a leg's parts.
impl Leg {
    /// The housing body's name.
    pub fn housing(&self) -> String {
        format!("{}_housing", self.name)
    }
    /// The rod body's name.
    pub fn rod(&self) -> String {
        format!("{}_rod", self.name)
    }
    /// The ball joint's name.
    pub fn ball(&self) -> String {
        format!("{}_ball", self.name)
    }
    /// The slide joint's name (its value is the leg length).
    pub fn slide(&self) -> String {
        format!("{}_slide", self.name)
    }
    /// The tip site's name.
    pub fn tip(&self) -> String {
        format!("{}_tip", self.name)
    }

    /// The housing's rotation at the default configuration (parent axes).
    pub fn neutral_frame(&self) -> Result<Rotation3<f64>, ExportError> {
        z_to(&self.neutral)
    }

    /// The housing body with its rod.
    pub fn body(&self) -> Result<Element, ExportError> {
        let frame = self.neutral_frame()?;
        let length = self.neutral.norm();
        let (r_h, r_r) = (self.radius, 0.6 * self.radius);
        let l = self.part_length;
        let (h_inertial, _) = cylinder_inertial(self.density, r_h, l, [0.0, 0.0, 0.5 * l]);
        let (r_inertial, _) = cylinder_inertial(self.density, r_r, l, [0.0, 0.0, -0.5 * l]);
        let rod = Element::new("body")
            .attr("name", self.rod())
            .nums("pos", &[0.0, 0.0, length])
            .child(r_inertial)
            .child(
                Element::new("joint")
                    .attr("name", self.slide())
                    .attr("type", "slide")
                    .attr("axis", "0 0 1")
                    .num("ref", length)
                    .nums("range", &[self.range.0, self.range.1])
                    .num("armature", self.armature),
            )
            .child(capsule(
                &format!("{}_rod", self.name),
                [0.0, 0.0, -l],
                [0.0, 0.0, 0.0],
                r_r,
                "0.75 0.75 0.8 1",
            ))
            .child(site(&self.tip(), [0.0, 0.0, 0.0], 0.5 * r_r));
        Ok(Element::new("body")
            .attr("name", self.housing())
            .nums("pos", &arr(&self.anchor))
            .nums("quat", &quat(&frame))
            .child(h_inertial)
            .child(Element::new("joint").attr("name", self.ball()).attr("type", "ball"))
            .child(capsule(
                &format!("{}_housing", self.name),
                [0.0, 0.0, 0.0],
                [0.0, 0.0, l],
                r_h,
                "0.3 0.4 0.6 1",
            ))
            .child(rod))
    }

    /// The joint values that put the tip at `anchor + vector` (parent coordinates): the ball
    /// joint's quaternion `[w, x, y, z]` and the slide's value (the length).
    pub fn qpos(&self, vector: &Vector3<f64>) -> Result<([f64; 4], f64), ExportError> {
        let turn = self.neutral_frame()?.inverse() * z_to(vector)?;
        Ok((quat(&turn), vector.norm()))
    }

    /// The equality constraint closing the loop: the tip on `site` of the moving body.
    pub fn closure(&self, site: &str) -> Element {
        Element::new("connect")
            .attr("name", format!("{}_closure", self.name))
            .attr("site1", self.tip())
            .attr("site2", site)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leg() -> Leg {
        Leg {
            name: "leg1".into(),
            anchor: Vector3::new(0.1, 0.0, 0.0),
            neutral: Vector3::new(0.0, 0.1, 1.0),
            range: (0.8, 1.2),
            part_length: 0.7,
            radius: 0.02,
            density: 1000.0,
            armature: 0.05,
        }
    }

    #[test]
    fn qpos_turns_the_neutral_axis_onto_the_leg() {
        let leg = leg();
        let v = Vector3::new(0.2, -0.1, 0.9);
        let (q, len) = leg.qpos(&v).unwrap();
        let ball =
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        let axis = leg.neutral_frame().unwrap() * (ball * Vector3::z());
        assert!((axis * len - v).norm() < 1e-15);
        // At the neutral vector the ball is the identity.
        let (q0, l0) = leg.qpos(&leg.neutral).unwrap();
        assert!((q0[0] - 1.0).abs() < 1e-15 && (l0 - leg.neutral.norm()).abs() < 1e-15);
    }

    #[test]
    fn body_names_follow_the_prefix() {
        let b = leg().body().unwrap();
        let names: Vec<_> = b.descendants().iter().filter_map(|e| e.get("name")).map(str::to_owned).collect();
        for n in ["leg1_housing", "leg1_ball", "leg1_rod", "leg1_slide", "leg1_tip"] {
            assert!(names.iter().any(|x| x == n), "{n} in {names:?}");
        }
    }
}
