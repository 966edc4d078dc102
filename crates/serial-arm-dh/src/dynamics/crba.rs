//! The composite-rigid-body algorithm for the joint-space mass matrix `H(q)` (Walker and Orin
//! 1982; Featherstone, *Rigid Body Dynamics Algorithms*, 2008, Table 6.2), in joint frames.
//!
//! A composite body is kept as mass `m`, first moment `h = m c` and inertia `I_O` about the
//! frame origin. Moving it to the parent frame by `x ↦ R x + p` (with `h' = R h`):
//! `m' = m`, `h'' = R h + m p`, `I_O'' = R I_O Rᵀ − (p h'ᵀ + h' pᵀ − 2 (p·h') 1) − m (p pᵀ − |p|² 1)`
//! (the parallel-axis theorem written for the first moment). The spatial force of the
//! composite body `i` moving with joint `i`'s unit motion is `n = I_O e_z`, `f = e_z × h`
//! (revolute) or `n = h × e_z`, `f = m e_z` (prismatic); `H_ij` is its projection on joint `j`'s
//! motion after carrying it inward to `J_j` (`f ↦ R f`, `n ↦ R n + p × R f`).

use super::error::Result;
use super::model::{DynamicChain, LinkStep, check_state};
use kin_core::dh::JointKind;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// The composite inertia about the parent origin, `R I_O Rᵀ − (p h'ᵀ + h' pᵀ − 2 (p·h') 1) −
/// m (p pᵀ − |p|² 1)` with `h' = R h` (module doc), written out for the six distinct entries of
/// the symmetric result (nalgebra's generic products compute all nine, several times).
#[inline(always)]
fn moved_inertia(
    r: &Matrix3<f64>,
    io: &Matrix3<f64>,
    rh: &Vector3<f64>,
    p: &Vector3<f64>,
    m: f64,
) -> Matrix3<f64> {
    let a = r * io; // A = R I_O
    let diag = 2.0 * p.dot(rh) + m * p.norm_squared();
    let e = |u: usize, v: usize| {
        a[(u, 0)] * r[(v, 0)] + a[(u, 1)] * r[(v, 1)] + a[(u, 2)] * r[(v, 2)]
            - (p[u] * rh[v] + rh[u] * p[v])
            - m * p[u] * p[v]
    };
    let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
    Matrix3::new(e(0, 0) + diag, xy, xz, xy, e(1, 1) + diag, yz, xz, yz, e(2, 2) + diag)
}

impl<const N: usize> DynamicChain<N> {
    /// The joint-space mass matrix `H(q)` of Korayem Eq. (5-1) by the composite-rigid-body
    /// algorithm: symmetric, positive definite where every joint moves some inertia.
    /// Allocation-free; `O(N²)`.
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>> {
        check_state(q, &SVector::zeros(), None)?;
        // No output check is needed: H is finite for every chain that builds. Its entries are
        // bounded by the composite inertias, at most N (I + m r²) with N <= 64, I <= 1e9,
        // m <= 1e6 kg and r <= N (2 MAX_LENGTH_M + MAX_JOINT_VALUE) ~ 1.3e8 m, about 1e24,
        // far below overflow (the hostile tests assert it). Checking 36 entries here cost a
        // sixth of the algorithm (criterion: 365 against 310 ns).
        let h = self.crba_unchecked(q);
        debug_assert!(h.iter().all(|x| x.is_finite()), "mass matrix not finite");
        Ok(h)
    }

    pub(crate) fn crba_unchecked(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let steps = self.steps(q);
        let mut mass: [f64; N] = core::array::from_fn(|i| self.bodies[i].mass);
        let mut h: [Vector3<f64>; N] = core::array::from_fn(|i| self.bodies[i].first_moment);
        let mut io: [Matrix3<f64>; N] = core::array::from_fn(|i| self.bodies[i].inertia_origin);
        for i in (1..N).rev() {
            let LinkStep { r, p } = steps[i];
            let m = mass[i];
            let rh = r * h[i];
            let moved = moved_inertia(&r, &io[i], &rh, &p, m);
            mass[i - 1] += m;
            h[i - 1] += rh + p * m;
            io[i - 1] += moved;
        }
        let ez = Vector3::z();
        let mut out = SMatrix::<f64, N, N>::zeros();
        for i in 0..N {
            let (mut f, mut n) = match self.bodies[i].joint {
                JointKind::Revolute => (ez.cross(&h[i]), io[i].column(2).into_owned()),
                JointKind::Prismatic => (ez * mass[i], h[i].cross(&ez)),
            };
            let project = |j: usize, f: &Vector3<f64>, n: &Vector3<f64>| match self.bodies[j].joint {
                JointKind::Revolute => n.z,
                JointKind::Prismatic => f.z,
            };
            out[(i, i)] = project(i, &f, &n);
            for j in (1..i).rev() {
                let LinkStep { r, p } = steps[j + 1];
                f = r * f;
                n = r * n + p.cross(&f);
                let v = project(j, &f, &n);
                out[(i, j)] = v;
                out[(j, i)] = v;
            }
            if i > 0 {
                // Into J_0 only the projected component is needed: the z rows of the same
                // products (f_z, or n_z = (R n)_z + (p × R f)_z).
                let LinkStep { r, p } = steps[1];
                let v = match self.bodies[0].joint {
                    JointKind::Revolute => {
                        let (fx, fy) = (r.row(0).dot(&f.transpose()), r.row(1).dot(&f.transpose()));
                        r.row(2).dot(&n.transpose()) + p.x * fy - p.y * fx
                    }
                    JointKind::Prismatic => r.row(2).dot(&f.transpose()),
                };
                out[(i, 0)] = v;
                out[(0, i)] = v;
            }
        }
        out
    }
}
