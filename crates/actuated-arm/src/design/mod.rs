//! The arm's design numbers: attachment points, strokes, DH constants and body sizes.
//!
//! [`Design::default`] is the paper's design (Suh, Deacon and Keller, Sec. III-B to III-D and
//! Sec. IV-B); values the paper does not give are chosen here and documented on each field and
//! in `docs/errata.md`. Lengths are in millimetres (the paper's unit), angles in
//! degrees in the file (fields end in `_deg`) and radians inside.
//!
//! A design is a serde type: a file is parsed by the workspace's one design parser,
//! [`workspace_sweep::figure::DesignFile::parse`], and checked by [`Design::validate`]. A file
//! may give only the fields it changes (the rest are the paper's); every table rejects unknown
//! fields:
//!
//! ```
//! use actuated_arm::design::Design;
//! use workspace_sweep::figure::DesignFile;
//! let file = DesignFile { path: "mine.toml".into(), text: "[chain]\nd0_mm = 400.0\n".into() };
//! let d: Design = file.parse().unwrap();
//! d.validate().unwrap();
//! assert_eq!(d.chain.d0_mm, 400.0);
//! assert_eq!(d.shoulder, Design::default().shoulder);
//! let typo = DesignFile { path: "typo.toml".into(), text: "[chain]\nd0_m = 400.0\n".into() };
//! assert!(typo.parse::<Design>().unwrap_err().to_string().contains("d0_m"));
//! ```

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{ArmError, Result};

/// The stroke of a linear actuator: the distance between its two joint centres, retracted and
/// extended (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stroke {
    /// Retracted length (mm).
    pub min_mm: f64,
    /// Extended length (mm).
    pub max_mm: f64,
}

impl Stroke {
    /// The Actuonix 150 mm-throw actuator of Sec. III-C: 197..347 mm.
    pub const ACTUONIX_150: Stroke = Stroke { min_mm: 197.0, max_mm: 347.0 };
    /// The Actuonix 100 mm-throw actuator of Sec. III-D: 147..247 mm.
    pub const ACTUONIX_100: Stroke = Stroke { min_mm: 147.0, max_mm: 247.0 };

    /// Slack (mm) with which a length on a stroke end still counts as inside: lengths computed
    /// back from a pose at a stroke end (Fig. 10's 197 mm) round to a few ulps either side.
    pub const SLACK_MM: f64 = 1e-9;

    /// Whether `length_mm` is inside the stroke (inclusive, with [`Stroke::SLACK_MM`]).
    #[inline]
    pub fn contains(&self, length_mm: f64) -> bool {
        length_mm >= self.min_mm - Self::SLACK_MM && length_mm <= self.max_mm + Self::SLACK_MM
    }

    /// Checks a length against the stroke; the error names the actuator.
    pub fn check(&self, actuator: &'static str, length_mm: f64) -> Result<f64> {
        if self.contains(length_mm) {
            Ok(length_mm)
        } else {
            Err(ArmError::OutOfStroke { actuator, length_mm, min_mm: self.min_mm, max_mm: self.max_mm })
        }
    }
}

/// The shoulder: three linear actuators (the deltoids) between a base and a platform turning
/// about the spherical joint at the origin (Sec. III-B, the table of attachment points).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShoulderDesign {
    /// `r_i^s`: base attachment points in the shoulder frame s (mm).
    pub base_mm: [Vector3<f64>; 3],
    /// `r_i^e`: platform attachment points in the elbow frame e (mm).
    pub platform_mm: [Vector3<f64>; 3],
    /// Stroke of the three shoulder actuators. The paper gives none; we take the Actuonix
    /// 150 mm-throw (197..347 mm), the only actuator whose range contains both simulation cases
    /// (286, 197, 197) and (260, 260, 260) mm, with 197 = "the minimum" of Sec. V-A.
    pub stroke: Stroke,
}

/// One linear actuator driving a revolute joint (the 3-bar linkage of Sec. III-C): it joins
/// `fixed_mm` on the proximal link to `moving_mm` on the distal link, both in the joint's plane,
/// relative to the joint axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveDesign {
    /// Attachment on the proximal link (`r^e` of the elbow, `r_3^f` of the wrist), (x, y) mm.
    pub fixed_mm: Vector2<f64>,
    /// Attachment on the distal link (`r^f` of the elbow, `r_3^h` of the wrist), (x, y) mm.
    pub moving_mm: Vector2<f64>,
    /// The actuator's stroke.
    pub stroke: Stroke,
}

/// The elbow: two actuators (biceps L1 and triceps L2) on one revolute joint (Sec. III-C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ElbowDesign {
    /// L1 (`r_1^e`, `r_1^f`), the actuator the forward kinematics reads.
    pub l1: DriveDesign,
    /// L2 (`r_2^e`, `r_2^f`), overconstrained: its length follows from L1's.
    pub l2: DriveDesign,
    /// The joint's mechanical range θ (deg) before the strokes cut it: the paper's goal
    /// `-180° <= θ <= -45°` (Sec. III-C; -180° is the straight arm).
    pub range_deg: [f64; 2],
}

/// The wrist's flexion joint driven by L3 (Sec. III-D).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WristDesign {
    /// L3 (`r_3^f`, `r_3^h`).
    pub l3: DriveDesign,
    /// The joint's mechanical range θ (deg): the paper's `-90° <= θ <= 45°` (Sec. III-D). The
    /// stroke alone would allow 343° (see `docs/errata.md`), so the range is a
    /// design input here, not a result.
    pub range_deg: [f64; 2],
}

/// The constants of the equivalent serial chain (Sec. IV-B table, Sec. IV-C's `g_0^e`), which
/// the paper does not give numerically; the defaults are chosen from its dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ChainDesign {
    /// `d_0`: shoulder centre to elbow axis along e's z (mm). 360 mm puts L1's upper joint
    /// (270 mm above the elbow) 12.7 mm above the shoulder platform (77.3 mm).
    pub d0_mm: f64,
    /// `a_1`: offset of the forearm axis from the elbow axis (mm). 0: every elbow and forearm
    /// attachment point is symmetric about the bone's centre line x = 0.
    pub a1_mm: f64,
    /// `d_2`: elbow axis to wrist axis along the forearm (mm). 280 mm puts L3's forearm joint
    /// (200 mm before the wrist) 80 mm past the elbow, beyond L1's forearm joint (76.2 mm).
    pub d2_mm: f64,
    /// `a_3`: wrist axis to the tool point along the hand (mm), a palm-centre distance.
    pub a3_mm: f64,
    /// DH `θ_1 = θ_elbow + offset`: 180° (the design angle -180° is the straight arm, DH 0).
    pub elbow_offset_deg: f64,
    /// DH `θ_3 = θ_wrist + offset`: -90° (the hand lies along the forearm at θ_wrist = 0, while
    /// the DH tool axis x_3 is perpendicular to the forearm at θ_3 = 0).
    pub wrist_offset_deg: f64,
    /// Range of the forearm servo θ_2 (deg).
    pub servo_range_deg: [f64; 2],
}

/// Sizes of the bodies that collide in the shoulder (Sec. V-A, Fig. 11), modelled as capsules,
/// balls and discs. The paper gives none; the defaults are explained per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyDesign {
    /// Diameter of an actuator's capsule (mm): 20 mm, between the Actuonix L16's 18 and 24 mm
    /// body sides.
    pub actuator_diameter_mm: f64,
    /// Length at each end of an actuator taken by its rod-end joint and not part of the capsule
    /// (mm).
    pub rod_end_mm: f64,
    /// Diameter of the central spherical joint's ball (mm).
    pub ball_diameter_mm: f64,
    /// Diameter of the posts joining the ball to the base and to the platform (mm).
    pub post_diameter_mm: f64,
    /// Diameter of the upper arm above the platform (mm).
    pub upper_arm_diameter_mm: f64,
    /// Length of upper arm modelled above the platform (mm).
    pub upper_arm_length_mm: f64,
    /// Radius of the platform plate (mm): 45 mm covers the 35 mm attachment circle and the
    /// rod-end brackets.
    pub platform_radius_mm: f64,
    /// Radius of the base plate (mm): 215 mm covers the 200 mm attachment circle.
    pub base_radius_mm: f64,
    /// Distance of each plate's face from the plane of its joint centres, away from the
    /// spherical joint (mm): the rod-end brackets' standoff.
    pub plate_standoff_mm: f64,
    /// Thickness of both plates (mm).
    pub plate_thickness_mm: f64,
}

/// The whole arm's design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    /// Shoulder actuators.
    pub shoulder: ShoulderDesign,
    /// Elbow actuators.
    pub elbow: ElbowDesign,
    /// Wrist actuator.
    pub wrist: WristDesign,
    /// Serial-chain constants.
    pub chain: ChainDesign,
    /// Collision bodies.
    pub bodies: BodyDesign,
}

impl Default for ShoulderDesign {
    /// The table of Sec. III-B: base points on a 200 mm circle at z = -77.3 mm, platform points
    /// on a 35 mm circle at z = +77.3 mm, both at 0°, 120°, 240°.
    fn default() -> Self {
        Self {
            base_mm: [
                Vector3::new(200.0, 0.0, -77.3),
                Vector3::new(-100.0, 173.2051, -77.3),
                Vector3::new(-100.0, -173.2051, -77.3),
            ],
            platform_mm: [
                Vector3::new(35.0, 0.0, 77.3),
                Vector3::new(-17.5, 30.3109, 77.3),
                Vector3::new(-17.5, -30.3109, 77.3),
            ],
            stroke: Stroke::ACTUONIX_150,
        }
    }
}

impl Default for ElbowDesign {
    /// The table of Sec. III-C with the Actuonix 150 mm-throw actuator on both.
    fn default() -> Self {
        Self {
            l1: DriveDesign {
                fixed_mm: Vector2::new(31.75, 270.0),
                moving_mm: Vector2::new(-31.75, 76.2),
                stroke: Stroke::ACTUONIX_150,
            },
            l2: DriveDesign {
                fixed_mm: Vector2::new(-31.75, 235.0),
                moving_mm: Vector2::new(0.0, -38.1),
                stroke: Stroke::ACTUONIX_150,
            },
            range_deg: [-180.0, -45.0],
        }
    }
}

impl Default for WristDesign {
    /// The table of Sec. III-D with the Actuonix 100 mm-throw actuator.
    fn default() -> Self {
        Self {
            l3: DriveDesign {
                fixed_mm: Vector2::new(31.75, -200.0),
                moving_mm: Vector2::new(31.75, -31.75),
                stroke: Stroke::ACTUONIX_100,
            },
            range_deg: [-90.0, 45.0],
        }
    }
}

impl Default for ChainDesign {
    fn default() -> Self {
        Self {
            d0_mm: 360.0,
            a1_mm: 0.0,
            d2_mm: 280.0,
            a3_mm: 100.0,
            elbow_offset_deg: 180.0,
            wrist_offset_deg: -90.0,
            servo_range_deg: [-180.0, 180.0],
        }
    }
}

impl Default for BodyDesign {
    fn default() -> Self {
        Self {
            actuator_diameter_mm: 20.0,
            rod_end_mm: 15.0,
            ball_diameter_mm: 30.0,
            post_diameter_mm: 16.0,
            upper_arm_diameter_mm: 25.0,
            upper_arm_length_mm: 200.0,
            platform_radius_mm: 45.0,
            base_radius_mm: 215.0,
            plate_standoff_mm: 15.0,
            plate_thickness_mm: 6.0,
        }
    }
}

impl Default for Design {
    /// The paper's design.
    fn default() -> Self {
        Self {
            shoulder: ShoulderDesign::default(),
            elbow: ElbowDesign::default(),
            wrist: WristDesign::default(),
            chain: ChainDesign::default(),
            bodies: BodyDesign::default(),
        }
    }
}

/// Largest magnitude of any design length (mm): 1 km, far beyond an arm, small enough that
/// squared lengths and the eighth-degree univariate of the shoulder stay finite.
pub const MAX_SIZE_MM: f64 = 1e6;

/// Largest magnitude of a design angle (deg): two turns either way.
pub const MAX_ANGLE_DEG: f64 = 720.0;

mod validate;
