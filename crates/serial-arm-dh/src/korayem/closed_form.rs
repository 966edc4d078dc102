//! Korayem's geometric inverse kinematics, Eqs. (3-3)-(3-11): every branch of the joints that
//! put the wrist frame at a given pose, with the printed garbles corrected (the checks are the
//! tests below and `docs/errata.md`).

use nalgebra::Vector3;

use super::model::{Joints, KorayemGeometry, limits};
use crate::chain::Pose;
use crate::error::Result;
use crate::inverse::{check_pose, wrap_into_range};

/// One branch of Korayem's closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormBranch {
    /// The joints, each wrapped into its Eq. (4-1) range where a multiple of 2π allows, else to
    /// (-π, π].
    pub joints: Joints,
    /// Sign taken in Eq. (3-4) (θ6), Eq. (3-5) (θ1) and for S4 (θ4).
    pub signs: [i8; 3],
    /// Whether every joint lies within the ranges (4-1).
    pub within_limits: bool,
}

/// θ6 from Eq. (3-4), as printed: `θ6 = 2 atan((L2 ± √(L2² - L3² + L1²)) / (L3 - L1))` with
/// `L1 = 2 a5 (p·n + a6)`, `L2 = 2 a5 p·t`, `L3 = |p + a6 n|² + a5² - a2² - d2²`: the elbow
/// angle that puts the shoulder centre at its distance √(a2² + d2²) from the origin. Evaluated
/// as `2 atan2(num, den)` (the same angle modulo 2π, and defined when `L3 = L1`). `None` when
/// the discriminant is negative (the wrist is out of reach for this orientation).
pub(crate) fn theta6_eq_3_4(g: &KorayemGeometry, target: &Pose) -> Option<[f64; 2]> {
    let (a2, d2, a5, a6) = (g.shoulder_m, g.shoulder_offset_m, g.upper_arm_m, g.forearm_m);
    let (p, n, t) = frame_vectors(target);
    let l1 = 2.0 * a5 * (p.dot(&n) + a6);
    let l2 = 2.0 * a5 * p.dot(&t);
    let l3 = (p + n * a6).norm_squared() + a5 * a5 - a2 * a2 - d2 * d2;
    let disc = l2 * l2 - l3 * l3 + l1 * l1;
    let scale = l1 * l1 + l2 * l2;
    if disc < -1e-12 * scale {
        return None;
    }
    let root = disc.max(0.0).sqrt();
    Some([2.0 * (l2 + root).atan2(l3 - l1), 2.0 * (l2 - root).atan2(l3 - l1)])
}

/// The wrist frame's n, t (first two columns) and p of Eq. (3-3).
fn frame_vectors(target: &Pose) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    (target.translation, target.rotation.column(0).into(), target.rotation.column(1).into())
}

/// The outer-shoulder centre `o2 = p + a6 n + a5 (C6 n - S6 t)` (the quantities F = o2x and
/// E = -o2y of Eq. (3-5) and the numerators of C2, S2), for a given θ6.
pub(crate) fn shoulder_centre(g: &KorayemGeometry, target: &Pose, theta6: f64) -> Vector3<f64> {
    let (p, n, t) = frame_vectors(target);
    let (s6, c6) = theta6.sin_cos();
    p + n * g.forearm_m + (n * c6 - t * s6) * g.upper_arm_m
}

/// θ1 from Eq. (3-5) corrected: `θ1 = 2 atan((-F ± √(F² + E² - d2²)) / (d2 - E))`, the roots of
/// `F S1 + E C1 + d2 = 0` (the print has `d2` for `d2²` under the root). `None` if the shoulder
/// centre is closer to joint 1's axis than d2.
pub(crate) fn theta1_eq_3_5(g: &KorayemGeometry, o2: &Vector3<f64>) -> Option<[f64; 2]> {
    let d2 = g.shoulder_offset_m;
    let (f, e) = (o2.x, -o2.y);
    let disc = f * f + e * e - d2 * d2;
    if disc < -1e-12 * (f * f + e * e) {
        return None;
    }
    let root = disc.max(0.0).sqrt();
    Some([2.0 * (-f + root).atan2(d2 - e), 2.0 * (-f - root).atan2(d2 - e)])
}

/// θ2 from Eq. (3-6), `θ2 = atan2(S2, C2)` with `S2 = o2z / a2` as printed and
/// `C2 = (C1 o2x + S1 o2y) / a2` (the print's `C2 = (o2y - d2 C1) / (a6 S1)` has a6 for a2 and is
/// singular at θ1 = 0, the middle of its range; this is the same quantity without the division).
pub(crate) fn theta2_eq_3_6(g: &KorayemGeometry, o2: &Vector3<f64>, theta1: f64) -> f64 {
    let (s1, c1) = theta1.sin_cos();
    (o2.z / g.shoulder_m).atan2((c1 * o2.x + s1 * o2.y) / g.shoulder_m)
}

/// Korayem's geometric inverse kinematics (Eqs. (3-4)-(3-11), with the corrections documented
/// on each step and in the errata): every real branch, up to 8 (two θ6 from Eq. (3-4), two θ1
/// from Eq. (3-5), two signs of S4). Branches at the singularity S4 = 0 (joints 3 and 5
/// aligned, θ3 and θ5 + θ6 not separable) are omitted; the numerical solver handles those.
///
/// ```
/// use serial_arm_dh::korayem::{self, closed_form::closed_form};
/// let arm = korayem::arm();
/// let q = nalgebra::SVector::<f64, 6>::from([0.1, -0.2, -1.0, -1.2, 2.0, 0.8]);
/// let pose = arm.end_pose(&q).unwrap();
/// let branches = closed_form(&korayem::KorayemGeometry::default(), &pose).unwrap();
/// assert!(branches.iter().any(|b| (b.joints - q).norm() < 1e-9));
/// ```
pub fn closed_form(g: &KorayemGeometry, target: &Pose) -> Result<Vec<ClosedFormBranch>> {
    g.validate()?;
    check_pose(target)?;
    let b: Vector3<f64> = target.rotation.column(2).into();
    let (_, n, t) = frame_vectors(target);
    let mut out = Vec::with_capacity(8);
    let Some(th6s) = theta6_eq_3_4(g, target) else { return Ok(out) };
    for (i6, &th6) in th6s.iter().enumerate() {
        let o2 = shoulder_centre(g, target, th6);
        let Some(th1s) = theta1_eq_3_5(g, &o2) else { continue };
        for (i1, &th1) in th1s.iter().enumerate() {
            let (s1, c1) = th1.sin_cos();
            let th2 = theta2_eq_3_6(g, &o2, th1);
            let (s2, c2) = th2.sin_cos();
            // S4² from the printed expression (correct), C4 from T_4^1(3,3) = -C4 (correct).
            let s4_sq = s1 * s1 * (n.x * n.x + t.x * t.x) + c1 * c1 * (n.y * n.y + t.y * t.y)
                - 2.0 * c1 * s1 * (n.x * n.y + t.x * t.y);
            let c4 = c1 * b.y - s1 * b.x;
            for (i4, sign) in [1.0, -1.0].into_iter().enumerate() {
                let s4 = sign * s4_sq.max(0.0).sqrt();
                if s4.abs() < 1e-9 {
                    continue;
                }
                let th4 = s4.atan2(c4);
                // Eq. (3-8) corrected: cos(θ5 + θ6) = (C1 ny - S1 nx) / S4 (the print has ny
                // twice and a6 / a6), and sin(θ5 + θ6) = (S1 tx - C1 ty) / S4 from the same row of
                // T_6^1, so that atan2 fixes the sign the printed arccos loses.
                let th56 = ((s1 * t.x - c1 * t.y) / s4).atan2((c1 * n.y - s1 * n.x) / s4);
                let th5 = th56 - th6;
                // Eqs. (3-9)-(3-11), as printed.
                let c3 = -(b.x * c1 * c2 + b.y * c2 * s1 + b.z * s2) / s4;
                let s3 = -(b.z * c2 - b.x * c1 * s2 - b.y * s1 * s2) / s4;
                let th3 = s3.atan2(c3);
                let raw = [th1, th2, th3, th4, th5, th6];
                let mut joints = Joints::zeros();
                let mut within = true;
                for k in 0..6 {
                    let (v, ok) = wrap_into_range(raw[k], limits()[k])?;
                    joints[k] = v;
                    within &= ok;
                }
                out.push(ClosedFormBranch {
                    joints,
                    signs: [sign_of(i6), sign_of(i1), sign_of(i4)],
                    within_limits: within,
                });
            }
        }
    }
    Ok(out)
}

fn sign_of(i: usize) -> i8 {
    if i == 0 { 1 } else { -1 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ArmError;
    use crate::inverse::{IkParams, joint_distance, pose_errors, solve_pose, solve_position};
    use crate::korayem::{self, arm};
    use kin_core::tol;
    use nalgebra::{Matrix3, SMatrix, SVector};
    use proptest::prelude::*;

    /// A configuration strictly inside the ranges (4-1), from unit-interval samples.
    fn inside(u: [f64; 6]) -> Joints {
        let lim = korayem::limits();
        Joints::from_fn(|i, _| {
            let m = 0.02 * (lim[i].upper - lim[i].lower);
            lim[i].lower + m + (lim[i].upper - lim[i].lower - 2.0 * m) * u[i]
        })
    }

    fn unit6() -> impl Strategy<Value = [f64; 6]> {
        proptest::array::uniform6(0.0..1.0f64)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn closed_form_branches_all_reach_the_pose_and_one_is_the_original(u in unit6()) {
            let chain = arm();
            let q = inside(u);
            let pose = chain.end_pose(&q).unwrap();
            let branches = closed_form(&KorayemGeometry::default(), &pose).unwrap();
            prop_assert!(!branches.is_empty());
            for b in &branches {
                let (ep, er) = pose_errors(&chain, &b.joints, &pose);
                prop_assert!(ep < tol::ROUND_TRIP && er < tol::ROUND_TRIP, "{b:?}: {ep:e} m, {er:e} rad");
            }
            let nearest = branches.iter().map(|b| (b.joints - q).amax()).fold(f64::INFINITY, f64::min);
            prop_assert!(nearest < 1e-8, "original not among {} branches: {nearest:e}", branches.len());
        }

        #[test]
        fn numerical_pose_solve_agrees_with_the_closed_form(u in unit6()) {
            let chain = arm();
            let q = inside(u);
            let pose = chain.end_pose(&q).unwrap();
            let seed = chain.clamp(&(q + Joints::repeat(0.05)));
            let sol = solve_pose(&chain, &pose, &seed, &IkParams::default()).unwrap();
            prop_assert!(sol.pos_err_m < tol::ROUND_TRIP && sol.ang_err_rad < tol::ROUND_TRIP);
            let branches = closed_form(&KorayemGeometry::default(), &pose).unwrap();
            let d = branches.iter().map(|b| (b.joints - sol.joints).amax()).fold(f64::INFINITY, f64::min);
            // Joint agreement is the pose residual over the smallest singular value of J, which
            // near the S4 = 0 singularity (θ4 → -180°) is small: compare in proportion.
            let sigma_min = chain.jacobian(&sol.joints).unwrap().singular_values().min();
            prop_assert!(d * sigma_min < 1e-9, "numerical solution is no closed-form branch: {d:e} (σ_min {sigma_min:e})");
        }

        #[test]
        fn position_ik_round_trips_and_is_nearer_the_seed_than_the_truth(u in unit6(), du in unit6()) {
            let chain = arm();
            let q = inside(u);
            let target = chain.end_pose(&q).unwrap().translation;
            let seed = chain.clamp(&(q + Joints::from_fn(|i, _| 0.2 * (du[i] - 0.5))));
            let sol = solve_position(&chain, &target, &seed, &IkParams::default()).unwrap();
            let p = chain.end_pose(&sol.joints).unwrap().translation;
            prop_assert!((p - target).norm() < tol::ROUND_TRIP);
            prop_assert!(chain.within_limits(&sol.joints));
            // q itself reaches the target, so the nearest solution is no farther from the seed,
            // when the iteration settled (an unsettled one only promises to reach the target:
            // the saved case u = [0, 0, 0.578, ...] cycles between limits for 200 iterations).
            if sol.settled {
                prop_assert!(joint_distance(&sol.joints, &seed) <= joint_distance(&q, &seed) + 1e-9);
            }
        }

        #[test]
        fn bad_targets_never_panic(x in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), -1e6..1e6f64], k in 0usize..3) {
            let chain = arm();
            let mut t = Vector3::new(0.2, 0.1, 0.3);
            t[k] = x;
            let r = solve_position(&chain, &t, &korayem::base_position(), &IkParams { restarts: 2, ..IkParams::default() });
            if !x.is_finite() {
                let non_finite = matches!(r, Err(ArmError::Input(kin_core::InputError::NonFinite { .. })));
                prop_assert!(non_finite);
            }
        }
    }

    #[test]
    fn the_nearest_solution_is_stationary() {
        // At an interior optimum of min |q - seed|² s.t. p(q) = target, q - seed lies in the row
        // space of the position Jacobian.
        let chain = arm();
        let seed = korayem::base_position();
        let target = Vector3::new(0.25, 0.15, 0.30);
        let sol = solve_position(&chain, &target, &seed, &IkParams::default()).unwrap();
        let (_, j) = chain.position_jacobian_unchecked(&sol.joints);
        let free: Vec<usize> = (0..6)
            .filter(|&i| sol.joints[i] > chain.lower()[i] + 1e-9 && sol.joints[i] < chain.upper()[i] - 1e-9)
            .collect();
        let d = sol.joints - seed;
        let jf = SMatrix::<f64, 3, 6>::from_fn(|r, c| if free.contains(&c) { j[(r, c)] } else { 0.0 });
        let df = SVector::<f64, 6>::from_fn(|i, _| if free.contains(&i) { d[i] } else { 0.0 });
        let proj = jf.transpose() * (jf * jf.transpose()).try_inverse().unwrap() * jf * df;
        assert!((df - proj).norm() < 1e-8, "{:e}", (df - proj).norm());
    }

    #[test]
    fn unreachable_targets_state_their_distance() {
        let chain = arm();
        let target = Vector3::new(1.0, 0.0, 0.0);
        let err =
            solve_position(&chain, &target, &korayem::base_position(), &IkParams::default()).unwrap_err();
        let ArmError::Unreachable { distance_m, nearest, .. } = err else { panic!("{err:?}") };
        // No point of the arm is farther than 0.11 + 0.27 + 0.23 m from the origin.
        assert!(distance_m >= 1.0 - 0.61 - 1e-12);
        // The reported distance is that of the reported nearest point.
        assert!((Vector3::from(nearest) - target).norm() - distance_m < 1e-12);
        let msg = err_message(&chain, &target);
        let shown = kin_core::input::Sci(distance_m).to_string();
        assert!(msg.contains("no inverse-kinematics solution") && msg.contains(&shown), "{msg}");
    }

    fn err_message(chain: &korayem::KorayemArm, t: &Vector3<f64>) -> String {
        solve_position(chain, t, &korayem::base_position(), &IkParams::default()).unwrap_err().to_string()
    }

    #[test]
    fn unreachable_pose_is_an_error() {
        let chain = arm();
        let pose = Pose { rotation: Matrix3::identity(), translation: Vector3::new(0.0, 0.0, 0.9) };
        let p = IkParams { restarts: 4, ..IkParams::default() };
        assert!(matches!(
            solve_pose(&chain, &pose, &korayem::base_position(), &p),
            Err(ArmError::PoseUnreachable { .. })
        ));
        assert!(closed_form(&KorayemGeometry::default(), &pose).unwrap().is_empty());
    }

    /// The printed equations that are garbled, evaluated as printed, against the corrected ones.
    #[test]
    fn printed_garbles_are_wrong_and_the_corrections_right() {
        // d2 ≠ 0 so that the d2-versus-d2² garble of Eq. (3-5) shows.
        let g = KorayemGeometry { shoulder_offset_m: 0.04, ..KorayemGeometry::default() };
        let chain = korayem::arm_with(&g).unwrap();
        let q = Joints::from([0.25, -0.3, -1.0, -2.2, 1.9, 0.7]);
        let pose = chain.end_pose(&q).unwrap();
        let (p, n, t) = frame_vectors(&pose);
        let (a2, d2, a5, a6) = (g.shoulder_m, g.shoulder_offset_m, g.upper_arm_m, g.forearm_m);
        let (s1, c1) = q[0].sin_cos();
        let (s6, c6) = q[5].sin_cos();
        // Eq. (3-4) as printed holds: q6 is one of its roots.
        assert!(theta6_eq_3_4(&g, &pose).unwrap().iter().any(|&v| kin_core::angle_distance(v, q[5]) < 1e-12));
        // E as printed ("- a5 C6 t_y") differs from -o2y; with n_y it is -o2y.
        let o2 = shoulder_centre(&g, &pose, q[5]);
        let e_printed = -p.y - a6 * n.y - a5 * c6 * t.y + a5 * s6 * t.y;
        let e_fixed = -p.y - a6 * n.y - a5 * c6 * n.y + a5 * s6 * t.y;
        assert!((e_fixed + o2.y).abs() < 1e-15 && (e_printed + o2.y).abs() > 1e-3);
        // Eq. (3-5) with d2 under the root as printed misses q1; with d2² it finds it.
        let (f, e) = (o2.x, e_fixed);
        let printed = 2.0 * ((-f + (f * f - d2 + e * e).sqrt()) / (d2 - e)).atan();
        let printed_m = 2.0 * ((-f - (f * f - d2 + e * e).sqrt()) / (d2 - e)).atan();
        // (Here the printed discriminant F² - d2 + E² is negative: no real θ1 at all.)
        let miss = |v: f64| v.is_nan() || kin_core::angle_distance(v, q[0]) > 1e-3;
        assert!(miss(printed) && miss(printed_m));
        assert!(theta1_eq_3_5(&g, &o2).unwrap().iter().any(|&v| kin_core::angle_distance(v, q[0]) < 1e-12));
        // C2 as printed (a6 S1 in the denominator) is wrong; with a2 it is right.
        let c2 = q[1].cos();
        let c2_printed = (o2.y - d2 * c1) / (a6 * s1);
        let c2_a2 = (o2.y - d2 * c1) / (a2 * s1);
        assert!((c2_printed - c2).abs() > 0.1 && (c2_a2 - c2).abs() < 1e-12);
        assert!(kin_core::angle_distance(theta2_eq_3_6(&g, &o2, q[0]), q[1]) < 1e-12);
        // Eq. (3-8) as printed (n_y twice) misses θ5; with n_x (and arccos's sign ambiguity
        // resolved) it gives θ5.
        let s4 = q[3].sin();
        let printed5 = (a6 * (c1 * n.y - s1 * n.y) / (a6 * s4)).clamp(-1.0, 1.0).acos() - q[5];
        let fixed = ((c1 * n.y - s1 * n.x) / s4).clamp(-1.0, 1.0).acos();
        assert!(
            kin_core::angle_distance(printed5, q[4]) > 1e-3
                && kin_core::angle_distance(-printed5 - 2.0 * q[5], q[4]) > 1e-3
        );
        assert!(
            kin_core::angle_distance(fixed, q[4] + q[5]).min(kin_core::angle_distance(-fixed, q[4] + q[5]))
                < 1e-12
        );
        // S4 and Eqs. (3-10), (3-11) as printed hold.
        let (s2, c2) = q[1].sin_cos();
        let b: Vector3<f64> = pose.rotation.column(2).into();
        let s4_printed = (s1 * s1 * (n.x * n.x + t.x * t.x) + c1 * c1 * (n.y * n.y + t.y * t.y)
            - 2.0 * c1 * s1 * (n.x * n.y + t.x * t.y))
            .sqrt();
        assert!((s4_printed - s4.abs()).abs() < 1e-12);
        assert!((-b.y * c1 + b.x * s1 + q[3].cos()).abs() < 1e-12);
        assert!((b.x * c1 * c2 + b.y * c2 * s1 + b.z * s2 + q[2].cos() * s4).abs() < 1e-12);
        assert!((b.z * c2 - b.x * c1 * s2 - b.y * s1 * s2 + q[2].sin() * s4).abs() < 1e-12);
        // And the whole corrected closed form recovers q for this d2 ≠ 0 arm.
        let branches = closed_form(&g, &pose).unwrap();
        assert!(branches.iter().any(|br| (br.joints - q).amax() < 1e-9));
    }
}
