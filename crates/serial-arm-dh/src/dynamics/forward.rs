//! Forward dynamics: the accelerations `q̈` solving `H q̈ = τ − C q̇ − G + Jᵀ F_ext`
//! (Korayem Eq. (5-1) solved for `θ̈`), and a fixed-step integrator for simulations.

use super::error::{DynamicsError, Result};
use super::inertia::Wrench;
use super::model::{DynamicChain, check_state, finite_or_overflow};
use nalgebra::SVector;

/// A joint state: positions and velocities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState<const N: usize> {
    /// Joint positions (rad or m).
    pub q: SVector<f64, N>,
    /// Joint velocities (rad/s or m/s).
    pub qd: SVector<f64, N>,
}

impl<const N: usize> DynamicChain<N> {
    /// `q̈ = H⁻¹ (τ − b)` with the bias `b = C q̇ + G − Jᵀ F_ext` from recursive Newton-Euler
    /// and `H` from the composite-rigid-body algorithm, solved by Cholesky. Allocation-free.
    ///
    /// Errors on non-finite input, and with [`DynamicsError::SingularMassMatrix`] where `H`
    /// is not positive definite.
    pub fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        ext: Option<&Wrench>,
    ) -> Result<SVector<f64, N>> {
        check_state(q, qd, Some(tau))?;
        let bias = self.bias_torques(q, qd, ext)?;
        let h = self.crba_unchecked(q);
        let chol =
            h.cholesky().ok_or_else(|| DynamicsError::SingularMassMatrix { q: q.as_slice().to_vec() })?;
        let qdd = chol.solve(&(tau - bias));
        if qdd.iter().all(|v| v.is_finite()) {
            Ok(qdd)
        } else {
            Err(DynamicsError::SingularMassMatrix { q: q.as_slice().to_vec() })
        }
    }

    /// One classical Runge-Kutta (RK4) step of length `dt` (s) under constant torques `tau`
    /// and wrench `ext`.
    pub fn rk4_step(
        &self,
        state: &JointState<N>,
        tau: &SVector<f64, N>,
        ext: Option<&Wrench>,
        dt: f64,
    ) -> Result<JointState<N>> {
        kin_core::input::positive("time step dt (s)", dt, 1e3)?;
        let f = |q: &SVector<f64, N>, qd: &SVector<f64, N>| self.forward_dynamics(q, qd, tau, ext);
        let (q0, v0) = (state.q, state.qd);
        let a1 = f(&q0, &v0)?;
        let (q2, v2) = (q0 + v0 * (dt / 2.0), v0 + a1 * (dt / 2.0));
        let a2 = f(&q2, &v2)?;
        let (q3, v3) = (q0 + v2 * (dt / 2.0), v0 + a2 * (dt / 2.0));
        let a3 = f(&q3, &v3)?;
        let (q4, v4) = (q0 + v3 * dt, v0 + a3 * dt);
        let a4 = f(&q4, &v4)?;
        let q = finite_or_overflow("RK4 positions", q0 + (v0 + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0))?;
        let qd = finite_or_overflow("RK4 velocities", v0 + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0))?;
        Ok(JointState { q, qd })
    }
}
