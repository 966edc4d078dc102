//! The arm's equivalent serial chain (Sec. IV-B) and its closed-form inverse kinematics (Sec. VI).
//!
//! `g_T^s = g_e^s(R_e^s) g_0^e g_1^0(θ_1) g_2^1(θ_2) g_3^2(θ_3) g_T^3` with `g_0^e = Tz(d_0)`
//! and the modified-DH links of the Sec. IV-B table (the printed `g_{i+1}^i` is Craig's
//! `Rx(α_i) Tx(a_i) Rz(θ_{i+1}) Tz(d_{i+1})`, [`kin_core::dh::DhConvention::Modified`]):
//!
//! | i | a_i | α_i | d_{i+1} | θ_{i+1} |
//! |---|---|---|---|---|
//! | 0 | 0 | -π/2 | 0 | θ_1 (elbow, from d_L1) |
//! | 1 | a_1 | π/2 | d_2 | θ_2 (forearm servo) |
//! | 2 | 0 | -π/2 | 0 | θ_3 (wrist, from d_L3) |
//! | 3 | a_3 | 0 | 0 | 0 (the tool: no joint, its limits are [0, 0]) |
//!
//! The four links are a [`serial_arm_dh::SerialChain`] (the workspace's one serial chain);
//! the shoulder's rotation and `g_0^e` are its base transform, applied here. The printed
//! product `g_T^0 = g_1^0 g_2^1 g_3^2 g_3^2` repeats a factor by OCR error; the last is `g_T^3`.
//! The design angles map to DH angles by `θ_1 = θ_elbow + 180°`, `θ_3 = θ_wrist - 90°`
//! ([`crate::design::ChainDesign`]).
//!
//! ## Inverse kinematics (closed form)
//! The shoulder is spherical, so the goal fixes the wrist centre `p_w = p_T - a_3 R_T x̂` and
//! `|p_w|² = d_0² + a_1² + d_2² + 2 d_0 (d_2 cos θ_1 - a_1 sin θ_1)` gives θ_1 (two roots);
//! then `Q(θ)ᵀ w_e(θ_1) = R_Tᵀ p_w` with `Q = R_3^0` splits into one equation in θ_2 and one in
//! θ_3 (each `a cos + b sin = c`, two roots), paired by the remaining component; finally
//! `R_e^s = R_T Qᵀ`. Up to four solutions; each is verified against the forward chain.

use core::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Rotation3, SVector, Vector3};

use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind, isometry};
use kin_core::input;
use kin_core::rotation::{rot_x, rot_z};
use serial_arm_dh::{JointLimits, SerialChain};

use crate::design::{ChainDesign, MAX_SIZE_MM};
use crate::error::{ArmError, Result};
use crate::revolute::{Interval, MAX_ANGLE_RAD};

/// The joint values of the equivalent serial chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAngles {
    /// `R_e^s`, the shoulder's rotation.
    pub shoulder: Rotation3<f64>,
    /// DH θ_1 (rad), elbow.
    pub theta1: f64,
    /// DH θ_2 (rad), forearm servo.
    pub theta2: f64,
    /// DH θ_3 (rad), wrist.
    pub theta3: f64,
}

impl JointAngles {
    /// Checks that every angle is finite and within ±1e6 rad and the shoulder matrix a rotation
    /// (orthonormal to 1e-9, determinant +1): what a caller-built configuration must satisfy.
    pub fn check(&self) -> Result<()> {
        crate::error::check_rotation("shoulder rotation matrix entries", &self.shoulder)?;
        input::in_range("theta1 (rad)", self.theta1, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        input::in_range("theta2 (rad)", self.theta2, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        input::in_range("theta3 (rad)", self.theta3, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        Ok(())
    }
}

/// Names of the frames [`EquivalentChain::frames`] returns.
pub const FRAME_NAMES: [&str; 6] = ["e", "0", "1", "2", "3", "T"];

fn link(a: f64, alpha: f64, d: f64) -> DhLink {
    DhLink {
        params: DhParams::new(a, alpha, d, 0.0),
        joint: JointKind::Revolute,
        convention: DhConvention::Modified,
    }
}

/// Half-gap (rad) below which the two roots of [`cos_sin_roots`] are taken as the double root.
const DOUBLE_ROOT: f64 = 1e-6;

/// Both solutions in (-π, π] of `a cos x + b sin x = c`, or none.
///
/// The roots are `φ ± acos(c / ρ)`; near a tangency (`|c| ≈ ρ`, roots meeting at `φ` or `φ + π`) the acos loses half the digits
/// (a rounding of 1e-16 in `c / ρ` moves the roots by 1e-8), so roots closer than
/// 2 [`DOUBLE_ROOT`] are returned as the double root, where the equation's residual is
/// `ρ (1 - cos δ) <= ρ 5e-13`.
fn cos_sin_roots(a: f64, b: f64, c: f64) -> Option<[f64; 2]> {
    let rho = a.hypot(b);
    if !(rho >= 1e-12) {
        return None;
    }
    let k = c / rho;
    if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&k) {
        return None;
    }
    let phi = b.atan2(a);
    let d = k.clamp(-1.0, 1.0).acos();
    // The roots meet at φ (c = ρ) or at φ + π (c = -ρ).
    let d = if d < DOUBLE_ROOT {
        0.0
    } else if PI - d < DOUBLE_ROOT {
        PI
    } else {
        d
    };
    Some([kin_core::wrap_to_pi(phi + d), kin_core::wrap_to_pi(phi - d)])
}

/// The representative of `x` (mod 2π) inside `range`, if any.
pub(crate) fn in_range(x: f64, range: Interval) -> Option<f64> {
    let k = ((range[0] - x) / (2.0 * PI)).ceil();
    let y = x + k * 2.0 * PI;
    if y <= range[1] + 1e-12 {
        Some(y.min(range[1]))
    } else if (x + (k - 1.0) * 2.0 * PI - range[0]).abs() < 1e-12 {
        Some(range[0])
    } else {
        None
    }
}

/// The equivalent serial chain: `d_0` and serial-arm-dh's chain of the four modified-DH links.
#[derive(Debug, Clone, PartialEq)]
pub struct EquivalentChain {
    d0: f64,
    chain: SerialChain<4>,
}

impl EquivalentChain {
    /// The chain of a design's constants (checked: finite and within [`MAX_SIZE_MM`]).
    pub fn new(d: &ChainDesign) -> Result<Self> {
        input::positive("chain.d0_mm", d.d0_mm, MAX_SIZE_MM)?;
        input::in_range("chain.a1_mm", d.a1_mm, -MAX_SIZE_MM, MAX_SIZE_MM)?;
        input::positive("chain.d2_mm", d.d2_mm, MAX_SIZE_MM)?;
        input::in_range("chain.a3_mm", d.a3_mm, 0.0, MAX_SIZE_MM)?;
        let links = [
            link(0.0, -FRAC_PI_2, 0.0),
            link(d.a1_mm, FRAC_PI_2, d.d2_mm),
            link(0.0, -FRAC_PI_2, 0.0),
            link(d.a3_mm, 0.0, 0.0),
        ];
        let free = JointLimits { lower: -PI, upper: PI };
        let tool = JointLimits { lower: 0.0, upper: 0.0 };
        let chain =
            SerialChain::new("Suh et al. forearm", links, [free, free, free, tool]).map_err(|_| {
                ArmError::InvalidDesign {
                    field: "chain".into(),
                    value: d.d0_mm,
                    requirement: "serial-arm-dh rejects the chain's DH links",
                }
            })?;
        Ok(Self { d0: d.d0_mm, chain })
    }

    /// `d_0` (mm).
    pub fn d0(&self) -> f64 {
        self.d0
    }

    /// The links `g_1^0, g_2^1, g_3^2, g_T^3` (the last has no joint variable).
    pub fn links(&self) -> &[DhLink; 4] {
        self.chain.link_array()
    }

    /// The serial-arm-dh chain from frame 0 to the tool.
    pub fn serial(&self) -> &SerialChain<4> {
        &self.chain
    }

    fn q(q: &JointAngles) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(q.theta1, q.theta2, q.theta3, 0.0)
    }

    /// `g_0^s = g_e^s Tz(d_0)`.
    fn base(&self, q: &JointAngles) -> Isometry3<f64> {
        isometry(&q.shoulder, &Vector3::zeros()) * Isometry3::translation(0.0, 0.0, self.d0)
    }

    /// Every frame, in s: `g_e^s, g_0^s, g_1^s, g_2^s, g_3^s, g_T^s`, checked as
    /// [`Self::tool`].
    pub fn frames(&self, q: &JointAngles) -> Result<[Isometry3<f64>; 6]> {
        q.check()?;
        let f = self.frames_unchecked(q);
        for g in &f {
            crate::error::finite_output("frame pose", g.translation.vector.as_slice())?;
        }
        Ok(f)
    }

    /// [`Self::frames`] unchecked (NaN in, NaN out).
    pub(crate) fn frames_unchecked(&self, q: &JointAngles) -> [Isometry3<f64>; 6] {
        let ge = isometry(&q.shoulder, &Vector3::zeros());
        let g0 = self.base(q);
        let f = self.chain.forward_unchecked(&Self::q(q));
        let at = |i: usize| g0 * f.frame(i).to_isometry();
        [ge, g0, at(1), at(2), at(3), at(4)]
    }

    /// [`Self::tool`] unchecked.
    pub(crate) fn tool_unchecked(&self, q: &JointAngles) -> Isometry3<f64> {
        self.base(q) * self.chain.end_pose_unchecked(&Self::q(q)).to_isometry()
    }

    /// `g_T^s` (Sec. IV-C), checked: the joints finite and the shoulder a rotation
    /// ([`JointAngles::check`]).
    pub fn tool(&self, q: &JointAngles) -> Result<Isometry3<f64>> {
        q.check()?;
        let g = self.tool_unchecked(q);
        crate::error::finite_output("tool pose", g.translation.vector.as_slice())?;
        Ok(g)
    }

    /// Every joint solution for a goal `g_T^s` whose θ_1 lies in `theta1_range` (rad): the closed
    /// form of the module docs, each verified by the forward chain to 1e-8 mm / rad. An empty
    /// list when the wrist centre is at a reachable distance but no θ_1 of the range fits.
    ///
    /// Errors: a goal that is not finite or beyond [`MAX_SIZE_MM`], a non-finite or crossed
    /// range, a wrist centre too near or too far ([`ArmError::Unreachable`]).
    pub fn inverse(&self, goal: &Isometry3<f64>, theta1_range: Interval) -> Result<Vec<JointAngles>> {
        input::bounded_all("goal translation (mm)", goal.translation.vector.as_slice(), MAX_SIZE_MM)?;
        input::finite_all("goal rotation quaternion", goal.rotation.coords.as_slice())?;
        input::in_range(
            "goal rotation quaternion norm",
            goal.rotation.coords.norm(),
            1.0 - 1e-6,
            1.0 + 1e-6,
        )?;
        input::in_range_at("theta1 range (rad)", 0, theta1_range[0], -4.0 * PI, 4.0 * PI)?;
        input::in_range_at("theta1 range (rad)", 1, theta1_range[1], theta1_range[0], 4.0 * PI)?;
        let rt = goal.rotation.to_rotation_matrix();
        let links = self.links();
        let (a1, d2, a3, d0) = (links[1].params.a, links[1].params.d, links[3].params.a, self.d0);
        let pw = goal.translation.vector - rt * Vector3::x() * a3;
        let rho = a1.hypot(d2);
        let k = (pw.norm_squared() - d0 * d0 - rho * rho) / (2.0 * d0);
        let Some(t1s) = cos_sin_roots(d2, -a1, k) else {
            return Err(ArmError::Unreachable {
                distance_mm: pw.norm(),
                min_mm: (d0 - rho).abs(),
                max_mm: d0 + rho,
            });
        };
        let c = rt.transpose() * pw;
        let mut out: Vec<JointAngles> = Vec::new();
        for t1 in t1s {
            let Some(t1) = in_range(t1, theta1_range) else { continue };
            self.solve_forearm(goal, &rt, &c, t1, &mut out);
        }
        Ok(out)
    }

    /// The (θ_2, θ_3, R_e^s) solutions for one θ_1, verified and appended to `out`.
    fn solve_forearm(
        &self,
        goal: &Isometry3<f64>,
        rt: &Rotation3<f64>,
        c: &Vector3<f64>,
        t1: f64,
        out: &mut Vec<JointAngles>,
    ) {
        let links = self.links();
        let (a1, d2, d0) = (links[1].params.a, links[1].params.d, self.d0);
        let a1m = rot_x(-FRAC_PI_2) * rot_z(t1);
        let (s1, c1) = t1.sin_cos();
        let we = Vector3::new(a1 * c1 + d2 * s1, 0.0, d0 + d2 * c1 - a1 * s1);
        let b = rot_x(-FRAC_PI_2) * (a1m.transpose() * we);
        // θ_2: b_y cos θ_2 - b_x sin θ_2 = c_z; θ_3: c_y cos θ_3 + c_x sin θ_3 = -b_z.
        let (Some(t2s), Some(t3s)) = (cos_sin_roots(b.y, -b.x, c.z), cos_sin_roots(c.y, c.x, -b.z)) else {
            return;
        };
        for t2 in t2s {
            for t3 in t3s {
                let q = a1m * rot_x(FRAC_PI_2) * rot_z(t2) * rot_x(-FRAC_PI_2) * rot_z(t3);
                let shoulder = Rotation3::from_matrix_unchecked(rt.matrix() * q.matrix().transpose());
                let cand = JointAngles { shoulder, theta1: t1, theta2: t2, theta3: t3 };
                let g = self.tool_unchecked(&cand);
                let pos_err = (g.translation.vector - goal.translation.vector).norm();
                // 2 atan2(|v|, |w|) of the relative quaternion: accurate near zero, where
                // `angle_to`'s acos loses half the digits (1e-8 rad of rounding noise).
                let dq = g.rotation.inverse() * goal.rotation;
                let rot_err = 2.0 * dq.imag().norm().atan2(dq.w.abs());
                let dup = out.iter().any(|o| {
                    (o.theta2 - t2).abs() < 1e-9
                        && (o.theta3 - t3).abs() < 1e-9
                        && (o.theta1 - t1).abs() < 1e-9
                });
                if pos_err < 1e-8 * (1.0 + d0) && rot_err < 1e-8 && !dup {
                    out.push(cand);
                }
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::arm::Arm;
    use crate::design::Design;
    use kin_core::so3::random_rotation;

    fn arm() -> Arm {
        Arm::new(&Design::default()).unwrap()
    }

    fn joint_distance(a: &JointAngles, b: &JointAngles) -> f64 {
        crate::arm::joint_distance_unchecked(a, b)
    }

    /// The DH links reproduce the printed `g_{i+1}^i` matrix of Sec. IV-B.
    #[test]
    fn links_are_the_printed_matrix() {
        let (a, alpha, d, t) = (12.0, 0.7, 30.0, -0.4);
        let g = link(a, alpha, d).transform(t).to_homogeneous();
        let (ct, st, ca, sa) = (t.cos(), t.sin(), alpha.cos(), alpha.sin());
        let printed = nalgebra::Matrix4::new(
            ct,
            -st,
            0.0,
            a,
            st * ca,
            ct * ca,
            -sa,
            -d * sa,
            st * sa,
            ct * sa,
            ca,
            d * ca,
            0.0,
            0.0,
            0.0,
            1.0,
        );
        assert!((g - printed).norm() < 1e-12);
    }

    /// The straight arm at DH zero: the forearm continues the upper arm along e's z.
    #[test]
    fn dh_zero_is_the_straight_arm_with_the_hand_bent() {
        let a = arm();
        let q = JointAngles { shoulder: Rotation3::identity(), theta1: 0.0, theta2: 0.0, theta3: -FRAC_PI_2 };
        let f = a.chain().frames_unchecked(&q);
        let wrist = f[4].translation.vector;
        assert!((wrist - Vector3::new(0.0, 0.0, 640.0)).norm() < 1e-9, "{wrist}");
        let tool = f[5].translation.vector;
        assert!((tool - Vector3::new(0.0, 0.0, 740.0)).norm() < 1e-9, "{tool}");
    }

    pub(crate) fn random_joints(i: u64, a: &Arm) -> JointAngles {
        let u = |k: u64| kin_core::so3::SplitMix64::for_index(77 + k, i).next_f64();
        let [elo, ehi] = a.elbow().allowed_hull();
        let [wlo, whi] = a.wrist().range;
        JointAngles {
            shoulder: random_rotation(31, i).to_rotation_matrix(),
            theta1: a.elbow_to_dh(elo + (ehi - elo) * u(1)),
            theta2: -PI + 2.0 * PI * u(2),
            theta3: a.wrist_to_dh(wlo + (whi - wlo) * u(3)),
        }
    }

    /// IK of the chain: every random configuration is among the solutions of its own tool pose,
    /// each solution reproduces the goal.
    #[test]
    fn chain_inverse_is_complete() {
        let a = arm();
        let range = [a.elbow_to_dh(a.elbow().allowed_hull()[0]), a.elbow_to_dh(a.elbow().allowed_hull()[1])];
        for i in 0..500 {
            let q = random_joints(i, &a);
            let goal = a.chain().tool_unchecked(&q);
            let sols = a.chain().inverse(&goal, range).unwrap();
            let best = sols.iter().map(|s| joint_distance(s, &q)).fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8, "config {i}: nearest solution {best} rad away ({} solutions)", sols.len());
        }
    }

    /// With a non-zero a_1 the closed form still holds.
    #[test]
    fn chain_inverse_with_an_offset_forearm() {
        let mut d = Design::default();
        d.chain.a1_mm = 25.0;
        let a = Arm::new(&d).unwrap();
        for i in 0..200 {
            let q = random_joints(i, &a);
            let goal = a.chain().tool_unchecked(&q);
            let sols = a.chain().inverse(&goal, [-PI, PI]).unwrap();
            let best = sols.iter().map(|s| joint_distance(s, &q)).fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8, "config {i}: {best}");
        }
    }

    /// The closed form agrees with a numerical solve: Levenberg-Marquardt on the chain from a
    /// perturbed start converges to one of the closed-form solutions.
    #[test]
    fn chain_inverse_agrees_with_a_numerical_solve() {
        use kin_core::lm::{Bounds, LeastSquares, LmParams, solve};
        use nalgebra::{SVector, Vector6};
        struct Goal<'a>(&'a EquivalentChain, Isometry3<f64>);
        impl LeastSquares<6, 6> for Goal<'_> {
            fn residual(&self, x: &SVector<f64, 6>) -> SVector<f64, 6> {
                let q = JointAngles {
                    shoulder: kin_core::rotation::zyx(x[0], x[1], x[2]),
                    theta1: x[3],
                    theta2: x[4],
                    theta3: x[5],
                };
                let g = self.0.tool_unchecked(&q);
                let dp = g.translation.vector - self.1.translation.vector;
                let dr = (self.1.rotation.inverse() * g.rotation).scaled_axis() * 100.0;
                Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
            }
        }
        let a = arm();
        let truth = kin_core::rotation::EulerZyx::new(0.3, -0.2, 0.4);
        let q = JointAngles { shoulder: truth.to_rotation(), theta1: 1.0, theta2: 0.5, theta3: -1.2 };
        let goal = a.chain().tool_unchecked(&q);
        let x0 = Vector6::new(0.35, -0.25, 0.45, 1.05, 0.45, -1.15);
        let rep = solve(&Goal(a.chain(), goal), &x0, &Bounds::unbounded(), &LmParams::default()).unwrap();
        assert!(rep.converged(1e-9), "{rep:?}");
        let num = JointAngles {
            shoulder: kin_core::rotation::zyx(rep.x[0], rep.x[1], rep.x[2]),
            theta1: rep.x[3],
            theta2: rep.x[4],
            theta3: rep.x[5],
        };
        let sols = a.chain().inverse(&goal, [0.0, PI]).unwrap();
        assert!(sols.iter().any(|s| joint_distance(s, &num) < 1e-7));
    }
}
