//! A DH chain with inertias, precomputed for the recursive algorithms.
//!
//! Every DH link splits into a constant part and a screw about the joint's z axis:
//!
//! * standard DH `A = [Rz(θ) Tz(d)] · [Tx(a) Rx(α)]` — the screw first, then `post = Tx(a) Rx(α)`;
//! * modified DH `A = [Rx(α) Tx(a)] · [Rz(θ) Tz(d)]` — `pre = Rx(α) Tx(a)`, then the screw.
//!
//! The recursive algorithms work in *joint frames* `J_i = F_{i-1} · pre_i · Rz(θ_i) Tz(d_i)`,
//! rigidly attached to link `i` (`F_i = J_i · post_i`), whose z axis is joint `i`'s axis
//! through their origin. Between two joint frames there is a constant transform
//! `X_i = post_{i-1} · pre_i` followed by the joint screw, whatever the convention of either
//! link. Both constant parts come from [`kin_core::dh::DhParams::transform`] (with θ = d = 0),
//! so no DH convention is re-derived here.
//!
//! Each constant part is `Tx(a) Rx(α)` (standard `post`) or `Rx(α) Tx(a)` (modified `pre`),
//! the same isometry since `Rx` fixes the x axis; and `Tx`, `Rx` commute. So every
//! `X_i = post_{i-1} · pre_i` is `Tx(a_f) Rx(β)` with `a_f` and `β` the sums of the `a` and `α`
//! of its (at most two) parts: `R_f = Rx(β)`, `p_f = (a_f, 0, 0)`. The composite-rigid-body
//! algorithm uses that form (its elementary rotations are cheap); it is read off `R_f, p_f` at
//! construction and checked there (debug assertion) and in the tests.

use super::elementary::Twist;
use super::error::{DynamicsError, Result};
use super::inertia::LinkInertia;
use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use nalgebra::{Isometry3, Matrix3, SVector, Vector3};

/// Standard gravity (m/s²), ISO 80000-3.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// One link in joint-frame form (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    /// Rotation of the constant transform `X_i` from `J_{i-1}` to the pre-joint frame.
    pub(crate) rf: Matrix3<f64>,
    /// Translation of `X_i`.
    pub(crate) pf: Vector3<f64>,
    /// Fixed joint angle θ (rad); the joint variable adds to it for a revolute joint.
    pub(crate) theta0: f64,
    /// Fixed offset d; the joint variable adds to it for a prismatic joint.
    pub(crate) d0: f64,
    /// Revolute or prismatic.
    pub(crate) joint: JointKind,
    /// Mass (kg).
    pub(crate) mass: f64,
    /// Whether the link has mass or inertia (massless links are skipped by the recursions).
    pub(crate) massive: bool,
    /// Centre of mass in `J_i` (m).
    pub(crate) com: Vector3<f64>,
    /// First moment of mass `m c` in `J_i` (kg m).
    pub(crate) first_moment: Vector3<f64>,
    /// Inertia about the centre of mass, `J_i` axes (kg m²).
    pub(crate) inertia_com: Matrix3<f64>,
    /// Inertia about the origin of `J_i` (kg m²).
    pub(crate) inertia_origin: Matrix3<f64>,
    /// `R_f = Rx(β)` and `p_f = (a_f, 0, 0)` (module doc): the rotation by β.
    pub(crate) rx_beta: Twist,
    /// `a_f`, the x component of `p_f` (its others are zero).
    pub(crate) a_f: f64,
}

/// `(β, a_f)` of a constant transform `R_f = Rx(β)`, `p_f = (a_f, 0, 0)` (module doc), read off
/// its matrix (`cos β = R_f[1][1]`, `sin β = R_f[2][1]`) and vector.
fn x_axis_form(rf: &Matrix3<f64>, pf: &Vector3<f64>) -> (Twist, f64) {
    let (c, s) = (rf[(1, 1)], rf[(2, 1)]);
    debug_assert!(
        (rf - kin_core::rotation::rot_x(s.atan2(c)).into_inner()).amax() < 1e-15
            && pf.y.abs() < 1e-15 * (1.0 + pf.x.abs())
            && pf.z.abs() < 1e-15 * (1.0 + pf.x.abs()),
        "a DH joint-frame step is not Tx(a) Rx(beta): {rf} {pf}"
    );
    (Twist::new(c, s), pf.x)
}

/// The rotation and translation of `J_{i-1} -> J_i` at joint value `q`: `R = R_f Rz(θ)`,
/// `p = p_f + R_f (0, 0, d)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinkStep {
    pub(crate) r: Matrix3<f64>,
    pub(crate) p: Vector3<f64>,
}

/// `R Rz(θ)` from `cos θ, sin θ`, with `Rz` as [`kin_core::rotation::rot_z`] defines it
/// (`[[c, -s, 0], [s, c, 0], [0, 0, 1]]`): the first two columns of `R` turn, the third stays.
/// Local because kin-core's DH transforms return `Isometry3` (a quaternion), which is too slow
/// for the recursive algorithms; tested against `rot_z` below.
#[inline(always)]
pub(crate) fn mul_rot_z(r: &Matrix3<f64>, c: f64, s: f64) -> Matrix3<f64> {
    let c0 = r.column(0);
    let c1 = r.column(1);
    let x = c0 * c + c1 * s;
    let y = c1 * c - c0 * s;
    Matrix3::from_columns(&[x, y, r.column(2).into_owned()])
}

impl Body {
    /// The joint angle θ at joint value `q`.
    #[inline(always)]
    pub(crate) fn angle(&self, q: f64) -> f64 {
        match self.joint {
            JointKind::Revolute => self.theta0 + q,
            JointKind::Prismatic => self.theta0,
        }
    }

    /// The joint offset d at joint value `q`.
    #[inline(always)]
    pub(crate) fn offset(&self, q: f64) -> f64 {
        match self.joint {
            JointKind::Revolute => self.d0,
            JointKind::Prismatic => self.d0 + q,
        }
    }

    /// The step `J_{i-1} -> J_i` at joint value `q`, given `(sin θ, cos θ)` of its angle
    /// ([`Body::angle`]).
    #[inline(always)]
    fn step_with(&self, q: f64, (s, c): (f64, f64)) -> LinkStep {
        LinkStep { r: mul_rot_z(&self.rf, c, s), p: self.pf + self.rf.column(2) * self.offset(q) }
    }

    /// The step `J_{i-1} -> J_i` at joint value `q`.
    #[cfg(test)]
    pub(crate) fn step(&self, q: f64) -> LinkStep {
        self.step_with(q, crate::trig::sin_cos(self.angle(q)))
    }
}

impl<const N: usize> DynamicChain<N> {
    /// Every step `J_{i-1} -> J_i` at `q`, with all the sines and cosines in one branch-free pass
    /// ([`kin_core::trig::sin_cos_array`], the same bits as the scalar form).
    #[inline(always)]
    pub(crate) fn steps(&self, q: &SVector<f64, N>) -> [LinkStep; N] {
        // Loops over arrays, not `core::array::from_fn`, whose closures were left out of line
        // (perf, issue 12).
        let mut angles = [0.0; N];
        for (i, a) in angles.iter_mut().enumerate() {
            *a = self.bodies[i].angle(q[i]);
        }
        let (s, c) = crate::trig::sin_cos_array(&angles);
        let mut steps = [LinkStep { r: Matrix3::zeros(), p: Vector3::zeros() }; N];
        for (i, step) in steps.iter_mut().enumerate() {
            *step = self.bodies[i].step_with(q[i], (s[i], c[i]));
        }
        steps
    }
}

/// Splits a DH link into `(pre, post)`, its constant isometries before and after the joint
/// screw `Rz(θ) Tz(d)` (see the module doc): kin-core's transform at θ = d = 0 on one side,
/// the identity on the other.
pub fn split_dh_link(link: &DhLink) -> (Isometry3<f64>, Isometry3<f64>) {
    let fixed = DhParams::new(link.params.a, link.params.alpha, 0.0, 0.0).transform(link.convention);
    match link.convention {
        DhConvention::Standard => (Isometry3::identity(), fixed),
        DhConvention::Modified => (fixed, Isometry3::identity()),
    }
}

/// A serial DH chain of `N` joints with an inertial model per link, ready for the dynamics
/// algorithms (`lagrange.rs`, `rnea.rs`, `crba.rs`, `forward.rs`).
///
/// Gravity is a base-frame acceleration vector (default `(0, 0, -g0)`: Korayem's z axis is
/// cranial, Sec. 3). Everything is stored on the stack; no algorithm allocates.
///
/// ```
/// use serial_arm_dh::dynamics::{DynamicChain, LinkInertia};
/// use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
/// use nalgebra::{Vector1, Vector3};
/// // A 1 kg point pendulum of length 0.5 m, its axis horizontal (α = 90° turns z to horizontal).
/// let link = DhLink { params: DhParams::new(0.5, 0.0, 0.0, 0.0), joint: JointKind::Revolute,
///                     convention: DhConvention::Standard };
/// let base_axis_horizontal = nalgebra::Vector3::new(0.0, -9.81, 0.0); // gravity along -y
/// let arm = DynamicChain::new([link], [LinkInertia::point(1.0, Vector3::zeros())])
///     .unwrap().with_gravity(base_axis_horizontal).unwrap();
/// let tau = arm.inverse_dynamics(&Vector1::new(0.0), &Vector1::zeros(), &Vector1::zeros(), None).unwrap();
/// assert!((tau[0] - 9.81 * 0.5).abs() < 1e-12); // holding the horizontal pendulum
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicChain<const N: usize> {
    pub(crate) links: [DhLink; N],
    pub(crate) inertia: [LinkInertia; N],
    pub(crate) gravity: Vector3<f64>,
    pub(crate) bodies: [Body; N],
    /// `post_N`: from the last joint frame `J_N` to the end frame `F_N`.
    pub(crate) tool_r: Matrix3<f64>,
    pub(crate) tool_p: Vector3<f64>,
}

impl<const N: usize> DynamicChain<N> {
    /// Builds the chain, checking every DH parameter is bounded ([`crate::chain::check_link`])
    /// and every link a physical body
    /// ([`LinkInertia::validate`]). Gravity defaults to `(0, 0, -9.80665)` m/s².
    pub fn new(links: [DhLink; N], inertia: [LinkInertia; N]) -> Result<Self> {
        kin_core::input::count("joints of a chain", N, 1, crate::chain::MAX_JOINTS)?;
        for (i, (l, b)) in links.iter().zip(&inertia).enumerate() {
            crate::chain::check_link(i, l)?;
            b.validate(i)?;
        }
        let mut bodies = [Body {
            rf: Matrix3::identity(),
            pf: Vector3::zeros(),
            theta0: 0.0,
            d0: 0.0,
            joint: JointKind::Revolute,
            mass: 0.0,
            massive: false,
            com: Vector3::zeros(),
            first_moment: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
            inertia_origin: Matrix3::zeros(),
            rx_beta: Twist::new(1.0, 0.0),
            a_f: 0.0,
        }; N];
        let mut prev_post = Isometry3::identity();
        for (i, (l, b)) in links.iter().zip(&inertia).enumerate() {
            let (pre, post) = split_dh_link(l);
            let x = prev_post * pre;
            let post_r = post.rotation.to_rotation_matrix().into_inner();
            let in_joint = b.transformed(&post_r, &post.translation.vector);
            let (rf, pf) = (x.rotation.to_rotation_matrix().into_inner(), x.translation.vector);
            let (rx_beta, a_f) = x_axis_form(&rf, &pf);
            bodies[i] = Body {
                rf,
                pf,
                theta0: l.params.theta,
                d0: l.params.d,
                joint: l.joint,
                mass: in_joint.mass,
                massive: in_joint.mass > 0.0 || in_joint.inertia.iter().any(|v| *v != 0.0),
                com: in_joint.com,
                first_moment: in_joint.com * in_joint.mass,
                inertia_com: in_joint.inertia,
                inertia_origin: in_joint.inertia_about_origin(),
                rx_beta,
                a_f,
            };
            prev_post = post;
        }
        Ok(Self {
            links,
            inertia,
            gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
            bodies,
            tool_r: prev_post.rotation.to_rotation_matrix().into_inner(),
            tool_p: prev_post.translation.vector,
        })
    }

    /// Builds the chain from slices, which must both have `N` entries.
    pub fn from_slices(links: &[DhLink], inertia: &[LinkInertia]) -> Result<Self> {
        let links: [DhLink; N] = links.try_into().map_err(|_| DynamicsError::LengthMismatch {
            what: "DH links",
            expected: N,
            got: links.len(),
        })?;
        let inertia: [LinkInertia; N] = inertia.try_into().map_err(|_| DynamicsError::LengthMismatch {
            what: "link inertias",
            expected: N,
            got: inertia.len(),
        })?;
        Self::new(links, inertia)
    }

    /// The dynamics of a kinematic [`crate::chain::SerialChain`] with these link inertias.
    pub fn from_chain(chain: &crate::chain::SerialChain<N>, inertia: [LinkInertia; N]) -> Result<Self> {
        Self::new(*chain.link_array(), inertia)
    }

    /// The same chain under another gravity vector (base frame, m/s²; must be finite).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Result<Self> {
        kin_core::input::bounded_all("gravity (m/s^2)", gravity.as_slice(), MAX_GRAVITY)?;
        self.gravity = gravity;
        Ok(self)
    }

    /// The DH links.
    pub fn links(&self) -> &[DhLink; N] {
        &self.links
    }

    /// The inertial parameters, each in its link's DH frame.
    pub fn inertia(&self) -> &[LinkInertia; N] {
        &self.inertia
    }

    /// The gravity vector (base frame, m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Total mass of the links (kg).
    pub fn total_mass(&self) -> f64 {
        self.inertia.iter().map(|b| b.mass).sum()
    }

    /// Base-frame pose of every DH frame `F_1..F_N` through kin-core's link transforms
    /// ([`DhLink::transform`], Korayem Eq. (3-2) for the last one).
    pub fn frames(&self, q: &SVector<f64, N>) -> [Isometry3<f64>; N] {
        let mut out = [Isometry3::identity(); N];
        let mut t = Isometry3::identity();
        for (i, l) in self.links.iter().enumerate() {
            t *= l.transform(q[i]);
            out[i] = t;
        }
        out
    }
}

/// The largest |gravity| component accepted (m/s²).
pub const MAX_GRAVITY: f64 = 1e6;

/// The largest |joint acceleration| (rad/s² or m/s²) or |joint torque| (N m or N) accepted.
pub const MAX_ACCELERATION: f64 = 1e9;

/// Checks that the joint state vectors are finite and bounded (named in the error): positions
/// within ±[`crate::chain::MAX_JOINT_VALUE`], rates within ±[`crate::chain::MAX_JOINT_RATE`],
/// accelerations within ±[`MAX_ACCELERATION`].
pub(crate) fn check_state<const N: usize>(
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: Option<&SVector<f64, N>>,
) -> Result<()> {
    use kin_core::input::bounded_all;
    check_positions(q)?;
    bounded_all("q_dot (rad/s or m/s)", qd.as_slice(), crate::chain::MAX_JOINT_RATE)?;
    if let Some(a) = qdd {
        bounded_all("q_ddot (rad/s^2 or m/s^2)", a.as_slice(), MAX_ACCELERATION)?;
    }
    Ok(())
}

/// Checks that the joint positions are finite and within ±[`crate::chain::MAX_JOINT_VALUE`]
/// (the position part of [`check_state`]).
pub(crate) fn check_positions<const N: usize>(q: &SVector<f64, N>) -> Result<()> {
    kin_core::input::bounded_all("q (rad or m)", q.as_slice(), crate::chain::MAX_JOINT_VALUE)?;
    Ok(())
}

/// `Ok(v)` if every entry of `v` is finite, else [`DynamicsError::Overflow`] naming `what`.
pub(crate) fn finite_or_overflow<const R: usize, const C: usize>(
    what: &'static str,
    v: nalgebra::SMatrix<f64, R, C>,
) -> Result<nalgebra::SMatrix<f64, R, C>> {
    if v.iter().all(|x| x.is_finite()) { Ok(v) } else { Err(DynamicsError::Overflow { what }) }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use kin_core::rotation::rot_z;

    /// A generic 6-link test chain: mixed twists, offsets, both conventions, a prismatic
    /// joint, every link massive with a full (non-diagonal) inertia tensor.
    pub(crate) fn test_chain(modified_and_prismatic: bool) -> DynamicChain<6> {
        use DhConvention::{Modified, Standard};
        use JointKind::{Prismatic, Revolute};
        let specs: [(f64, f64, f64, f64); 6] = [
            (0.05, 1.2, 0.10, 0.3),
            (0.30, -0.4, 0.02, -0.2),
            (0.02, 1.45, 0.0, 0.5),
            (0.0, -1.1, 0.25, 0.0),
            (0.12, 0.7, -0.03, 1.0),
            (0.08, 0.0, 0.05, -0.6),
        ];
        let links = core::array::from_fn(|i| {
            let (a, alpha, d, theta) = specs[i];
            let convention = if modified_and_prismatic && i % 2 == 1 { Modified } else { Standard };
            let joint = if modified_and_prismatic && i == 3 { Prismatic } else { Revolute };
            DhLink { params: DhParams::new(a, alpha, d, theta), joint, convention }
        });
        let inertia = core::array::from_fn(|i| {
            let k = i as f64;
            let m = 1.5 - 0.2 * k;
            let r = kin_core::so3::random_rotation(7, i as u64).to_rotation_matrix().into_inner();
            let d = Matrix3::from_diagonal(&Vector3::new(0.010 + 0.002 * k, 0.012, 0.006 + 0.001 * k));
            LinkInertia {
                mass: m,
                com: Vector3::new(-0.05 + 0.01 * k, 0.02, 0.03 - 0.01 * k),
                inertia: r * d * r.transpose(),
            }
        });
        DynamicChain::new(links, inertia).unwrap_or_else(|e| panic!("test chain: {e}"))
    }

    #[test]
    fn mul_rot_z_matches_kin_core() {
        let r = kin_core::so3::random_rotation(1, 2).to_rotation_matrix().into_inner();
        let (s, c) = 0.7f64.sin_cos();
        assert!((mul_rot_z(&r, c, s) - r * rot_z(0.7).into_inner()).norm() < 1e-15);
    }

    /// Every constant step is `R_f = Rx(β)`, `p_f = (a_f, 0, 0)` (module doc), with `β` and
    /// `a_f` summed from the DH parameters here, independently of the construction: all
    /// standard, all modified, and mixed (with a prismatic joint).
    #[test]
    fn constant_steps_are_x_axis_screws() {
        let mut all_modified = test_chain(false);
        for l in &mut all_modified.links {
            l.convention = DhConvention::Modified;
        }
        let all_modified = DynamicChain::new(all_modified.links, all_modified.inertia).unwrap();
        for chain in [test_chain(false), test_chain(true), all_modified] {
            check_x_axis_screws(&chain);
        }
    }

    fn check_x_axis_screws<const N: usize>(chain: &DynamicChain<N>) {
        use kin_core::rotation::rot_x;
        for (i, b) in chain.bodies.iter().enumerate() {
            let (mut beta, mut a) = (0.0, 0.0);
            if i > 0 && chain.links[i - 1].convention == DhConvention::Standard {
                beta += chain.links[i - 1].params.alpha;
                a += chain.links[i - 1].params.a;
            }
            if chain.links[i].convention == DhConvention::Modified {
                beta += chain.links[i].params.alpha;
                a += chain.links[i].params.a;
            }
            assert!((b.rf - rot_x(beta).into_inner()).amax() < 1e-15, "link {i}: {}", b.rf);
            assert!((b.pf - Vector3::new(a, 0.0, 0.0)).amax() < 1e-15, "link {i}: {}", b.pf);
            let (c, s) = b.rx_beta.cos_sin();
            assert!((c - beta.cos()).abs() < 1e-15 && (s - beta.sin()).abs() < 1e-15, "link {i}");
            assert_eq!(b.a_f, b.pf.x);
        }
    }

    #[test]
    fn joint_frame_steps_compose_to_the_dh_frames() {
        for flag in [false, true] {
            let chain = test_chain(flag);
            let q = SVector::<f64, 6>::from_fn(|i, _| 0.3 * i as f64 - 0.7);
            let frames = chain.frames(&q);
            let (mut r, mut p) = (Matrix3::identity(), Vector3::zeros());
            for (i, b) in chain.bodies.iter().enumerate() {
                let s = b.step(q[i]);
                p += r * s.p;
                r *= s.r;
                // F_i = J_i post_i: compare after applying post_i (the next link's tool part).
                let post = split_dh_link(&chain.links[i]).1;
                let pr = post.rotation.to_rotation_matrix().into_inner();
                let f_r = r * pr;
                let f_p = p + r * post.translation.vector;
                assert!((f_r - frames[i].rotation.to_rotation_matrix().into_inner()).norm() < 1e-14);
                assert!((f_p - frames[i].translation.vector).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn built_from_the_kinematic_chain() {
        let links = test_chain(false).links;
        let arm = crate::chain::SerialChain::new("test", links, [crate::chain::JointLimits::unlimited(); 6])
            .unwrap();
        let c = DynamicChain::from_chain(&arm, [LinkInertia::point(1.0, Vector3::zeros()); 6]).unwrap();
        assert_eq!(c.links(), arm.link_array());
    }

    #[test]
    fn bad_models_are_rejected() {
        let c = test_chain(false);
        let mut inertia = c.inertia;
        inertia[4].mass = f64::NAN;
        assert!(matches!(DynamicChain::new(c.links, inertia), Err(DynamicsError::BadMass { link: 4, .. })));
        let mut links = c.links;
        links[2].params.a = f64::INFINITY;
        let e = DynamicChain::new(links, c.inertia).unwrap_err();
        assert!(
            matches!(
                e,
                DynamicsError::Input(kin_core::InputError::NonFinite {
                    index: kin_core::input::At(Some(2)),
                    ..
                })
            ),
            "{e}"
        );
        let e = DynamicChain::<6>::from_slices(&c.links[..5], &c.inertia).unwrap_err();
        assert!(e.to_string().contains("expected 6 entries, got 5"), "{e}");
        assert!(c.with_gravity(Vector3::new(0.0, f64::NAN, 0.0)).is_err());
    }
}
