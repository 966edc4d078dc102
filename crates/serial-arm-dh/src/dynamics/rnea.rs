//! Recursive Newton-Euler inverse dynamics (Luh, Walker and Paul 1980), in joint frames.
//!
//! Outward pass, link `i` in its joint frame `J_i` (z = joint axis, see [`super::model`]),
//! `R, p` the step `J_{i-1} -> J_i`, `e_z = (0, 0, 1)`:
//!
//! * `ω_i = Rᵀ ω_{i-1} + e_z q̇_i` (revolute) or `Rᵀ ω_{i-1}` (prismatic);
//! * `ω̇_i = Rᵀ ω̇_{i-1} + e_z q̈_i + (Rᵀ ω_{i-1}) × e_z q̇_i` (revolute) or `Rᵀ ω̇_{i-1}`;
//! * `a_i = Rᵀ (a_{i-1} + ω̇_{i-1} × p + ω_{i-1} × (ω_{i-1} × p))`, plus
//!   `2 ω_i × e_z q̇_i + e_z q̈_i` for a prismatic joint; `a_0 = -g` puts gravity in;
//! * `F_i = m_i (a_i + ω̇_i × c_i + ω_i × (ω_i × c_i))`, `N_i = I_i ω̇_i + ω_i × I_i ω_i`.
//!
//! Inward pass: `f_i = R_{i+1} f_{i+1} + F_i`,
//! `n_i = R_{i+1} n_{i+1} + p_{i+1} × R_{i+1} f_{i+1} + c_i × F_i + N_i`, and
//! `τ_i = e_z · n_i` (revolute) or `e_z · f_i` (prismatic). The end effector exerts
//! `-F_ext` on the environment, which is how the `Jᵀ F_ext` of Korayem Eq. (5-1) enters.

use super::error::Result;
use super::inertia::Wrench;
use super::model::{DynamicChain, check_state, finite_or_overflow};
use kin_core::dh::JointKind;
use nalgebra::{Matrix3, SVector, Vector3};

impl<const N: usize> DynamicChain<N> {
    /// Joint torques (N m, or N for a prismatic joint) that produce the accelerations `qdd` at
    /// state `(q, qd)` under gravity and the external wrench `ext` on the end effector:
    /// `τ = H q̈ + C q̇ + G − Jᵀ F_ext`, Korayem Eq. (5-1) solved for `τ`, by recursive
    /// Newton-Euler. Allocation-free; `O(N)`.
    ///
    /// Errors if any entry of the state or the wrench is not finite or out of its bounds, and
    /// with [`super::DynamicsError::Overflow`] if the torques overflow.
    pub fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        ext: Option<&Wrench>,
    ) -> Result<SVector<f64, N>> {
        check_state(q, qd, Some(qdd))?;
        if let Some(w) = ext {
            w.validate()?;
        }
        finite_or_overflow("inverse-dynamics torques", self.rnea_unchecked(q, qd, qdd, ext, true))
    }

    /// The bias torques `C(q, q̇) q̇ + G(q) − Jᵀ F_ext` (inverse dynamics at zero acceleration).
    pub fn bias_torques(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        ext: Option<&Wrench>,
    ) -> Result<SVector<f64, N>> {
        self.inverse_dynamics(q, qd, &SVector::zeros(), ext)
    }

    /// The gravity torques `G(q)` of Korayem Eq. (5-1).
    pub fn gravity_torques(&self, q: &SVector<f64, N>) -> Result<SVector<f64, N>> {
        self.inverse_dynamics(q, &SVector::zeros(), &SVector::zeros(), None)
    }

    /// RNEA on checked inputs; `with_gravity = false` gives `H q̈ + C q̇ − Jᵀ F_ext`.
    pub(crate) fn rnea_unchecked(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        ext: Option<&Wrench>,
        with_gravity: bool,
    ) -> SVector<f64, N> {
        let ez = Vector3::z();
        let steps = self.steps(q);
        let mut force = [Vector3::zeros(); N];
        let mut torque = [Vector3::zeros(); N];
        let mut w = Vector3::zeros();
        let mut wd = Vector3::zeros();
        let mut a = if with_gravity { -self.gravity } else { Vector3::zeros() };
        let mut r_base = Matrix3::identity();
        for (i, b) in self.bodies.iter().enumerate() {
            let s = steps[i];
            let a_new = s.r.tr_mul(&(a + wd.cross(&s.p) + w.cross(&w.cross(&s.p))));
            let w_par = s.r.tr_mul(&w);
            let wd_par = s.r.tr_mul(&wd);
            match b.joint {
                JointKind::Revolute => {
                    w = w_par + ez * qd[i];
                    wd = wd_par + ez * qdd[i] + w_par.cross(&ez) * qd[i];
                    a = a_new;
                }
                JointKind::Prismatic => {
                    w = w_par;
                    wd = wd_par;
                    a = a_new + w.cross(&ez) * (2.0 * qd[i]) + ez * qdd[i];
                }
            }
            if b.massive {
                let a_com = a + wd.cross(&b.com) + w.cross(&w.cross(&b.com));
                let f = a_com * b.mass;
                let iw = b.inertia_com * w;
                force[i] = f;
                torque[i] = b.inertia_com * wd + w.cross(&iw) + b.com.cross(&f);
            }
            if ext.is_some() {
                r_base *= s.r;
            }
        }
        let (mut f_out, mut n_out) = match ext {
            Some(e) => {
                // The wrench exerted by the last link on the environment, in J_N, at the
                // end-frame origin `tool_p`; its moment about J_N's origin adds p × f.
                let f = -(r_base.transpose() * e.force);
                let n = -(r_base.transpose() * e.moment) + self.tool_p.cross(&f);
                (f, n)
            }
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let mut tau = SVector::<f64, N>::zeros();
        for i in (0..N).rev() {
            let f = force[i] + f_out;
            let n = torque[i] + n_out;
            tau[i] = match self.bodies[i].joint {
                JointKind::Revolute => n.z,
                JointKind::Prismatic => f.z,
            };
            // Express in J_{i-1}: rotate, and move the moment to J_{i-1}'s origin.
            let s = &steps[i];
            f_out = s.r * f;
            n_out = s.r * n + s.p.cross(&f_out);
        }
        tau
    }
}
