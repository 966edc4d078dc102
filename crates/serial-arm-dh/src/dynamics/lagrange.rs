//! The Lagrangian form of the equations of motion, Korayem Eq. (5-1), after Asada and Slotine
//! (1986), the paper's reference [6]:
//!
//! ```text
//! Σ_j H_ij θ̈_j + Σ_j Σ_k h_ijk θ̇_j θ̇_k + G_i = Q_i                         (5-1)
//! H     = Σ_i ( m_i J_L^(i)ᵀ J_L^(i) + J_A^(i)ᵀ I_A^(i) J_A^(i) )
//! h_ijk = ∂H_ij/∂θ_k − ½ ∂H_jk/∂θ_i
//! G_i   = Σ_j m_j gᵀ J_L,i^(j)          (printed; see the sign note below)
//! Q     = τ + Jᵀ F_ext
//! ```
//!
//! `J_L^(i)`, `J_A^(i)` are the 3×N linear Jacobian of link `i`'s centre of mass and its
//! angular Jacobian, `I_A^(i) = R_0i I_i R_0iᵀ` its inertia about the centre of mass in base
//! axes, all computed from kin-core's DH transforms ([`kin_core::dh::DhLink::transform`]) in the
//! base frame — independently of the joint-frame recursions of [`super::rnea`] and
//! [`super::crba`], so that the two cross-check each other.
//!
//! The derivatives `∂H/∂θ_k` are analytic: a vector `v` fixed in a link beyond revolute joint
//! `k` turns as `∂v/∂θ_k = z_k × v`, a point `x` as `z_k × (x − o_k)` (prismatic: `0` and
//! `z_k`), and `∂I_A/∂θ_k = [z_k]× I_A − I_A [z_k]×`.
//!
//! **Sign of G.** With `g` the gravitational acceleration (pointing down) the potential is
//! `U = −Σ m_j gᵀ p_cj` and `G_i = ∂U/∂θ_i = −Σ_j m_j gᵀ J_L,i^(j)`; the printed form holds
//! when `g` denotes the vector opposite to gravity (Asada and Slotine's usage). Recorded in
//! docs/errata.md; the energy test checks the sign.

use super::error::Result;
use super::inertia::Wrench;
use super::model::{DynamicChain, check_positions, check_state, finite_or_overflow};
use kin_core::dh::{DhConvention, JointKind};
use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3};

/// Every term of Korayem Eq. (5-1) at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct LagrangeTerms<const N: usize> {
    /// `H(θ)`, the mass matrix.
    pub h: SMatrix<f64, N, N>,
    /// `∂H/∂θ_k` for `k = 0..N` (index `k` of the array).
    pub dh_dq: [SMatrix<f64, N, N>; N],
    /// `G(θ)`, the gravity torques.
    pub g: SVector<f64, N>,
    /// The 6×N geometric Jacobian `J` of the end-frame origin (linear rows, then angular).
    pub jacobian: SMatrix<f64, 6, N>,
    /// The potential energy `U = −Σ m_j gᵀ p_cj` (J), zero at the base origin.
    pub potential: f64,
}

/// `[v]×`, the cross-product matrix.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl<const N: usize> LagrangeTerms<N> {
    /// `h_ijk = ∂H_ij/∂θ_k − ½ ∂H_jk/∂θ_i` (Korayem Eq. (5-1)).
    pub fn h_ijk(&self, i: usize, j: usize, k: usize) -> f64 {
        self.dh_dq[k][(i, j)] - 0.5 * self.dh_dq[i][(j, k)]
    }

    /// The velocity terms `Σ_j Σ_k h_ijk θ̇_j θ̇_k` of Eq. (5-1).
    pub fn velocity_terms(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let mut hdot = SMatrix::<f64, N, N>::zeros();
        for k in 0..N {
            hdot += self.dh_dq[k] * qd[k];
        }
        // Σ_jk ∂H_ij/∂θ_k θ̇_j θ̇_k = (Ḣ θ̇)_i and Σ_jk ∂H_jk/∂θ_i θ̇_j θ̇_k = θ̇ᵀ ∂H/∂θ_i θ̇.
        SVector::<f64, N>::from_fn(|i, _| {
            (hdot.row(i) * qd)[0] - 0.5 * (qd.transpose() * self.dh_dq[i] * qd)[0]
        })
    }

    /// `Ḣ = Σ_k ∂H/∂θ_k θ̇_k`.
    pub fn h_dot(&self, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let mut out = SMatrix::<f64, N, N>::zeros();
        for k in 0..N {
            out += self.dh_dq[k] * qd[k];
        }
        out
    }

    /// The Coriolis matrix from the Christoffel symbols,
    /// `C_ij = Σ_k ½ (∂H_ij/∂θ_k + ∂H_ik/∂θ_j − ∂H_jk/∂θ_i) θ̇_k`, so that `C θ̇` equals
    /// [`Self::velocity_terms`] and `Ḣ − 2C` is skew-symmetric.
    pub fn christoffel_matrix(&self, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        SMatrix::<f64, N, N>::from_fn(|i, j| {
            (0..N)
                .map(|k| {
                    0.5 * (self.dh_dq[k][(i, j)] + self.dh_dq[j][(i, k)] - self.dh_dq[i][(j, k)]) * qd[k]
                })
                .sum()
        })
    }

    /// The generalized force of the external wrench, `Jᵀ F_ext` (Eq. (5-1)'s `Q − τ`).
    pub fn external_torques(&self, ext: &Wrench) -> SVector<f64, N> {
        let mut w = SVector::<f64, 6>::zeros();
        w.fixed_rows_mut::<3>(0).copy_from(&ext.force);
        w.fixed_rows_mut::<3>(3).copy_from(&ext.moment);
        self.jacobian.transpose() * w
    }

    /// `τ = H θ̈ + Σ h_ijk θ̇_j θ̇_k + G − Jᵀ F_ext`: Eq. (5-1) solved for the joint torques.
    pub fn torques(
        &self,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        ext: Option<&Wrench>,
    ) -> SVector<f64, N> {
        let ext_tau = ext.map_or_else(SVector::zeros, |e| self.external_torques(e));
        self.h * qdd + self.velocity_terms(qd) + self.g - ext_tau
    }

    /// The kinetic energy `½ θ̇ᵀ H θ̇` (J).
    pub fn kinetic_energy(&self, qd: &SVector<f64, N>) -> f64 {
        0.5 * (qd.transpose() * self.h * qd)[0]
    }
}

impl<const N: usize> DynamicChain<N> {
    /// Every term of Korayem Eq. (5-1) at `q`, from the base-frame link Jacobians (see the
    /// module doc). `O(N³)`; the reference the fast recursions are tested against.
    pub fn lagrange_terms(&self, q: &SVector<f64, N>) -> Result<LagrangeTerms<N>> {
        check_positions(q)?;
        // Joint axes z_j and points o_j (before the joint's own screw, so they depend on
        // joints k < j only), link frames and centres of mass, all in the base frame.
        let mut z = [Vector3::zeros(); N];
        let mut o = [Vector3::zeros(); N];
        let mut pc = [Vector3::zeros(); N];
        let mut ia = [Matrix3::zeros(); N];
        let mut t = Isometry3::identity();
        for (j, l) in self.links.iter().enumerate() {
            let axis_frame = match l.convention {
                DhConvention::Standard => t,
                DhConvention::Modified => {
                    t * kin_core::dh::DhParams::new(l.params.a, l.params.alpha, 0.0, 0.0)
                        .transform(l.convention)
                }
            };
            z[j] = axis_frame.rotation * Vector3::z();
            o[j] = axis_frame.translation.vector;
            t *= l.transform(q[j]);
            let r = t.rotation.to_rotation_matrix().into_inner();
            pc[j] = (t * nalgebra::Point3::from(self.inertia[j].com)).coords;
            ia[j] = r * self.inertia[j].inertia * r.transpose();
        }
        let p_end = t.translation.vector;
        let revolute = |j: usize| self.links[j].joint == JointKind::Revolute;
        // ∂x/∂θ_k of a point x on a link beyond joint k.
        let d_point = |k: usize, x: &Vector3<f64>| if revolute(k) { z[k].cross(&(x - o[k])) } else { z[k] };
        // ∂v/∂θ_k of a direction v on a link beyond joint k.
        let d_dir = |k: usize, v: &Vector3<f64>| if revolute(k) { z[k].cross(v) } else { Vector3::zeros() };

        let mut h = SMatrix::<f64, N, N>::zeros();
        let mut dh_dq = [SMatrix::<f64, N, N>::zeros(); N];
        let mut g = SVector::<f64, N>::zeros();
        let mut potential = 0.0;
        for i in 0..N {
            let m = self.inertia[i].mass;
            // Columns j <= i of the link Jacobians and their θ_k-derivatives.
            let mut jl = SMatrix::<f64, 3, N>::zeros();
            let mut ja = SMatrix::<f64, 3, N>::zeros();
            for j in 0..=i {
                if revolute(j) {
                    jl.set_column(j, &z[j].cross(&(pc[i] - o[j])));
                    ja.set_column(j, &z[j]);
                } else {
                    jl.set_column(j, &z[j]);
                }
            }
            h += jl.transpose() * jl * m + ja.transpose() * ia[i] * ja;
            g -= jl.transpose() * self.gravity * m;
            potential -= m * self.gravity.dot(&pc[i]);
            for (k, dh_k) in dh_dq.iter_mut().enumerate().take(i + 1) {
                let mut djl = SMatrix::<f64, 3, N>::zeros();
                let mut dja = SMatrix::<f64, 3, N>::zeros();
                for (j, zj) in z.iter().enumerate().take(i + 1) {
                    let col_l = jl.column(j).into_owned();
                    let col_a = ja.column(j).into_owned();
                    if k < j {
                        // Joint k moves joint j's axis and the centre of mass together.
                        djl.set_column(j, &d_dir(k, &col_l));
                        dja.set_column(j, &d_dir(k, &col_a));
                    } else if revolute(j) {
                        // j <= k <= i: joint j's axis is fixed, the centre of mass moves.
                        djl.set_column(j, &zj.cross(&d_point(k, &pc[i])));
                    }
                }
                let dia =
                    if revolute(k) { skew(&z[k]) * ia[i] - ia[i] * skew(&z[k]) } else { Matrix3::zeros() };
                let jl_term = djl.transpose() * jl;
                let ja_term = dja.transpose() * ia[i] * ja;
                *dh_k += (jl_term + jl_term.transpose()) * m
                    + ja_term
                    + ja_term.transpose()
                    + ja.transpose() * dia * ja;
            }
        }
        let mut jacobian = SMatrix::<f64, 6, N>::zeros();
        for j in 0..N {
            if revolute(j) {
                jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&z[j].cross(&(p_end - o[j])));
                jacobian.fixed_view_mut::<3, 1>(3, j).copy_from(&z[j]);
            } else {
                jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&z[j]);
            }
        }
        Ok(LagrangeTerms { h, dh_dq, g, jacobian, potential })
    }

    /// Joint torques by the Lagrangian form, Korayem Eq. (5-1) (the reference for
    /// [`Self::inverse_dynamics`]).
    pub fn inverse_dynamics_lagrange(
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
        finite_or_overflow("Lagrange torques", self.lagrange_terms(q)?.torques(qd, qdd, ext))
    }

    /// Total mechanical energy `½ θ̇ᵀ H θ̇ + U` (J).
    pub fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Result<f64> {
        check_state(q, qd, None)?;
        let t = self.lagrange_terms(q)?;
        let e = t.kinetic_energy(qd) + t.potential;
        if e.is_finite() { Ok(e) } else { Err(super::DynamicsError::Overflow { what: "energy" }) }
    }
}
