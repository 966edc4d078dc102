//! Korayem's 6-DOF model of the human shoulder and elbow as a ready [`SerialChain`].
//!
//! Table 1 and the matrices (3-1) of the paper disagree on a_i and d_i. The matrices are taken
//! as the truth (the reasons, with the checks, are in `docs/errata.md`):
//!
//! | link | α (deg) | a (m) | d (m) | joint |
//! |---|---|---|---|---|
//! | 1 | 90 | 0 | 0 | θ1 (inner shoulder) |
//! | 2 | 0 | a2 = 0.11 | -d2 = 0 | θ2 (inner shoulder) |
//! | 3 | -90 | 0 | 0 | θ3 (outer shoulder) |
//! | 4 | -90 | 0 | 0 | θ4 (outer shoulder) |
//! | 5 | 0 | -a5 = -0.27 | 0 | θ5 (outer shoulder) |
//! | 6 | 0 | -a6 = -0.23 | 0 | θ6 (elbow) |
//!
//! The wrist is the origin of frame 6. Joint ranges are Eq. (4-1) and the base position is
//! Table 2. Lengths are the paper's "shoulder link 0.11 m, upper arm 0.27 m, forearm 0.23 m"; the
//! matrices' d2 is zero because the text puts the shoulder link along x in the reference
//! posture (any d2 would tilt it off x by atan(d2/a2)).

use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::chain::{JointLimits, SerialChain};
use crate::error::{Result, check_positive};
use crate::workspace::Torso;

/// The joint vector of the 6-DOF arm (rad).
pub type Joints = SVector<f64, 6>;

/// Korayem's arm.
pub type KorayemArm = SerialChain<6>;

/// The link lengths of the model (m): the symbols of Eq. (3-1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KorayemGeometry {
    /// a2: the shoulder link (clavicle and scapula), 0.11 m.
    pub shoulder_m: f64,
    /// d2: the offset of link 2 along joint 2's axis (the matrices' `-d2`), 0 m.
    #[serde(default)]
    pub shoulder_offset_m: f64,
    /// a5: the upper arm (humerus), 0.27 m.
    pub upper_arm_m: f64,
    /// a6: the forearm (radius and ulna), 0.23 m.
    pub forearm_m: f64,
}

impl Default for KorayemGeometry {
    /// The paper's lengths (Sec. "Workspace Analysis": 0.11, 0.27 and 0.23 m).
    fn default() -> Self {
        Self { shoulder_m: 0.11, shoulder_offset_m: 0.0, upper_arm_m: 0.27, forearm_m: 0.23 }
    }
}

impl KorayemGeometry {
    /// Checks that the lengths are finite and the three link lengths positive.
    pub fn validate(&self) -> Result<()> {
        check_positive("shoulder link a2 (m)", self.shoulder_m)?;
        check_positive("upper arm a5 (m)", self.upper_arm_m)?;
        check_positive("forearm a6 (m)", self.forearm_m)?;
        kin_core::input::in_range(
            "shoulder offset d2 (m)",
            self.shoulder_offset_m,
            -crate::error::MAX_LENGTH_M,
            crate::error::MAX_LENGTH_M,
        )?;
        Ok(())
    }

    /// The six links of the matrices (3-1).
    pub fn links(&self) -> [DhLink; 6] {
        use core::f64::consts::FRAC_PI_2;
        let l = |a, alpha, d| DhLink {
            params: DhParams::new(a, alpha, d, 0.0),
            joint: JointKind::Revolute,
            convention: DhConvention::Standard,
        };
        [
            l(0.0, FRAC_PI_2, 0.0),
            l(self.shoulder_m, 0.0, -self.shoulder_offset_m),
            l(0.0, -FRAC_PI_2, 0.0),
            l(0.0, -FRAC_PI_2, 0.0),
            l(-self.upper_arm_m, 0.0, 0.0),
            l(-self.forearm_m, 0.0, 0.0),
        ]
    }

    /// The links of Table 1 read literally (a and d as printed: link 2 `a = d2, d = a2`, links 5
    /// and 6 `a = 0, d = -a5, -a6`); kept to show why it is rejected (the elbow would turn the
    /// forearm about its own long axis).
    pub fn table1_as_printed(&self) -> [DhLink; 6] {
        let mut links = self.links();
        links[1].params.a = self.shoulder_offset_m;
        links[1].params.d = self.shoulder_m;
        links[4].params.a = 0.0;
        links[4].params.d = -self.upper_arm_m;
        links[5].params.a = 0.0;
        links[5].params.d = -self.forearm_m;
        links
    }
}

/// The joint ranges of Eq. (4-1) (deg): θ1, θ2 ∈ [-20, 20], θ3, θ4 ∈ [-180, 0], θ5 ∈ [30, 270],
/// θ6 ∈ [0, 140].
pub const RANGES_DEG: [[f64; 2]; 6] =
    [[-20.0, 20.0], [-20.0, 20.0], [-180.0, 0.0], [-180.0, 0.0], [30.0, 270.0], [0.0, 140.0]];

/// The base position of Table 2 (deg): (0, 0, 0, -90, 90, 0).
pub const BASE_POSITION_DEG: [f64; 6] = [0.0, 0.0, 0.0, -90.0, 90.0, 0.0];

/// The base position of Table 2 (rad).
pub fn base_position() -> Joints {
    Joints::from_fn(|i, _| BASE_POSITION_DEG[i].to_radians())
}

/// The joint limits of Eq. (4-1) (rad).
pub fn limits() -> [JointLimits; 6] {
    core::array::from_fn(|i| JointLimits {
        lower: RANGES_DEG[i][0].to_radians(),
        upper: RANGES_DEG[i][1].to_radians(),
    })
}

/// Korayem's arm with the paper's lengths and ranges.
///
/// ```
/// use serial_arm_dh::korayem::{arm, base_position};
/// // In the base position (Table 2) the straight arm points along +z from the shoulder at
/// // (0.11, 0, 0): the wrist is at (0.11, 0, 0.27 + 0.23).
/// let p = arm().end_pose(&base_position()).unwrap().translation;
/// assert!((p - nalgebra::Vector3::new(0.11, 0.0, 0.50)).norm() < 1e-15);
/// ```
pub fn arm() -> KorayemArm {
    // The paper's lengths are positive and finite and its ranges ordered: nothing to check.
    SerialChain::new_trusted("korayem", KorayemGeometry::default().links(), limits())
}

/// Korayem's arm with other lengths and the paper's ranges.
pub fn arm_with(geometry: &KorayemGeometry) -> Result<KorayemArm> {
    geometry.validate()?;
    SerialChain::new("korayem", geometry.links(), limits())
}

/// The directions of the shoulder link (frame 0 to 2), the upper arm (4 to 5) and the forearm
/// (5 to 6) of a chain with Korayem's structure, in the base frame (unnormalised, m).
pub fn link_vectors(chain: &KorayemArm, q: &Joints) -> Result<[nalgebra::Vector3<f64>; 3]> {
    let f = chain.forward(q)?;
    let o = |i| f.frame(i).translation;
    Ok([o(2) - o(0), o(5) - o(4), o(6) - o(5)])
}

/// The body of Korayem's workspace figures, an elliptical cylinder with its axis parallel to z
/// (Sec. "Workspace Analysis": "the body approximated by an elliptical cylinder"; the paper gives
/// no dimensions, so these are this crate's assumption).
///
/// In the arm's base frame (origin at the inner shoulder joint, +x towards the shoulder, +y
/// anterior, +z the direction the arm hangs in the base position): chest half breadth 0.15 m and
/// half depth 0.10 m (adult chest breadth about 0.30 m and depth about 0.20 m), centred 0.025 m
/// medial of the inner shoulder joint and 0.12 m behind it (its front surface 0.02 m behind the
/// joint, so that the shoulder link clears it over the whole θ1, θ2 box), from 0.10 m above the
/// joint (z = -0.10) to 0.60 m below it (z = 0.60, about the seat).
pub fn torso() -> Torso {
    Torso {
        centre_x_m: -0.025,
        centre_y_m: -0.12,
        semi_axis_x_m: 0.15,
        semi_axis_y_m: 0.10,
        z_min_m: -0.10,
        z_max_m: 0.60,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use kin_core::tol;
    use nalgebra::{Matrix4, Vector3};

    fn deg(v: [f64; 6]) -> Joints {
        Joints::from_fn(|i, _| v[i].to_radians())
    }

    /// Whether `v` is parallel (or antiparallel) to the unit axis `e`.
    fn parallel(v: &Vector3<f64>, e: &Vector3<f64>) -> bool {
        v.cross(e).norm() <= 1e-12 * v.norm()
    }

    #[test]
    fn the_chain_reproduces_the_printed_matrices() {
        // Eq. (3-1) as printed, with a2 = 0.11, d2 = 0.05 (to exercise it), a5 = 0.27, a6 = 0.23.
        let g = KorayemGeometry { shoulder_offset_m: 0.05, ..KorayemGeometry::default() };
        let (a2, d2, a5, a6) = (g.shoulder_m, g.shoulder_offset_m, g.upper_arm_m, g.forearm_m);
        let chain = arm_with(&g).unwrap();
        let t = [0.3, -0.2, -1.1, -2.0, 1.7, 0.9];
        let (s, c): (Vec<f64>, Vec<f64>) = t.iter().map(|x: &f64| x.sin_cos()).unzip();
        #[rustfmt::skip]
        let printed = [
            Matrix4::new(c[0], 0.0, s[0], 0.0, s[0], 0.0, -c[0], 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            Matrix4::new(c[1], -s[1], 0.0, a2 * c[1], s[1], c[1], 0.0, a2 * s[1], 0.0, 0.0, 1.0, -d2, 0.0, 0.0, 0.0, 1.0),
            Matrix4::new(c[2], 0.0, -s[2], 0.0, s[2], 0.0, c[2], 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            Matrix4::new(c[3], 0.0, -s[3], 0.0, s[3], 0.0, c[3], 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            Matrix4::new(c[4], -s[4], 0.0, -a5 * c[4], s[4], c[4], 0.0, -a5 * s[4], 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            Matrix4::new(c[5], -s[5], 0.0, -a6 * c[5], s[5], c[5], 0.0, -a6 * s[5], 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        ];
        for (i, m) in printed.iter().enumerate() {
            assert_relative_eq!(chain.links()[i].transform(t[i]).to_homogeneous(), *m, epsilon = tol::EXACT);
        }
        let product = printed.iter().fold(Matrix4::identity(), |acc, m| acc * m);
        assert_relative_eq!(
            chain.end_pose(&Joints::from(t)).unwrap().to_homogeneous(),
            product,
            epsilon = tol::EXACT
        );
    }

    #[test]
    fn link_lengths_are_the_papers_in_every_posture() {
        let chain = arm();
        for k in 0..50 {
            let q = Joints::from_fn(|i, _| (k as f64 * 0.37 + i as f64 * 1.3).sin() * 3.0);
            let [s, u, f] = link_vectors(&chain, &q).unwrap();
            assert_relative_eq!(s.norm(), 0.11, epsilon = tol::EXACT);
            assert_relative_eq!(u.norm(), 0.27, epsilon = tol::EXACT);
            assert_relative_eq!(f.norm(), 0.23, epsilon = tol::EXACT);
        }
    }

    #[test]
    fn base_position_lies_in_the_ranges_and_has_the_stated_axes() {
        let chain = arm();
        let q = base_position();
        chain.check_limits(&q).unwrap();
        let f = chain.forward(&q).unwrap();
        let z = |i: usize| -> Vector3<f64> { f.frame(i).rotation.column(2).into() };
        // "flexion-extension, abduction-adduction (about y), and rotation (about z) ... the
        // elbow flexion-extension (about x)": joints 3..6 turn about z2, z3, z4, z5.
        assert!(parallel(&z(2), &Vector3::y()));
        assert!(parallel(&z(3), &Vector3::z()));
        assert!(parallel(&z(4), &Vector3::x()));
        assert!(parallel(&z(5), &Vector3::x()));
        // Posture: shoulder link along x, upper arm along z, and the forearm continues the
        // upper arm (elbow extended, θ6 = 0): along z, not y.
        let [s, u, fa] = link_vectors(&chain, &q).unwrap();
        assert!(parallel(&s, &Vector3::x()) && s.x > 0.0);
        assert!(parallel(&u, &Vector3::z()) && u.z > 0.0);
        assert!(parallel(&fa, &Vector3::z()) && !parallel(&fa, &Vector3::y()));
    }

    #[test]
    fn the_texts_reference_posture_is_the_base_position_with_the_elbow_at_90_deg() {
        // Shoulder ∥ x, upper arm ∥ z, forearm ∥ y holds at θ = (0, 0, 0, -90, 90, 90) deg,
        // which lies in the ranges (4-1).
        let chain = arm();
        let q = deg([0.0, 0.0, 0.0, -90.0, 90.0, 90.0]);
        chain.check_limits(&q).unwrap();
        let [s, u, f] = link_vectors(&chain, &q).unwrap();
        assert!(parallel(&s, &Vector3::x()) && parallel(&u, &Vector3::z()) && parallel(&f, &Vector3::y()));
    }

    #[test]
    fn the_zero_pose_statement_holds_under_no_reading_of_the_table() {
        // Every reading: each of links 2, 5, 6 has its length in the a or the d slot, with
        // either sign (64 readings). At θ = 0 none has the upper arm along z.
        let g = KorayemGeometry::default();
        let mut holds = 0;
        for slots in 0..8u32 {
            for signs in 0..8u32 {
                let mut links = g.links();
                for (bit, (link, len)) in
                    [(1, g.shoulder_m), (4, g.upper_arm_m), (5, g.forearm_m)].into_iter().enumerate()
                {
                    let sign = if signs >> bit & 1 == 1 { -1.0 } else { 1.0 };
                    let (a, d) = if slots >> bit & 1 == 1 { (0.0, sign * len) } else { (sign * len, 0.0) };
                    links[link].params.a = a;
                    links[link].params.d = d;
                }
                let chain = SerialChain::new("reading", links, limits()).unwrap();
                let [s, u, f] = link_vectors(&chain, &Joints::zeros()).unwrap();
                if parallel(&s, &Vector3::x()) && parallel(&u, &Vector3::z()) && parallel(&f, &Vector3::y()) {
                    holds += 1;
                }
                // The upper arm at θ = 0 lies along x5 = x or z4 = y, never z.
                assert!(!parallel(&u, &Vector3::z()));
            }
        }
        assert_eq!(holds, 0);
        // With the matrices (3-1) the zero pose is the arm stretched along x.
        let [s, u, f] = link_vectors(&arm(), &Joints::zeros()).unwrap();
        assert!(parallel(&s, &Vector3::x()) && parallel(&u, &Vector3::x()) && parallel(&f, &Vector3::x()));
    }

    #[test]
    fn table_1_read_literally_leaves_the_wrist_unmoved_by_joints_5_and_6() {
        let g = KorayemGeometry::default();
        let chain = SerialChain::new("table1", g.table1_as_printed(), limits()).unwrap();
        let q = deg([10.0, -5.0, -40.0, -70.0, 100.0, 60.0]);
        let j = chain.jacobian(&q).unwrap();
        for col in [4, 5] {
            assert!(j.fixed_view::<3, 1>(0, col).norm() < 1e-15, "column {col}");
        }
        // With the matrices both move it.
        let j = arm().jacobian(&q).unwrap();
        assert!(j.fixed_view::<3, 1>(0, 4).norm() > 0.1 && j.fixed_view::<3, 1>(0, 5).norm() > 0.1);
    }

    #[test]
    fn bad_geometry_is_rejected() {
        for g in [
            KorayemGeometry { upper_arm_m: -0.27, ..KorayemGeometry::default() },
            KorayemGeometry { forearm_m: f64::NAN, ..KorayemGeometry::default() },
            KorayemGeometry { shoulder_offset_m: f64::INFINITY, ..KorayemGeometry::default() },
        ] {
            assert!(arm_with(&g).is_err());
        }
        assert_eq!(arm(), arm_with(&KorayemGeometry::default()).unwrap());
    }
}
