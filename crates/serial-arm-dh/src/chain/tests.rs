//! Tests of the chain: frames against the reference product, Jacobians against finite
//! differences, bad input.

use super::*;
use approx::assert_relative_eq;
use kin_core::{fd, tol};
use proptest::prelude::*;

/// A 6-joint test chain mixing both conventions and a prismatic joint, with non-trivial
/// parameters everywhere.
pub(crate) fn mixed_chain() -> SerialChain<6> {
    let l = |a, alpha: f64, d, theta: f64, joint, convention| DhLink {
        params: kin_core::dh::DhParams::new(a, alpha, d, theta),
        joint,
        convention,
    };
    use DhConvention::{Modified as M, Standard as S};
    use JointKind::{Prismatic as P, Revolute as R};
    SerialChain::new(
        "mixed",
        [
            l(0.1, 0.7, 0.2, 0.3, R, S),
            l(0.25, -1.2, 0.05, -0.4, R, M),
            l(0.0, 1.4, 0.1, 0.2, P, S),
            l(0.3, 0.3, -0.1, 1.0, R, S),
            l(0.05, -0.9, 0.02, 0.0, R, M),
            l(0.2, 0.0, 0.07, -0.5, R, S),
        ],
        [JointLimits::unlimited(); 6],
    )
    .unwrap()
}

/// The reference: the product of kin-core's link transforms, as 4x4 matrices.
fn reference_frames<const N: usize>(chain: &SerialChain<N>, q: &SVector<f64, N>) -> Vec<Matrix4<f64>> {
    let mut t = Matrix4::identity();
    let mut out = vec![t];
    for (i, l) in chain.links().iter().enumerate() {
        t *= l.transform(q[i]).to_homogeneous();
        out.push(t);
    }
    out
}

fn config() -> impl Strategy<Value = SVector<f64, 6>> {
    proptest::array::uniform6(-4.0..4.0f64).prop_map(SVector::from)
}

proptest! {
    #[test]
    fn every_frame_matches_the_reference_product(q in config()) {
        let chain = mixed_chain();
        let frames = chain.forward(&q).unwrap();
        let reference = reference_frames(&chain, &q);
        for (i, r) in reference.iter().enumerate() {
            // Both are products of six rounded matrices, associated differently (and the
            // reference goes through quaternions): a few ulps of the unit-size entries.
            assert_relative_eq!(frames.frame(i).to_homogeneous(), *r, epsilon = 4e-15);
        }
        assert_eq!(chain.end_pose(&q).unwrap(), frames.end());
    }

    #[test]
    fn jacobian_matches_finite_differences(q in config()) {
        let chain = mixed_chain();
        let j = chain.jacobian(&q).unwrap();
        // Linear rows: d p / d q.
        let jp = fd::jacobian(|x| chain.end_pose_unchecked(x).translation, &q, tol::FD_STEP);
        assert_relative_eq!(j.fixed_rows::<3>(0).into_owned(), jp, epsilon = tol::FD_DERIVATIVE);
        // Angular rows: the axial vector of Ṙ Rᵀ for each unit joint rate.
        let r0 = chain.end_pose_unchecked(&q).rotation;
        for k in 0..6 {
            let mut e = SVector::<f64, 6>::zeros();
            e[k] = 1.0;
            let rd = fd::derivative(|t| chain.end_pose_unchecked(&(q + e * t)).rotation, 0.0, tol::FD_STEP);
            let w = rd * r0.transpose();
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert_relative_eq!(j.fixed_view::<3, 1>(3, k).into_owned(), omega, epsilon = tol::FD_DERIVATIVE);
        }
    }

    #[test]
    fn jacobian_derivative_matches_finite_differences(q in config(), qd in config()) {
        let chain = mixed_chain();
        let jd = chain.jacobian_dot(&q, &qd).unwrap();
        let fdj = fd::derivative(|t| chain.jacobian_unchecked(&(q + qd * t)), 0.0, tol::FD_STEP);
        assert_relative_eq!(jd, fdj, epsilon = 1e-6 * (1.0 + qd.norm_squared()));
    }

    #[test]
    fn bad_joint_values_are_errors_not_nan(q in config(), k in 0usize..6, bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY)]) {
        let chain = mixed_chain();
        let mut q = q;
        q[k] = bad;
        let is_named = |e: ArmError| matches!(e, ArmError::Input(kin_core::InputError::NonFinite { index, .. }) if index.0 == Some(k));
        prop_assert!(is_named(chain.forward(&q).unwrap_err()));
        prop_assert!(is_named(chain.jacobian(&q).unwrap_err()));
        prop_assert!(chain.check_limits(&q).is_err());
    }
}

#[test]
fn limits_are_checked_and_clamped() {
    let chain = mixed_chain().with_limits([JointLimits::new(-1.0, 1.0).unwrap(); 6]).unwrap();
    let q = SVector::<f64, 6>::from([0.0, 0.5, 1.5, 0.0, 0.0, 0.0]);
    assert!(matches!(chain.check_limits(&q), Err(ArmError::OutOfLimits { joint: 2, .. })));
    assert!(chain.within_limits(&chain.clamp(&q)));
    assert!(JointLimits::new(1.0, 0.0).is_err());
}
