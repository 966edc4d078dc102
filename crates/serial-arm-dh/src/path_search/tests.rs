use super::*;
use crate::chain::JointLimits;
use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use proptest::prelude::*;

/// Every path through `layers` by enumeration: the least largest step, and the least sum of
/// squares among the paths that attain it.
fn brute_force<const N: usize>(layers: &[Vec<SVector<f64, N>>]) -> (f64, f64) {
    let mut idx = vec![0usize; layers.len()];
    let mut best = (f64::INFINITY, f64::INFINITY);
    loop {
        let q: Vec<_> = idx.iter().zip(layers).map(|(&i, l)| l[i]).collect();
        let m = largest_step(&q);
        let s: f64 = q.windows(2).map(|w| (w[1] - w[0]).norm_squared()).sum();
        if m < best.0 || (m == best.0 && s < best.1) {
            best = (m, s);
        }
        let mut k = 0;
        loop {
            if k == idx.len() {
                return best;
            }
            idx[k] += 1;
            if idx[k] < layers[k].len() {
                break;
            }
            idx[k] = 0;
            k += 1;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The DP's path is the enumeration's optimum on random layered graphs (both the bottleneck
    /// and, among the paths that attain it, the sum of squares).
    #[test]
    fn bottleneck_dp_equals_brute_force(
        raw in proptest::collection::vec(proptest::collection::vec(proptest::array::uniform2(-2.0..2.0f64), 1..5), 2..7)
    ) {
        let layers: Vec<Vec<SVector<f64, 2>>> =
            raw.iter().map(|l| l.iter().map(|v| SVector::<f64, 2>::from(*v)).collect()).collect();
        let (path, bound) = bottleneck_path(&layers).unwrap();
        let q: Vec<_> = path.iter().zip(&layers).map(|(&i, l)| l[i]).collect();
        let sum: f64 = q.windows(2).map(|w| (w[1] - w[0]).norm_squared()).sum();
        let (m, s) = brute_force(&layers);
        prop_assert_eq!(largest_step(&q), bound);
        prop_assert_eq!(bound, m);
        prop_assert!((sum - s).abs() <= 1e-12 * s.max(1.0), "{} vs {}", sum, s);
    }
}

#[test]
fn an_empty_layer_has_no_path() {
    let layers = vec![vec![SVector::<f64, 1>::zeros()], vec![]];
    assert!(bottleneck_path(&layers).is_none());
    assert!(bottleneck_path::<1>(&[]).is_none());
}

/// A planar arm of three links (redundant for a point in its plane): a straight line of targets.
fn planar() -> (SerialChain<3>, Vec<Vector3<f64>>) {
    let link = |a| DhLink {
        params: DhParams::new(a, 0.0, 0.0, 0.0),
        joint: JointKind::Revolute,
        convention: DhConvention::Standard,
    };
    let lim = JointLimits::new(-2.6, 2.6).unwrap();
    let arm = SerialChain::new("planar", [link(0.4), link(0.3), link(0.2)], [lim; 3]).unwrap();
    let targets = (0..8).map(|k| Vector3::new(0.6 - 0.05 * k as f64, -0.3 + 0.08 * k as f64, 0.0)).collect();
    (arm, targets)
}

#[test]
fn the_path_reaches_every_target_within_the_limits_and_beats_every_path_through_the_candidates() {
    let (arm, targets) = planar();
    let params = PathSearchParams::default();
    let path = smoothest_path(&arm, &targets, &[], &params).unwrap();
    assert_eq!(path.knots.len(), targets.len());
    for (q, x) in path.knots.iter().zip(&targets) {
        assert!((arm.end_pose(q).unwrap().translation - x).norm() < 1e-10);
        assert!(arm.within_limits(q));
    }
    assert!(path.largest_step <= path.dp_largest_step);
    // Random alternative paths through the same candidates are never better.
    let layers = candidates(&arm, &targets, &[], &params).unwrap();
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..2000 {
        let q: Vec<_> = layers
            .iter()
            .map(|l| {
                rng = rng.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                l[(rng >> 33) as usize % l.len()]
            })
            .collect();
        assert!(largest_step(&q) >= path.dp_largest_step);
    }
}

#[test]
fn bad_input_is_an_error() {
    let (arm, targets) = planar();
    let p = PathSearchParams::default();
    assert!(smoothest_path(&arm, &targets[..1], &[], &p).is_err());
    let mut nan = targets.clone();
    nan[2].x = f64::NAN;
    assert!(smoothest_path(&arm, &nan, &[], &p).is_err());
    assert!(smoothest_path(&arm, &targets, &[], &PathSearchParams { merge_tol: 0.0, ..p }).is_err());
    assert!(smoothest_path(&arm, &targets, &[], &PathSearchParams { max_candidates: 0, ..p }).is_err());
    let mut far = targets.clone();
    far[3] = Vector3::new(5.0, 0.0, 0.0);
    let e = smoothest_path(&arm, &far, &[], &p).unwrap_err();
    assert!(matches!(e, crate::ArmError::Unreachable { distance_m, .. } if distance_m > 4.0), "{e}");
}
