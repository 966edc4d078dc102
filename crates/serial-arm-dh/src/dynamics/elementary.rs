//! The elementary rotations of the composite-rigid-body algorithm ([`super::crba`], its module
//! doc): plane rotations about z (the joint) and x (the link's twist) of vectors and of
//! symmetric matrices, entry by entry, and the twists that DH tables use by kind.

use nalgebra::{Matrix3, Vector3};

/// A symmetric 3x3 matrix (a composite inertia) by its six distinct entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sym3 {
    pub(crate) xx: f64,
    pub(crate) yy: f64,
    pub(crate) zz: f64,
    pub(crate) xy: f64,
    pub(crate) xz: f64,
    pub(crate) yz: f64,
}

impl Sym3 {
    /// The upper triangle of `m` (symmetric).
    #[inline(always)]
    pub(crate) fn from_matrix(m: &Matrix3<f64>) -> Self {
        Self { xx: m[(0, 0)], yy: m[(1, 1)], zz: m[(2, 2)], xy: m[(0, 1)], xz: m[(0, 2)], yz: m[(1, 2)] }
    }

    #[cfg(test)]
    pub(crate) fn to_matrix(self) -> Matrix3<f64> {
        Matrix3::new(self.xx, self.xy, self.xz, self.xy, self.yy, self.yz, self.xz, self.yz, self.zz)
    }

    #[inline(always)]
    pub(crate) fn add(&mut self, o: &Self) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }
}

/// A plane rotation by an angle `φ`: `cos φ`, `sin φ` and the products that rotate a
/// symmetric matrix (the module doc of [`super::crba`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlaneRotation {
    pub(crate) c: f64,
    pub(crate) s: f64,
    /// `cos² φ`, `sin² φ`, `cos φ sin φ`, `sin 2φ = 2 cos φ sin φ`, `cos 2φ = cos² φ − sin² φ`.
    cc: f64,
    ss: f64,
    cs: f64,
    s2: f64,
    c2: f64,
}

impl PlaneRotation {
    /// The rotation with these cosine and sine.
    #[inline(always)]
    pub(crate) fn new(c: f64, s: f64) -> Self {
        let (cc, ss, cs) = (c * c, s * s, c * s);
        Self { c, s, cc, ss, cs, s2: 2.0 * cs, c2: cc - ss }
    }

    /// `(cos φ, sin φ)`.
    #[cfg(test)]
    pub(crate) fn cos_sin(&self) -> (f64, f64) {
        (self.c, self.s)
    }
}

/// `Rz(φ) v`, with `Rz` as [`kin_core::rotation::rot_z`] defines it (tested against it).
#[inline(always)]
pub(crate) fn rz_vec(r: &PlaneRotation, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(r.c * v.x - r.s * v.y, r.s * v.x + r.c * v.y, v.z)
}

/// `Rx(φ) v`, with `Rx` as [`kin_core::rotation::rot_x`] defines it (tested against it): for a
/// quarter turn the signed swap of y and z that it is (no products).
#[inline(always)]
pub(crate) fn rx_vec(t: &Twist, v: &Vector3<f64>) -> Vector3<f64> {
    match t.kind {
        TwistKind::Zero => *v,
        TwistKind::Quarter => Vector3::new(v.x, -t.r.s * v.z, t.r.s * v.y),
        TwistKind::General => {
            let r = &t.r;
            Vector3::new(v.x, r.c * v.y - r.s * v.z, r.s * v.y + r.c * v.z)
        }
    }
}

/// `Rz(φ)ᵀ v` (tested against kin-core's `rot_z`).
#[inline(always)]
pub(crate) fn rz_t_vec(r: &PlaneRotation, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(r.c * v.x + r.s * v.y, r.c * v.y - r.s * v.x, v.z)
}

/// `Rx(φ)ᵀ v` (tested against kin-core's `rot_x`), by kind as [`rx_vec`].
#[inline(always)]
pub(crate) fn rx_t_vec(t: &Twist, v: &Vector3<f64>) -> Vector3<f64> {
    match t.kind {
        TwistKind::Zero => *v,
        TwistKind::Quarter => Vector3::new(v.x, t.r.s * v.z, -t.r.s * v.y),
        TwistKind::General => {
            let r = &t.r;
            Vector3::new(v.x, r.c * v.y + r.s * v.z, r.c * v.z - r.s * v.y)
        }
    }
}

/// The in-plane block `[[uu, uv], [uv, vv]]` of a symmetric matrix under the plane rotation
/// `P = [[c, -s], [s, c]]`, `P B Pᵀ`, returned as `(uu', vv', uv')`, product by product. The
/// composite inertias pass through two such blocks per link, one link after the other, so the
/// depth of the dependent operations (a product and two sums here) counts as much as their
/// number: the mean-and-deviator form (the deviator `((uu − vv)/2, uv)` turns by twice the
/// angle) takes eleven operations instead of fourteen but one sum more in depth, and measured
/// 4% slower over the whole algorithm.
#[inline(always)]
pub(crate) fn rotate_block(r: &PlaneRotation, uu: f64, vv: f64, uv: f64) -> (f64, f64, f64) {
    ((r.cc * uu + r.ss * vv) - r.s2 * uv, (r.ss * uu + r.cc * vv) + r.s2 * uv, r.cs * (uu - vv) + r.c2 * uv)
}

/// `Rz(φ) I Rzᵀ` (the module doc of [`super::crba`]).
#[inline(always)]
pub(crate) fn rz_sym(r: &PlaneRotation, i: &Sym3) -> Sym3 {
    let (xx, yy, xy) = rotate_block(r, i.xx, i.yy, i.xy);
    Sym3 { xx, yy, zz: i.zz, xy, xz: r.c * i.xz - r.s * i.yz, yz: r.s * i.xz + r.c * i.yz }
}

/// `Rx(φ) I Rxᵀ` (the module doc of [`super::crba`]), by kind as [`rx_vec`]: a quarter turn
/// swaps yy and zz and negates yz.
#[inline(always)]
pub(crate) fn rx_sym(t: &Twist, i: &Sym3) -> Sym3 {
    let r = &t.r;
    match t.kind {
        TwistKind::Zero => *i,
        TwistKind::Quarter => {
            Sym3 { xx: i.xx, yy: i.zz, zz: i.yy, xy: -r.s * i.xz, xz: r.s * i.xy, yz: -i.yz }
        }
        TwistKind::General => {
            let (yy, zz, yz) = rotate_block(r, i.yy, i.zz, i.yz);
            Sym3 { xx: i.xx, yy, zz, xy: r.c * i.xy - r.s * i.xz, xz: r.s * i.xy + r.c * i.xz, yz }
        }
    }
}

/// How a link's constant twist `Rx(β)` acts: most DH tables twist by 0 or ±π/2 only
/// (Featherstone 2008, Sec. 6.2), where the rotation is the identity or a signed swap of two
/// axes, with no products in the composite moves' chain of dependent operations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TwistKind {
    /// β = 0.
    Zero,
    /// β = ±π/2: cos β = 0, sin β = ±1.
    Quarter,
    /// Any other β.
    General,
}

/// A link's constant twist `Rx(β)`: its plane rotation and its [`TwistKind`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Twist {
    r: PlaneRotation,
    kind: TwistKind,
}

impl Twist {
    /// The twist with these cosine and sine. Within 1e-15 of a quarter turn or of none (a
    /// rotation matrix's entries at β = ±π/2 from a DH table are 6e-17 and 1, not 0 and 1), it
    /// is taken as exact: the change is below the matrix's own rounding.
    pub(crate) fn new(c: f64, s: f64) -> Self {
        const SNAP: f64 = 1e-15;
        let near = |x: f64, to: f64| (x - to).abs() <= SNAP;
        if near(c, 0.0) && near(s.abs(), 1.0) {
            Self { r: PlaneRotation::new(0.0, s.signum()), kind: TwistKind::Quarter }
        } else if near(s, 0.0) && near(c, 1.0) {
            Self { r: PlaneRotation::new(1.0, 0.0), kind: TwistKind::Zero }
        } else {
            Self { r: PlaneRotation::new(c, s), kind: TwistKind::General }
        }
    }

    /// The plane rotation by β.
    #[inline(always)]
    pub(crate) fn rotation(&self) -> &PlaneRotation {
        &self.r
    }

    /// `(cos β, sin β)`.
    #[cfg(test)]
    pub(crate) fn cos_sin(&self) -> (f64, f64) {
        self.r.cos_sin()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use kin_core::rotation::{rot_x, rot_z};

    pub(crate) fn sym(seed: u64) -> Sym3 {
        let r = kin_core::so3::random_rotation(seed, 3).to_rotation_matrix().into_inner();
        let d = Matrix3::from_diagonal(&Vector3::new(0.7, 1.3, 2.9));
        let mut m = r * d * r.transpose();
        m[(1, 0)] = m[(0, 1)];
        m[(2, 0)] = m[(0, 2)];
        m[(2, 1)] = m[(1, 2)];
        Sym3::from_matrix(&m)
    }

    pub(crate) fn rotation(phi: f64) -> PlaneRotation {
        let (s, c) = phi.sin_cos();
        PlaneRotation::new(c, s)
    }

    pub(crate) fn twist(beta: f64) -> Twist {
        let (s, c) = beta.sin_cos();
        Twist::new(c, s)
    }

    /// The twists that DH tables use are recognised, and only those.
    #[test]
    fn twists_by_kind() {
        use core::f64::consts::FRAC_PI_2;
        assert_eq!(twist(0.0).kind, TwistKind::Zero);
        assert_eq!(twist(FRAC_PI_2).kind, TwistKind::Quarter);
        assert_eq!(twist(-FRAC_PI_2).kind, TwistKind::Quarter);
        assert_eq!(twist(-FRAC_PI_2).cos_sin(), (0.0, -1.0));
        // The doc's "6e-17" (and ARCHITECTURE's 6.1e-17): the cosine of the double nearest π/2
        // is π/2 minus that double, FreeBSD msun's `pio2_lo` = 6.123 233 995 736 766e-17.
        assert!((FRAC_PI_2.cos() - 6.123_233_995_736_766e-17).abs() < 1e-31);
        for beta in [1e-9, FRAC_PI_2 + 1e-9, 3.0, core::f64::consts::PI, -0.7] {
            assert_eq!(twist(beta).kind, TwistKind::General, "{beta}");
        }
    }

    /// The elementary rotations against kin-core's `rot_z` and `rot_x`, the twists of every
    /// kind included.
    #[test]
    fn elementary_rotations_match_kin_core() {
        use core::f64::consts::FRAC_PI_2;
        let v = Vector3::new(0.3, -1.2, 0.8);
        for (k, phi) in [0.0, 0.7, -2.1, 3.0, 1e-9, FRAC_PI_2, -FRAC_PI_2].into_iter().enumerate() {
            let (r, t) = (rotation(phi), twist(phi));
            let (rz, rx) = (rot_z(phi).into_inner(), rot_x(phi).into_inner());
            assert!((rz_vec(&r, &v) - rz * v).amax() < 1e-15);
            assert!((rx_vec(&t, &v) - rx * v).amax() < 1e-15);
            assert!((rz_t_vec(&r, &v) - rz.transpose() * v).amax() < 1e-15);
            assert!((rx_t_vec(&t, &v) - rx.transpose() * v).amax() < 1e-15);
            let i = sym(k as u64);
            let m = i.to_matrix();
            assert!((rz_sym(&r, &i).to_matrix() - rz * m * rz.transpose()).amax() < 1e-14);
            assert!((rx_sym(&t, &i).to_matrix() - rx * m * rx.transpose()).amax() < 1e-14);
        }
    }
}
