//! Cross-checks of the dynamics algorithms against each other (a `#[cfg(test)]` module of `dynamics`).
#![cfg(test)]

use super::model::tests::test_chain;
use super::*;
use nalgebra::{SMatrix, SVector, Vector3};
use proptest::prelude::*;

type V6 = SVector<f64, 6>;

fn v6(x: [f64; 6]) -> V6 {
    V6::from_column_slice(&x)
}

fn state() -> impl Strategy<Value = (V6, V6, V6)> {
    let a = prop::array::uniform6(-3.0..3.0f64);
    (a, prop::array::uniform6(-2.0..2.0f64), prop::array::uniform6(-5.0..5.0f64))
        .prop_map(|(q, qd, qdd)| (v6(q), v6(qd), v6(qdd)))
}

fn wrench() -> impl Strategy<Value = Wrench> {
    (prop::array::uniform3(-50.0..50.0f64), prop::array::uniform3(-5.0..5.0f64))
        .prop_map(|(f, m)| Wrench { force: Vector3::from(f), moment: Vector3::from(m) })
}

/// A random DH link: parameters of either sign, either convention, either joint kind.
fn link() -> impl Strategy<Value = kin_core::dh::DhLink> {
    use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
    (-0.5..0.5f64, -3.2..3.2f64, -0.5..0.5f64, -3.2..3.2f64, any::<bool>(), prop::bool::weighted(0.3))
        .prop_map(|(a, alpha, d, theta, modified, prismatic)| DhLink {
            params: DhParams::new(a, alpha, d, theta),
            joint: if prismatic { JointKind::Prismatic } else { JointKind::Revolute },
            convention: if modified { DhConvention::Modified } else { DhConvention::Standard },
        })
}

/// `max |H_crba − H_rnea| / max |H_rnea|`, with `H_rnea`'s columns `rnea(q, 0, e_j)` without
/// gravity.
fn crba_against_rnea<const N: usize>(c: &DynamicChain<N>, q: &SVector<f64, N>) -> f64 {
    let h = c.mass_matrix(q).unwrap();
    let by_columns = SMatrix::<f64, N, N>::from_fn(|i, j| {
        let e = SVector::<f64, N>::from_fn(|k, _| if k == j { 1.0 } else { 0.0 });
        c.rnea_unchecked(q, &SVector::zeros(), &e, None, false)[i]
    });
    (h - by_columns).amax() / by_columns.amax()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// RNEA against the Lagrangian Eq. (5-1), with and without an external wrench, on both
    /// test chains (standard DH only; mixed conventions with a prismatic joint). 1e-9 N m is
    /// the brief's tolerance; both are exact up to rounding (~1e-13 here).
    #[test]
    fn newton_euler_equals_lagrange((q, qd, qdd) in state(), w in wrench()) {
        for flag in [false, true] {
            let c = test_chain(flag);
            for ext in [None, Some(&w)] {
                let a = c.inverse_dynamics(&q, &qd, &qdd, ext).unwrap();
                let b = c.inverse_dynamics_lagrange(&q, &qd, &qdd, ext).unwrap();
                prop_assert!((a - b).amax() < 1e-9, "{a} vs {b}");
            }
        }
    }

    /// CRBA's H against the Lagrangian H; symmetric and positive definite.
    #[test]
    fn crba_equals_lagrange_mass_matrix((q, _qd, _qdd) in state()) {
        for flag in [false, true] {
            let c = test_chain(flag);
            let h = c.mass_matrix(&q).unwrap();
            let l = c.lagrange_terms(&q).unwrap();
            prop_assert!((h - l.h).amax() < 1e-12);
            prop_assert!((h - h.transpose()).amax() == 0.0);
            prop_assert!(h.symmetric_eigenvalues().min() > 0.0);
        }
    }

    /// CRBA's H against an independent computation, its columns by recursive Newton-Euler
    /// (`H e_j` is the inverse dynamics at zero rate and gravity with `q̈ = e_j`), to 1e-12
    /// relative: on random 6-, 3-, 2- and 1-joint chains of random DH parameters, each link
    /// standard or modified and revolute or prismatic at random.
    #[test]
    fn crba_equals_newton_euler_columns(
        (q, _qd, _qdd) in state(),
        links in prop::array::uniform6(link()),
        l3 in prop::array::uniform3(link()),
        l2 in prop::array::uniform2(link()),
        l1 in link(),
    ) {
        let inertia = test_chain(false).inertia;
        let c = DynamicChain::new(links, inertia).unwrap();
        let err = crba_against_rnea(&c, &q);
        prop_assert!(err < 1e-12, "{err:e} relative, {links:?}");
        // Short chains: three joints (the dot-product levels reach every joint below the
        // outermost), two and one (fewer levels than `DOT_LEVELS`).
        let c3 = DynamicChain::new(l3, [inertia[0], inertia[1], inertia[2]]).unwrap();
        let err = crba_against_rnea(&c3, &q.fixed_rows::<3>(0).into_owned());
        prop_assert!(err < 1e-12, "{err:e} relative, {l3:?}");
        let c2 = DynamicChain::new(l2, [inertia[0], inertia[1]]).unwrap();
        let err = crba_against_rnea(&c2, &q.fixed_rows::<2>(0).into_owned());
        prop_assert!(err < 1e-12, "{err:e} relative, {l2:?}");
        let c1 = DynamicChain::new([l1], [inertia[0]]).unwrap();
        let err = crba_against_rnea(&c1, &q.fixed_rows::<1>(0).into_owned());
        prop_assert!(err < 1e-12, "{err:e} relative, {l1:?}");
    }

    /// `Ḣ − 2C` is skew-symmetric, and `C q̇` equals Eq. (5-1)'s `Σ h_ijk θ̇_j θ̇_k`.
    #[test]
    fn christoffel_matrix_properties((q, qd, _qdd) in state()) {
        let t = test_chain(true).lagrange_terms(&q).unwrap();
        let n = t.h_dot(&qd) - t.christoffel_matrix(&qd) * 2.0;
        prop_assert!((n + n.transpose()).amax() < 1e-12);
        prop_assert!((t.christoffel_matrix(&qd) * qd - t.velocity_terms(&qd)).amax() < 1e-12);
    }

    /// Forward dynamics inverts inverse dynamics.
    #[test]
    fn forward_inverts_inverse((q, qd, qdd) in state(), w in wrench()) {
        let c = test_chain(true);
        let tau = c.inverse_dynamics(&q, &qd, &qdd, Some(&w)).unwrap();
        let back = c.forward_dynamics(&q, &qd, &tau, Some(&w)).unwrap();
        prop_assert!((back - qdd).amax() < 1e-9, "{back} vs {qdd}");
    }

    /// Bad input never panics: any non-finite entry gives an error naming it.
    #[test]
    fn non_finite_input_is_an_error((q, qd, qdd) in state(), idx in 0usize..18) {
        let c = test_chain(false);
        let (mut q, mut qd, mut qdd) = (q, qd, qdd);
        match idx / 6 { 0 => q[idx % 6] = f64::NAN, 1 => qd[idx % 6] = f64::INFINITY, _ => qdd[idx % 6] = f64::NAN }
        let e = c.inverse_dynamics(&q, &qd, &qdd, None).unwrap_err();
        prop_assert!(matches!(e, DynamicsError::Input(kin_core::InputError::NonFinite { index, .. }) if index.0 == Some(idx % 6)), "{e}");
        prop_assert!(c.forward_dynamics(&q, &qd, &qdd, None).is_err());
    }
}

/// The analytic `∂H/∂θ_k` against central finite differences of `H` (kin-core's `fd`).
#[test]
fn mass_matrix_derivatives_match_finite_differences() {
    let c = test_chain(true);
    let q = v6([0.4, -1.0, 0.7, 0.05, 2.0, -0.3]);
    let t = c.lagrange_terms(&q).unwrap();
    for k in 0..6 {
        let fd = kin_core::fd::derivative(
            |x| {
                let mut qq = q;
                qq[k] = x;
                c.mass_matrix(&qq).unwrap()
            },
            q[k],
            kin_core::tol::FD_STEP,
        );
        assert!((fd - t.dh_dq[k]).amax() < kin_core::tol::FD_DERIVATIVE, "k = {k}");
    }
    // G is the gradient of the potential energy.
    let grad = kin_core::fd::jacobian(
        |x: &V6| nalgebra::Vector1::new(c.lagrange_terms(x).unwrap().potential),
        &q,
        kin_core::tol::FD_STEP,
    );
    assert!((grad.transpose() - t.g).amax() < kin_core::tol::FD_DERIVATIVE);
    // The end-point Jacobian's linear rows against finite differences of the FK.
    let fk = |x: &V6| c.frames(x)[5].translation.vector;
    let j = kin_core::fd::jacobian(fk, &q, kin_core::tol::FD_STEP);
    assert!((j - t.jacobian.fixed_rows::<3>(0)).amax() < kin_core::tol::FD_DERIVATIVE);
}

/// Energy consistency: with τ = 0 and no wrench the total energy `T + U` is conserved by the
/// simulation (RK4, dt = 1 ms, 0.3 s; the RK4 drift is O(dt⁴)); and with a constant torque
/// the kinetic-energy change equals the work `∫ q̇ᵀ (τ − G) dt` (the identity
/// `dT/dt = q̇ᵀ(τ − G)` that follows from the skew-symmetry of `Ḣ − 2C`).
#[test]
fn torque_free_motion_conserves_energy() {
    let c = test_chain(false);
    let mut s =
        JointState { q: v6([0.3, -0.5, 1.0, 0.2, -0.8, 0.4]), qd: v6([1.0, -0.5, 0.3, 0.8, -1.2, 0.6]) };
    let e0 = c.energy(&s.q, &s.qd).unwrap();
    let zero = V6::zeros();
    for _ in 0..300 {
        s = c.rk4_step(&s, &zero, None, 1e-3).unwrap();
    }
    let e1 = c.energy(&s.q, &s.qd).unwrap();
    assert!((e1 - e0).abs() < 1e-8 * e0.abs().max(1.0), "energy {e0} -> {e1}");
    // Work-energy with a constant torque, trapezoidal quadrature of the power on a fine step.
    let tau = v6([2.0, -1.0, 0.5, 0.3, -0.2, 0.1]);
    let mut s = JointState { q: v6([0.1, 0.2, -0.3, 0.4, 0.5, -0.6]), qd: V6::zeros() };
    let power = |s: &JointState<6>| s.qd.dot(&(tau - c.gravity_torques(&s.q).unwrap()));
    let t0 = c.lagrange_terms(&s.q).unwrap().kinetic_energy(&s.qd);
    let (dt, mut work) = (2e-4, 0.0);
    for _ in 0..1000 {
        let p0 = power(&s);
        s = c.rk4_step(&s, &tau, None, dt).unwrap();
        work += 0.5 * dt * (p0 + power(&s));
    }
    let t1 = c.lagrange_terms(&s.q).unwrap().kinetic_energy(&s.qd);
    assert!(((t1 - t0) - work).abs() < 1e-6 * work.abs().max(1e-3), "ΔT = {} vs work {work}", t1 - t0);
}

/// A hand-checkable case: a planar two-link arm of point masses (textbook closed form,
/// e.g. Spong, Hutchinson, Vidyasagar 2006, Sec. 7.4), gravity along -y of the base.
#[test]
fn planar_two_link_matches_closed_form() {
    use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
    let (l1, l2, m1, m2) = (0.4, 0.3, 2.0, 1.5);
    let link = |a| DhLink {
        params: DhParams::new(a, 0.0, 0.0, 0.0),
        joint: JointKind::Revolute,
        convention: DhConvention::Standard,
    };
    let g0 = 9.81;
    let c = DynamicChain::new(
        [link(l1), link(l2)],
        [LinkInertia::point(m1, Vector3::zeros()), LinkInertia::point(m2, Vector3::zeros())],
    )
    .unwrap()
    .with_gravity(Vector3::new(0.0, -g0, 0.0))
    .unwrap();
    let (q1, q2) = (0.6, -0.9);
    let q = nalgebra::Vector2::new(q1, q2);
    let h = c.mass_matrix(&q).unwrap();
    let h11 = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * q2.cos());
    let h12 = m2 * (l2 * l2 + l1 * l2 * q2.cos());
    let expected = SMatrix::<f64, 2, 2>::new(h11, h12, h12, m2 * l2 * l2);
    assert!((h - expected).amax() < 1e-14);
    let g = c.gravity_torques(&q).unwrap();
    let g1 = (m1 + m2) * g0 * l1 * q1.cos() + m2 * g0 * l2 * (q1 + q2).cos();
    let g2 = m2 * g0 * l2 * (q1 + q2).cos();
    assert!((g - nalgebra::Vector2::new(g1, g2)).amax() < 1e-13);
}
