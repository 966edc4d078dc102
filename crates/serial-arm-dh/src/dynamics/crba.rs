//! The composite-rigid-body algorithm for the joint-space mass matrix `H(q)` (Walker and Orin
//! 1982; Featherstone, *Rigid Body Dynamics Algorithms*, 2008, Table 6.2), in joint frames,
//! with the elementary rotations of DH chains (Featherstone 2008, Sec. 6.2 and its remarks on
//! DH efficiency).
//!
//! Every step `J_{i-1} -> J_i` is `x ↦ Rx(β) (Rz(θ) x + t)` with `t = (a_f, 0, d)`: the joint
//! screw `Rz(θ) Tz(d)` and the constant `Tx(a_f) Rx(β)` of [`super::model`] (its module doc),
//! since `p = p_f + Rx(β) (0, 0, d) = Rx(β) t`. So each step is a rotation about z, a
//! translation in the x-z plane and a rotation about x, applied factor by factor.
//!
//! A composite body is kept as mass `m`, first moment `h = m c` and the six entries of its
//! symmetric inertia `I_O` about the frame origin. A rotation `R` maps `h ↦ R h`,
//! `I_O ↦ R I_O Rᵀ`; about a coordinate axis that turns two components of `h`, the off-plane
//! pair of `I_O` (like a vector) and its in-plane 2x2 block (by `cos²`, `sin²` and `cos sin`
//! of the angle). A translation `x ↦ x + t` maps `h ↦ h + m t`,
//! `I_O ↦ I_O + 2 (t·h) 1 − (t hᵀ + h tᵀ) + m (|t|² 1 − t tᵀ)` (the parallel-axis theorem
//! written for the first moment), which for `t = (a, 0, d)` touches each entry once.
//!
//! The spatial force of composite body `i` moving with joint `i`'s unit motion is
//! `n = I_O e_z`, `f = e_z × h` (revolute) or `n = h × e_z`, `f = m e_z` (prismatic); `H_ij`
//! is its projection on joint `j`'s motion after carrying it inward to `J_j` (`f ↦ R f`,
//! `n ↦ R n + p × R f`, again factor by factor: `n ↦ Rx(β) (Rz(θ) n + t × Rz(θ) f)`). For the
//! innermost [`DOT_LEVELS`] joints the carries stop at `J_L` (`L = DOT_LEVELS`) and the
//! projection is a dot product with joint `j`'s motion seen from `J_L` ([`Axis`]), computed
//! once per evaluation: the Jacobian-column form of `H_ij = S_jᵀ I_i S_i`.
//!
//! For six joints that is four full composite moves of about 85 operations and a partial one,
//! six force carries of 32 and nine dot products of 11. The composite moves form a chain, one
//! link after the other, so the dependency depth of a move matters as much as its operation
//! count (see [`super::elementary::rotate_block`]).

use super::elementary::{PlaneRotation, Sym3, Twist, rx_sym, rx_t_vec, rx_vec, rz_sym, rz_t_vec, rz_vec};
use super::error::Result;
use super::model::{Body, DynamicChain, check_positions};
use kin_core::dh::JointKind;
use nalgebra::{SMatrix, SVector, Vector3};

/// The step `J_{i-1} -> J_i` at the current joint value in elementary form,
/// `x ↦ Rx(β) (Rz(θ) x + (a, 0, d))` (module doc): the joint's rotation and offset, and the
/// link's constant `Rx(β)` and `a` (borrowed from its [`Body`]).
#[derive(Debug, Clone, Copy)]
struct ElementaryStep<'a> {
    z: PlaneRotation,
    d: f64,
    x: &'a Twist,
    a: f64,
}

impl<'a> ElementaryStep<'a> {
    #[inline(always)]
    fn new(b: &'a Body, q: f64, (s, c): (f64, f64)) -> Self {
        Self { z: PlaneRotation::new(c, s), d: b.offset(q), x: &b.rx_beta, a: b.a_f }
    }

    /// A composite body `(m, h, I_O)` of `J_i` moved to `J_{i-1}`: `(R h + m p, I_O'')` of the
    /// module doc, by `Rz(θ)`, the translation `t = (a, 0, d)` and `Rx(β)` in turn. With
    /// `h₁ = Rz h` and `h₂ = h₁ + m t`, the parallel-axis terms `2 (t·h₁) 1 − (t h₁ᵀ + h₁ tᵀ) +
    /// m (|t|² 1 − t tᵀ)` are `d (h₁ + h₂)_z`, `a (h₁ + h₂)_x` and their sum on the diagonal
    /// (x, z, y), `−a h₁_y`, `−(a h₂_z + d h₁_x)` and `−d h₁_y` off it (xy, xz, yz).
    #[inline(always)]
    fn move_composite(&self, m: f64, h: &Vector3<f64>, io: &Sym3) -> (Vector3<f64>, Sym3) {
        let (a, d) = (self.a, self.d);
        let h1 = rz_vec(&self.z, h);
        let i1 = rz_sym(&self.z, io);
        let h2 = Vector3::new(h1.x + m * a, h1.y, h1.z + m * d);
        let (dxx, dzz) = (d * (h1.z + h2.z), a * (h1.x + h2.x));
        let i2 = Sym3 {
            xx: i1.xx + dxx,
            yy: i1.yy + (dxx + dzz),
            zz: i1.zz + dzz,
            xy: i1.xy - a * h1.y,
            xz: i1.xz - (a * h2.z + d * h1.x),
            yz: i1.yz - d * h1.y,
        };
        (rx_vec(self.x, &h2), rx_sym(self.x, &i2))
    }

    /// A spatial force `(f, n)` (moment about the origin) of `J_i` carried to `J_{i-1}`:
    /// `f ↦ R f`, `n ↦ R n + p × R f` as `Rx(β) Rz(θ) f` and `Rx(β) (Rz(θ) n + t × Rz(θ) f)`.
    #[inline(always)]
    fn carry(&self, f: &Vector3<f64>, n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (a, d) = (self.a, self.d);
        let f1 = rz_vec(&self.z, f);
        let n0 = rz_vec(&self.z, n);
        // t × f1 with t = (a, 0, d).
        let n1 = Vector3::new(n0.x - d * f1.y, n0.y + d * f1.x - a * f1.z, n0.z + a * f1.y);
        (rx_vec(self.x, &f1), rx_vec(self.x, &n1))
    }
}

/// A joint's unit motion as a linear form on spatial forces given in some joint frame:
/// `H = u·n + w·f` for a force `(f, n)` (moment about that frame's origin).
type Axis = (Vector3<f64>, Vector3<f64>);

impl ElementaryStep<'_> {
    /// The parent joint's (`b`, of `J_{i-1}`) unit motion seen from `J_i`: carrying `(f, n)` to
    /// `J_{i-1}` and taking `n_z` (revolute) or `f_z` (prismatic) is
    /// `ẑ·(R n + p × R f) = (Rᵀ ẑ)·n + (Rᵀ (ẑ × p))·f`, or `(Rᵀ ẑ)·f`. With `R = Rx(β) Rz(θ)`,
    /// `p = Rx(β) t`: `Rᵀ ẑ = Rz(θ)ᵀ (0, sin β, cos β)`, `Rᵀ (ẑ × p) = Rz(θ)ᵀ (sin β d, cos β a,
    /// −sin β a)`.
    #[inline(always)]
    fn parent_axis(&self, b: &Body) -> Axis {
        let (z, x) = (&self.z, self.x);
        let x = x.rotation();
        let axis = rz_t_vec(z, &Vector3::new(0.0, x.s, x.c));
        match b.joint {
            JointKind::Revolute => {
                (axis, rz_t_vec(z, &Vector3::new(x.s * self.d, x.c * self.a, -x.s * self.a)))
            }
            JointKind::Prismatic => (Vector3::zeros(), axis),
        }
    }

    /// An axis `(u, w)` of `J_{i-1}` seen from `J_i`: with `f ↦ R f`, `n ↦ R n + p × R f`,
    /// `u·n + w·f` becomes `(Rᵀ u)·n + (Rᵀ (w + u × p))·f`; `u × p = Rx(β) ((Rx(β)ᵀ u) × t)`.
    #[inline(always)]
    fn carry_axis(&self, (u, w): &Axis) -> Axis {
        let (a, d) = (self.a, self.d);
        let (u1, w1) = (rx_t_vec(self.x, u), rx_t_vec(self.x, w));
        // + u1 × t with t = (a, 0, d).
        let w2 = Vector3::new(w1.x + d * u1.y, w1.y + a * u1.z - d * u1.x, w1.z - a * u1.y);
        (rz_t_vec(&self.z, &u1), rz_t_vec(&self.z, &w2))
    }
}

/// `(f, n)` projected on joint `b`'s unit motion: `n_z` (revolute) or `f_z` (prismatic).
#[inline(always)]
fn project(b: &Body, f: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    match b.joint {
        JointKind::Revolute => n.z,
        JointKind::Prismatic => f.z,
    }
}

/// How many of the innermost joints take their entries by [`Axis`] dot products instead of
/// force carries (module doc). For six joints, by operation count: 387 with one, 347 with two,
/// 369 with three (the axes seen from `J_L` cost a carry each to set up); two measured fastest.
const DOT_LEVELS: usize = 2;

impl<const N: usize> DynamicChain<N> {
    /// The joint-space mass matrix `H(q)` of Korayem Eq. (5-1) by the composite-rigid-body
    /// algorithm: symmetric, positive definite where every joint moves some inertia.
    /// Allocation-free; `O(N²)`.
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>> {
        // H is written in place, in the returned value: built in a local and moved into `Ok`,
        // its 288 bytes (N = 6) took a copy that waits on the stores before it (criterion:
        // about 20 ns). The check comes first, before `h` exists.
        check_positions(q)?;
        let mut h = Ok(SMatrix::zeros());
        if let Ok(m) = &mut h {
            self.fill_mass_matrix(q, m);
        }
        h
    }

    /// [`Self::mass_matrix`] written into `out` (every entry), for a caller that keeps one
    /// matrix across calls, as a controller does: no 288-byte result to move (N = 6). On an
    /// error `out` is left as it was.
    ///
    /// ```
    /// use serial_arm_dh::korayem::{self, anthropometry::{korayem_dynamic_chain, BodyParams}};
    /// let arm = korayem_dynamic_chain(&BodyParams::default())?;
    /// let q = korayem::Joints::repeat(0.3);
    /// let mut h = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    /// arm.mass_matrix_into(&q, &mut h)?;
    /// assert_eq!(h, arm.mass_matrix(&q)?);
    /// assert!(arm.mass_matrix_into(&korayem::Joints::repeat(f64::NAN), &mut h).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn mass_matrix_into(&self, q: &SVector<f64, N>, out: &mut SMatrix<f64, N, N>) -> Result<()> {
        check_positions(q)?;
        self.fill_mass_matrix(q, out);
        Ok(())
    }

    /// [`Self::crba_into`] on checked input. No output check is needed: H is finite for every
    /// chain that builds. Its entries are bounded by the composite inertias, at most
    /// N (I + m r²) with N <= 64, I <= 1e9, m <= 1e6 kg and r <= N (2 MAX_LENGTH_M +
    /// MAX_JOINT_VALUE) ~ 1.3e8 m, about 1e24, far below overflow (the hostile tests assert it).
    /// Checking 36 entries here cost a sixth of the algorithm (criterion: 365 against 310 ns).
    #[inline(always)]
    fn fill_mass_matrix(&self, q: &SVector<f64, N>, out: &mut SMatrix<f64, N, N>) {
        self.crba_into(q, out);
        debug_assert!(out.iter().all(|x| x.is_finite()), "mass matrix not finite");
    }

    /// `H(q)` on checked input ([`Self::crba_into`] into a new matrix).
    pub(crate) fn crba_unchecked(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let mut h = SMatrix::zeros();
        self.crba_into(q, &mut h);
        h
    }

    /// Featherstone's Table 6.2 on a serial chain, writing every entry of `out`: for
    /// `i = N−1 … 1`, composite body `i` is complete once its child has been added; it gives
    /// `H_ii` and the force `(f, n)` carried inward for `H_ij, j < i`, and is then moved into
    /// its parent. Composite body 0 gives only `H_00`, so the last move computes only that
    /// entry.
    fn crba_into(&self, q: &SVector<f64, N>, out: &mut SMatrix<f64, N, N>) {
        if N == 0 {
            return;
        }
        let angles: [f64; N] = core::array::from_fn(|i| self.bodies[i].angle(q[i]));
        let (s, c) = crate::trig::sin_cos_array(&angles);
        let steps: [ElementaryStep; N] =
            core::array::from_fn(|i| ElementaryStep::new(&self.bodies[i], q[i], (s[i], c[i])));
        // Composite body i: mass, first moment, inertia about the origin of J_i.
        let last = &self.bodies[N - 1];
        let (mut m, mut h, mut io) = (last.mass, last.first_moment, Sym3::from_matrix(&last.inertia_origin));
        // axes[k][j]: joint j's unit motion seen from J_k, for j < k <= levels, each from the
        // one seen from J_{k-1}.
        let levels = DOT_LEVELS.min(N - 1);
        // (Filled from literal zeros: `Vector3::zeros()` goes through an iterator that writes
        // each vector in two stores of different widths, and the copies of it into the array
        // then stall on store forwarding.)
        let zero = Vector3::new(0.0, 0.0, 0.0);
        let mut axes = [[(zero, zero); DOT_LEVELS]; DOT_LEVELS + 1];
        for k in 1..=levels {
            let seen_from_previous = axes[k - 1];
            for (j, axis) in axes[k].iter_mut().enumerate().take(k) {
                *axis = if j + 1 < k {
                    steps[k].carry_axis(&seen_from_previous[j])
                } else {
                    steps[k].parent_axis(&self.bodies[j])
                };
            }
        }
        for i in (1..N).rev() {
            // H_ii and the force F_i = (f, n) of joint i's unit motion.
            let (mut f, mut n) = match self.bodies[i].joint {
                JointKind::Revolute => (Vector3::new(-h.y, h.x, 0.0), Vector3::new(io.xz, io.yz, io.zz)),
                JointKind::Prismatic => (Vector3::new(0.0, 0.0, m), Vector3::new(h.y, -h.x, 0.0)),
            };
            out[(i, i)] = project(&self.bodies[i], &f, &n);
            // F_i carried inward down to J_stop, projected on each joint it reaches; then on
            // the joints below J_stop by their axes seen from there.
            let stop = levels.min(i);
            for j in (stop..i).rev() {
                (f, n) = steps[j + 1].carry(&f, &n);
                let v = project(&self.bodies[j], &f, &n);
                out[(i, j)] = v;
                out[(j, i)] = v;
            }
            for (j, (u, w)) in axes[stop].iter().enumerate().take(stop) {
                let v = u.dot(&n) + w.dot(&f);
                out[(i, j)] = v;
                out[(j, i)] = v;
            }
            // Composite body i into its parent.
            let parent = &self.bodies[i - 1];
            if i > 1 {
                let (h_moved, mut i_moved) = steps[i].move_composite(m, &h, &io);
                i_moved.add(&Sym3::from_matrix(&parent.inertia_origin));
                (m, h, io) = (m + parent.mass, h_moved + parent.first_moment, i_moved);
            } else {
                // H_00 is the z-z inertia (revolute) or the mass (prismatic) of composite body
                // 0; the other entries of the move are not computed.
                out[(0, 0)] = match parent.joint {
                    JointKind::Revolute => {
                        parent.inertia_origin[(2, 2)] + steps[1].move_composite(m, &h, &io).1.zz
                    }
                    JointKind::Prismatic => parent.mass + m,
                };
            }
        }
        if N == 1 {
            let b = &self.bodies[0];
            out[(0, 0)] = match b.joint {
                JointKind::Revolute => b.inertia_origin[(2, 2)],
                JointKind::Prismatic => b.mass,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::elementary::tests::{rotation, sym, twist};
    use kin_core::rotation::{rot_x, rot_z};
    use nalgebra::Matrix3;

    /// A step's composite move and force carry against the full-matrix forms of the module
    /// doc, with `R = Rx(β) Rz(θ)` and `p = p_f + Rx(β) (0, 0, d)` from kin-core's rotations.
    #[test]
    fn elementary_step_matches_full_matrices() {
        for beta in [1.1, 0.0, core::f64::consts::FRAC_PI_2, -core::f64::consts::FRAC_PI_2] {
            elementary_step_matches_full_matrices_at(beta);
        }
    }

    fn elementary_step_matches_full_matrices_at(beta: f64) {
        let (theta, a, d, m) = (-0.6, 0.27, -0.13, 1.7);
        let step = ElementaryStep { z: rotation(theta), x: &twist(beta), a, d };
        let r = rot_x(beta).into_inner() * rot_z(theta).into_inner();
        let p = Vector3::new(a, 0.0, 0.0) + rot_x(beta).into_inner() * Vector3::new(0.0, 0.0, d);
        let h = Vector3::new(0.05, -0.11, 0.2);
        let io = sym(9);
        let (h2, i2) = step.move_composite(m, &h, &io);
        let rh = r * h;
        let expected_i = r * io.to_matrix() * r.transpose() + Matrix3::identity() * (2.0 * p.dot(&rh))
            - (p * rh.transpose() + rh * p.transpose())
            + (Matrix3::identity() * p.norm_squared() - p * p.transpose()) * m;
        assert!((h2 - (rh + p * m)).amax() < 1e-15);
        assert!((i2.to_matrix() - expected_i).amax() < 1e-14, "{} vs {expected_i}", i2.to_matrix());
        let (f, n) = (Vector3::new(0.4, 1.5, -0.9), Vector3::new(-0.2, 0.6, 1.1));
        let (f2, n2) = step.carry(&f, &n);
        assert!((f2 - r * f).amax() < 1e-15);
        assert!((n2 - (r * n + p.cross(&(r * f)))).amax() < 1e-15);
        // The axes: projecting a force of J_i through them equals carrying it to J_{i-1} and
        // projecting it there (the parent joint revolute or prismatic), and an axis carried
        // outward once more equals carrying the force one step further in.
        let chain = crate::dynamics::model::tests::test_chain(true);
        let outer = ElementaryStep { z: rotation(0.4), x: &twist(-0.8), a: 0.11, d: 0.07 };
        let dot = |(u, w): &Axis, f: &Vector3<f64>, n: &Vector3<f64>| u.dot(n) + w.dot(f);
        for parent in [&chain.bodies[0], &chain.bodies[3]] {
            let axis = step.parent_axis(parent);
            assert!((dot(&axis, &f, &n) - project(parent, &f2, &n2)).abs() < 1e-15);
            let (f_in, n_in) = outer.carry(&f, &n);
            let carried = outer.carry_axis(&axis);
            assert!((dot(&carried, &f, &n) - dot(&axis, &f_in, &n_in)).abs() < 1e-15);
        }
        assert_eq!(chain.bodies[3].joint, JointKind::Prismatic);
    }
}
