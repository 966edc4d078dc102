//! [`Design::validate`] and the checks of each part: every number finite and within
//! [`MAX_SIZE_MM`] / [`MAX_ANGLE_DEG`], sizes positive, strokes and ranges ordered.

use kin_core::input;

use super::*;
use crate::error::{ArmError, Result};

fn check_range_deg(name: &'static str, field: &str, r: [f64; 2]) -> Result<()> {
    input::in_range_at(name, 0, r[0], -MAX_ANGLE_DEG, MAX_ANGLE_DEG)?;
    input::in_range_at(name, 1, r[1], -MAX_ANGLE_DEG, MAX_ANGLE_DEG)?;
    if !(r[1] > r[0]) {
        return Err(ArmError::InvalidDesign {
            field: format!("{field}[1]"),
            value: r[1],
            requirement: "must exceed the lower end",
        });
    }
    if !(r[1] - r[0] <= 360.0) {
        return Err(ArmError::InvalidDesign {
            field: format!("{field}[1]"),
            value: r[1],
            requirement: "the range must span at most 360 deg",
        });
    }
    Ok(())
}

/// The names a drive's numbers carry in messages.
struct DriveNames {
    field: &'static str,
    fixed: &'static str,
    moving: &'static str,
    stroke: [&'static str; 2],
}

impl Stroke {
    fn validate(&self, names: [&'static str; 2], field: &str) -> Result<()> {
        input::positive(names[0], self.min_mm, MAX_SIZE_MM)?;
        input::positive(names[1], self.max_mm, MAX_SIZE_MM)?;
        if !(self.max_mm > self.min_mm) {
            return Err(ArmError::InvalidDesign {
                field: format!("{field}.max_mm"),
                value: self.max_mm,
                requirement: "must exceed min_mm",
            });
        }
        Ok(())
    }
}

impl DriveDesign {
    fn validate(&self, n: &DriveNames) -> Result<()> {
        for (name, key, v) in [(n.fixed, "fixed_mm", self.fixed_mm), (n.moving, "moving_mm", self.moving_mm)]
        {
            input::bounded_all(name, v.as_slice(), MAX_SIZE_MM)?;
            if !(v.norm() > 1e-9) {
                return Err(ArmError::InvalidDesign {
                    field: format!("{}.{key}", n.field),
                    value: v.norm(),
                    requirement: "must not lie on the joint axis (distance > 1e-9 mm)",
                });
            }
        }
        self.stroke.validate(n.stroke, &format!("{}.stroke", n.field))
    }
}

impl DriveDesign {
    /// Checks a drive on its own (attachments and stroke), naming it `name` (`"L1"`, ...).
    pub(crate) fn validate_as(&self, name: &'static str) -> Result<()> {
        let n = match name {
            "L1" => drive(
                "elbow.l1",
                "elbow.l1.fixed_mm (mm)",
                "elbow.l1.moving_mm (mm)",
                "elbow.l1.stroke.min_mm",
                "elbow.l1.stroke.max_mm",
            ),
            "L2" => drive(
                "elbow.l2",
                "elbow.l2.fixed_mm (mm)",
                "elbow.l2.moving_mm (mm)",
                "elbow.l2.stroke.min_mm",
                "elbow.l2.stroke.max_mm",
            ),
            "L3" => drive(
                "wrist.l3",
                "wrist.l3.fixed_mm (mm)",
                "wrist.l3.moving_mm (mm)",
                "wrist.l3.stroke.min_mm",
                "wrist.l3.stroke.max_mm",
            ),
            _ => drive(name, "fixed_mm (mm)", "moving_mm (mm)", "stroke.min_mm", "stroke.max_mm"),
        };
        self.validate(&n)
    }
}

impl ShoulderDesign {
    /// Checks the shoulder's numbers (see [`Design::validate`]).
    pub fn validate(&self) -> Result<()> {
        for (name, field, pts) in [
            ("shoulder.base_mm (mm; entry 3 i + k is point i, axis k)", "shoulder.base_mm", &self.base_mm),
            (
                "shoulder.platform_mm (mm; entry 3 i + k is point i, axis k)",
                "shoulder.platform_mm",
                &self.platform_mm,
            ),
        ] {
            for (i, p) in pts.iter().enumerate() {
                for (k, x) in p.iter().enumerate() {
                    input::in_range_at(name, 3 * i + k, *x, -MAX_SIZE_MM, MAX_SIZE_MM)?;
                }
                if !(p.norm() > 1e-9) {
                    return Err(ArmError::InvalidDesign {
                        field: format!("{field}[{i}]"),
                        value: p.norm(),
                        requirement: "must not be the spherical joint's centre (distance > 1e-9 mm)",
                    });
                }
            }
            for i in 0..3 {
                for j in i + 1..3 {
                    let gap = (pts[i] - pts[j]).norm();
                    if !(gap >= 1e-6) {
                        return Err(ArmError::InvalidDesign {
                            field: format!("{field}[{j}]"),
                            value: gap,
                            requirement: "attachment points must be distinct (distance to another > 1e-6 mm)",
                        });
                    }
                }
            }
        }
        self.stroke.validate(["shoulder.stroke.min_mm", "shoulder.stroke.max_mm"], "shoulder.stroke")
    }
}

fn drive(
    field: &'static str,
    fixed: &'static str,
    moving: &'static str,
    min: &'static str,
    max: &'static str,
) -> DriveNames {
    DriveNames { field, fixed, moving, stroke: [min, max] }
}

impl ElbowDesign {
    /// Checks the elbow's numbers (see [`Design::validate`]).
    pub fn validate(&self) -> Result<()> {
        self.l1.validate_as("L1")?;
        self.l2.validate_as("L2")?;
        check_range_deg("elbow.range_deg", "elbow.range_deg", self.range_deg)
    }
}

impl WristDesign {
    /// Checks the wrist's numbers (see [`Design::validate`]).
    pub fn validate(&self) -> Result<()> {
        self.l3.validate_as("L3")?;
        check_range_deg("wrist.range_deg", "wrist.range_deg", self.range_deg)
    }
}

impl ChainDesign {
    /// Checks the chain's numbers (see [`Design::validate`]).
    pub fn validate(&self) -> Result<()> {
        input::positive("chain.d0_mm", self.d0_mm, MAX_SIZE_MM)?;
        input::in_range("chain.a1_mm", self.a1_mm, -MAX_SIZE_MM, MAX_SIZE_MM)?;
        input::positive("chain.d2_mm", self.d2_mm, MAX_SIZE_MM)?;
        input::in_range("chain.a3_mm", self.a3_mm, 0.0, MAX_SIZE_MM)?;
        input::in_range("chain.elbow_offset_deg", self.elbow_offset_deg, -MAX_ANGLE_DEG, MAX_ANGLE_DEG)?;
        input::in_range("chain.wrist_offset_deg", self.wrist_offset_deg, -MAX_ANGLE_DEG, MAX_ANGLE_DEG)?;
        check_range_deg("chain.servo_range_deg", "chain.servo_range_deg", self.servo_range_deg)
    }
}

impl BodyDesign {
    /// Checks the body sizes: each finite, in `[0, MAX_SIZE_MM]`.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("bodies.actuator_diameter_mm", self.actuator_diameter_mm),
            ("bodies.rod_end_mm", self.rod_end_mm),
            ("bodies.ball_diameter_mm", self.ball_diameter_mm),
            ("bodies.post_diameter_mm", self.post_diameter_mm),
            ("bodies.upper_arm_diameter_mm", self.upper_arm_diameter_mm),
            ("bodies.upper_arm_length_mm", self.upper_arm_length_mm),
            ("bodies.platform_radius_mm", self.platform_radius_mm),
            ("bodies.base_radius_mm", self.base_radius_mm),
            ("bodies.plate_standoff_mm", self.plate_standoff_mm),
            ("bodies.plate_thickness_mm", self.plate_thickness_mm),
        ] {
            input::in_range(name, v, 0.0, MAX_SIZE_MM)?;
        }
        Ok(())
    }
}

impl Design {
    /// Checks every number: finite and within [`MAX_SIZE_MM`] / [`MAX_ANGLE_DEG`], sizes
    /// positive, strokes ordered, ranges ordered and at most a turn, attachment points off the
    /// rotation centre and the three legs distinct.
    ///
    /// ```
    /// let mut d = actuated_arm::design::Design::default();
    /// d.shoulder.stroke.max_mm = 100.0;
    /// let msg = d.validate().unwrap_err().to_string();
    /// assert!(msg.contains("shoulder.stroke.max_mm = 100"), "{msg}");
    /// ```
    pub fn validate(&self) -> Result<()> {
        self.shoulder.validate()?;
        self.elbow.validate()?;
        self.wrist.validate()?;
        self.chain.validate()?;
        self.bodies.validate()
    }
}
