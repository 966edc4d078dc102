//! A general serial chain of DH links: forward kinematics of every frame, the geometric Jacobian
//! and its time derivative, joint limits, and the chain-file description [`ChainSpec`] (parsed
//! by `workspace_sweep::figure::DesignFile::parse`, the workspace's one design-file parser).
//!
//! Conventions: link `i` (0-based) carries joint `i`; [`Frames::frame`]`(i)` is `0_T_i` (frame 0
//! is the base, frame `N` the end, the wrist for Korayem's arm). Per link, the convention decides
//! where joint `i`'s axis is: the z-axis of frame `i` for standard DH (`Rz(θ)` comes first), of
//! frame `i + 1` for modified DH (`Rz(θ) Tz(d)` come last). The Jacobian's rows 0-2 map joint
//! rates to the end point's linear velocity, rows 3-5 to the end frame's angular velocity, both in
//! the base frame.
//!
//! Everything here is allocation-free for a fixed `N`: stack matrices and arrays only.

use kin_core::dh::{DhConvention, DhLink, JointKind};
use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, SMatrix, SVector, Vector3};

use kin_core::input::Sci;

use crate::error::{ArmError, MAX_LENGTH_M, Result};
use crate::trig::sin_cos_array;

mod spec;
pub use spec::{ChainSpec, JointSpec};

/// Most joints of a chain.
pub const MAX_JOINTS: usize = 64;

/// The largest |DH angle| α or θ (rad) a link may have.
pub const MAX_ANGLE_RAD: f64 = 1e3;

/// The largest |joint value| (rad or m) a limit or a configuration may have: far beyond any
/// real range, small enough that sums over a chain stay finite and the trigonometry exact.
pub const MAX_JOINT_VALUE: f64 = 1e4;

/// The largest |joint rate| (rad/s or m/s) accepted.
pub const MAX_JOINT_RATE: f64 = 1e6;

/// Checks link `i`'s DH parameters: lengths a, d within ±[`MAX_LENGTH_M`], angles α, θ within
/// ±[`MAX_ANGLE_RAD`].
pub fn check_link(i: usize, l: &DhLink) -> Result<()> {
    let p = l.params;
    kin_core::input::in_range_at("DH length a (m) of joint", i, p.a, -MAX_LENGTH_M, MAX_LENGTH_M)?;
    kin_core::input::in_range_at("DH offset d (m) of joint", i, p.d, -MAX_LENGTH_M, MAX_LENGTH_M)?;
    kin_core::input::in_range_at("DH twist alpha (rad) of joint", i, p.alpha, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
    kin_core::input::in_range_at("DH angle theta (rad) of joint", i, p.theta, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
    Ok(())
}

/// Checks a configuration: every entry finite and within ±[`MAX_JOINT_VALUE`].
pub(crate) fn check_joints(name: &'static str, q: &[f64]) -> Result<()> {
    Ok(kin_core::input::bounded_all(name, q, MAX_JOINT_VALUE)?)
}

/// A rigid pose as a rotation matrix and a translation (`a_T_b`: maps b-coordinates into a).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation matrix (orthonormal, det +1).
    pub rotation: Matrix3<f64>,
    /// Translation (m).
    pub translation: Vector3<f64>,
}

impl Pose {
    /// The identity.
    pub fn identity() -> Self {
        Self { rotation: Matrix3::identity(), translation: Vector3::zeros() }
    }

    /// As an isometry (quaternion form).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        kin_core::dh::isometry(&Rotation3::from_matrix_unchecked(self.rotation), &self.translation)
    }

    /// As the 4x4 homogeneous matrix (the form of Korayem Eq. (3-3)).
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// The rotation as a [`Rotation3`].
    pub fn rotation3(&self) -> Rotation3<f64> {
        Rotation3::from_matrix_unchecked(self.rotation)
    }
}

/// Limits of one joint: radians for a revolute joint, metres for a prismatic one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Smallest allowed value.
    pub lower: f64,
    /// Largest allowed value.
    pub upper: f64,
}

impl JointLimits {
    /// Limits `[lower, upper]`, checked: not NaN, not crossed, each either infinite (no limit
    /// on that side) or within ±[`MAX_JOINT_VALUE`].
    pub fn new(lower: f64, upper: f64) -> Result<Self> {
        let side = |name, v: f64| {
            if v.is_infinite() {
                Ok(v)
            } else {
                kin_core::input::in_range(name, v, -MAX_JOINT_VALUE, MAX_JOINT_VALUE)
            }
        };
        side("joint lower limit (rad or m)", lower)?;
        side("joint upper limit (rad or m)", upper)?;
        if !(lower <= upper) {
            return Err(ArmError::InvalidChain {
                reason: format!("joint limits [{}, {}] are crossed", Sci(lower), Sci(upper)),
            });
        }
        Ok(Self { lower, upper })
    }

    /// No limits.
    pub fn unlimited() -> Self {
        Self { lower: f64::NEG_INFINITY, upper: f64::INFINITY }
    }

    /// Whether `q` lies within the limits.
    #[inline]
    pub fn contains(&self, q: f64) -> bool {
        q >= self.lower && q <= self.upper
    }
}

/// The frames `0_T_1 .. 0_T_N` of a chain at one configuration (frame 0, the base, is the identity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frames<const N: usize> {
    frames: [Pose; N],
}

impl<const N: usize> Frames<N> {
    /// `0_T_i` for `i` in `0..=N` (`i = 0` is the identity; out-of-range `i` gives the end frame).
    #[inline]
    pub fn frame(&self, i: usize) -> Pose {
        if i == 0 { Pose::identity() } else { self.frames[(i - 1).min(N - 1)] }
    }

    /// The end frame `0_T_N` (Korayem's `T_6^0`, Eq. (3-2)).
    #[inline]
    pub fn end(&self) -> Pose {
        self.frames[N - 1]
    }

    /// The origins of frames `0..=N` (m), for drawing the links as segments.
    pub fn origins(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        core::iter::once(Vector3::zeros()).chain(self.frames.iter().map(|f| f.translation))
    }
}

/// A serial chain of `N` DH links with joint limits.
///
/// ```
/// use serial_arm_dh::chain::{JointLimits, SerialChain};
/// use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
/// // A planar two-link arm (lengths 1 and 0.5) at q = (90°, -90°): the end is at (0.5, 1, 0).
/// let link = |a| DhLink {
///     params: DhParams::new(a, 0.0, 0.0, 0.0),
///     joint: JointKind::Revolute,
///     convention: DhConvention::Standard,
/// };
/// let chain = SerialChain::new("planar", [link(1.0), link(0.5)], [JointLimits::unlimited(); 2]).unwrap();
/// let q = nalgebra::Vector2::new(core::f64::consts::FRAC_PI_2, -core::f64::consts::FRAC_PI_2);
/// let p = chain.end_pose(&q).unwrap().translation;
/// assert!((p - nalgebra::Vector3::new(0.5, 1.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain<const N: usize> {
    name: String,
    links: [DhLink; N],
    limits: [JointLimits; N],
    /// `(cos α, sin α)` of each link, precomputed.
    cos_alpha: [f64; N],
    sin_alpha: [f64; N],
    /// 1 for a revolute joint, 0 for a prismatic one: the joint variable adds `revolute * q` to θ
    /// and `(1 - revolute) * q` to d, branch-free.
    revolute: [f64; N],
}

/// A joint axis in the base frame: a point on it and its unit direction.
struct Axis {
    point: Vector3<f64>,
    dir: Vector3<f64>,
}

impl<const N: usize> SerialChain<N> {
    /// A chain from its links and limits, checked: 1 to [`MAX_JOINTS`] joints, DH parameters
    /// bounded ([`check_link`]), limits as [`JointLimits::new`] accepts them.
    pub fn new(name: &str, links: [DhLink; N], limits: [JointLimits; N]) -> Result<Self> {
        kin_core::input::count("joints of a chain", N, 1, MAX_JOINTS)?;
        for (i, l) in links.iter().enumerate() {
            check_link(i, l)?;
        }
        for l in &limits {
            JointLimits::new(l.lower, l.upper)?;
        }
        Ok(Self::new_trusted(name, links, limits))
    }

    /// A chain from parameters known to be valid (finite, limits ordered, `N > 0`): the
    /// crate's own models.
    pub(crate) fn new_trusted(name: &str, links: [DhLink; N], limits: [JointLimits; N]) -> Self {
        let mut cos_alpha = [0.0; N];
        let mut sin_alpha = [0.0; N];
        let mut revolute = [0.0; N];
        for i in 0..N {
            (sin_alpha[i], cos_alpha[i]) = links[i].params.alpha.sin_cos();
            revolute[i] = if links[i].joint == JointKind::Revolute { 1.0 } else { 0.0 };
        }
        Self { name: name.to_string(), links, limits, cos_alpha, sin_alpha, revolute }
    }

    /// The chain's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The links, for code that works on any `&[DhLink]` (the dynamics, URDF export).
    pub fn links(&self) -> &[DhLink] {
        &self.links
    }

    /// The links as an array.
    pub fn link_array(&self) -> &[DhLink; N] {
        &self.links
    }

    /// The joint limits.
    pub fn limits(&self) -> &[JointLimits; N] {
        &self.limits
    }

    /// Lower limits as a vector.
    pub fn lower(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.limits[i].lower)
    }

    /// Upper limits as a vector.
    pub fn upper(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.limits[i].upper)
    }

    /// The same chain with other limits.
    pub fn with_limits(&self, limits: [JointLimits; N]) -> Result<Self> {
        Self::new(&self.name, self.links, limits)
    }

    /// Checks that `q` is finite and within the limits; the error names the first joint outside.
    pub fn check_limits(&self, q: &SVector<f64, N>) -> Result<()> {
        check_joints("joint value", q.as_slice())?;
        for i in 0..N {
            let l = self.limits[i];
            if !l.contains(q[i]) {
                return Err(ArmError::OutOfLimits { joint: i, value: q[i], lower: l.lower, upper: l.upper });
            }
        }
        Ok(())
    }

    /// Whether `q` lies within the limits.
    pub fn within_limits(&self, q: &SVector<f64, N>) -> bool {
        (0..N).all(|i| self.limits[i].contains(q[i]))
    }

    /// `q` clamped into the limits.
    pub fn clamp(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| q[i].clamp(self.limits[i].lower, self.limits[i].upper))
    }

    /// Every frame `0_T_i`, checked: `q` must be finite (limits are not enforced here).
    pub fn forward(&self, q: &SVector<f64, N>) -> Result<Frames<N>> {
        check_joints("joint value", q.as_slice())?;
        Ok(self.forward_unchecked(q))
    }

    /// The end pose `0_T_N`, checked: `q` must be finite. Korayem Eq. (3-2).
    pub fn end_pose(&self, q: &SVector<f64, N>) -> Result<Pose> {
        check_joints("joint value", q.as_slice())?;
        Ok(self.end_pose_unchecked(q))
    }

    /// The (θ, d) of every link at `q` and their sines and cosines of θ.
    #[inline(always)]
    fn joint_trig(&self, q: &SVector<f64, N>) -> ([f64; N], [f64; N], [f64; N]) {
        let mut theta = [0.0; N];
        let mut d = [0.0; N];
        for i in 0..N {
            let r = self.revolute[i];
            theta[i] = self.links[i].params.theta + r * q[i];
            d[i] = self.links[i].params.d + (1.0 - r) * q[i];
        }
        let (s, c) = sin_cos_array(&theta);
        (s, c, d)
    }

    /// Applies link `i`'s transform to the pose `(r, p)` in place.
    #[inline(always)]
    fn apply_link(&self, i: usize, r: &mut Matrix3<f64>, p: &mut Vector3<f64>, st: f64, ct: f64, d: f64) {
        let (ca, sa, a) = (self.cos_alpha[i], self.sin_alpha[i], self.links[i].params.a);
        let c0: Vector3<f64> = r.column(0).into();
        let c1: Vector3<f64> = r.column(1).into();
        let c2: Vector3<f64> = r.column(2).into();
        match self.links[i].convention {
            DhConvention::Standard => {
                // R Rz(θ) Rx(α); p + R (a cθ, a sθ, d).
                let u0 = c0 * ct + c1 * st;
                let u1 = c1 * ct - c0 * st;
                *p += u0 * a + c2 * d;
                r.set_column(0, &u0);
                r.set_column(1, &(u1 * ca + c2 * sa));
                r.set_column(2, &(c2 * ca - u1 * sa));
            }
            DhConvention::Modified => {
                // R Rx(α) Rz(θ); p + R (a, 0, 0) + R Rx(α) (0, 0, d).
                let v1 = c1 * ca + c2 * sa;
                let v2 = c2 * ca - c1 * sa;
                *p += c0 * a + v2 * d;
                r.set_column(0, &(c0 * ct + v1 * st));
                r.set_column(1, &(v1 * ct - c0 * st));
                r.set_column(2, &v2);
            }
        }
    }

    /// Every frame without the finite check (NaN in gives NaN out): for hot loops over
    /// validated inputs.
    #[inline]
    pub fn forward_unchecked(&self, q: &SVector<f64, N>) -> Frames<N> {
        let (s, c, d) = self.joint_trig(q);
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        let mut frames = [Pose::identity(); N];
        for i in 0..N {
            self.apply_link(i, &mut r, &mut p, s[i], c[i], d[i]);
            frames[i] = Pose { rotation: r, translation: p };
        }
        Frames { frames }
    }

    /// The origins of frames `1..=N` (the last is the end point) without the finite check: the
    /// link segments a sweep tests against a body, without storing the rotations.
    #[inline]
    pub fn origins_unchecked(&self, q: &SVector<f64, N>) -> [Vector3<f64>; N] {
        let (s, c, d) = self.joint_trig(q);
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        let mut origins = [Vector3::zeros(); N];
        for i in 0..N {
            self.apply_link(i, &mut r, &mut p, s[i], c[i], d[i]);
            origins[i] = p;
        }
        origins
    }

    /// The end pose without the finite check.
    #[inline]
    pub fn end_pose_unchecked(&self, q: &SVector<f64, N>) -> Pose {
        let (s, c, d) = self.joint_trig(q);
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        for i in 0..N {
            self.apply_link(i, &mut r, &mut p, s[i], c[i], d[i]);
        }
        Pose { rotation: r, translation: p }
    }

    /// The end point (m) without the finite check.
    #[inline]
    pub fn end_position_unchecked(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        self.end_pose_unchecked(q).translation
    }

    /// Joint `i`'s axis (a point on it and its unit direction) in the base frame.
    #[inline(always)]
    fn axis(&self, frames: &Frames<N>, i: usize) -> Axis {
        let f = match self.links[i].convention {
            DhConvention::Standard => frames.frame(i),
            DhConvention::Modified => frames.frame(i + 1),
        };
        Axis { point: f.translation, dir: f.rotation.column(2).into() }
    }

    /// Jacobian column of joint `j` evaluated at the point `at`.
    #[inline(always)]
    fn column(&self, ax: &Axis, j: usize, at: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        match self.links[j].joint {
            JointKind::Revolute => (ax.dir.cross(&(at - ax.point)), ax.dir),
            JointKind::Prismatic => (ax.dir, Vector3::zeros()),
        }
    }

    /// The 6xN geometric Jacobian in the base frame from precomputed frames.
    #[inline]
    pub fn jacobian_from_frames(&self, frames: &Frames<N>) -> SMatrix<f64, 6, N> {
        let pe = frames.end().translation;
        let mut j = SMatrix::<f64, 6, N>::zeros();
        for i in 0..N {
            let (lin, ang) = self.column(&self.axis(frames, i), i, &pe);
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&ang);
        }
        j
    }

    /// The 6xN geometric Jacobian in the base frame (rows: linear velocity of the end point, then
    /// angular velocity), checked: `q` must be finite.
    pub fn jacobian(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, 6, N>> {
        check_joints("joint value", q.as_slice())?;
        Ok(self.jacobian_unchecked(q))
    }

    /// The Jacobian without the finite check.
    #[inline]
    pub fn jacobian_unchecked(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.jacobian_from_frames(&self.forward_unchecked(q))
    }

    /// The position rows (3xN) of the Jacobian, with the end point, without the finite check.
    #[inline]
    pub fn position_jacobian_unchecked(&self, q: &SVector<f64, N>) -> (Vector3<f64>, SMatrix<f64, 3, N>) {
        let frames = self.forward_unchecked(q);
        let pe = frames.end().translation;
        let mut j = SMatrix::<f64, 3, N>::zeros();
        for i in 0..N {
            let (lin, _) = self.column(&self.axis(&frames, i), i, &pe);
            j.set_column(i, &lin);
        }
        (pe, j)
    }

    /// The time derivative `dJ/dt` of the geometric Jacobian along the joint velocity `qd`,
    /// so that the end's acceleration is `J q̈ + J̇ q̇`. Checked: `q`, `qd` finite.
    ///
    /// Joint `i`'s axis is fixed in the body before it, so its direction moves as
    /// `ż_i = ω_{i-1} × z_i` and its point with that body's velocity field; the column
    /// `z × (p_e - s)` differentiates to `ż × (p_e - s) + z × (ṗ_e - ṡ)`.
    pub fn jacobian_dot(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Result<SMatrix<f64, 6, N>> {
        check_joints("joint value", q.as_slice())?;
        kin_core::input::bounded_all("joint velocity", qd.as_slice(), MAX_JOINT_RATE)?;
        let frames = self.forward_unchecked(q);
        let pe = frames.end().translation;
        let axes: [Axis; N] = core::array::from_fn(|i| self.axis(&frames, i));
        let j = self.jacobian_from_frames(&frames);
        let jv = j * qd;
        let ve: Vector3<f64> = jv.fixed_rows::<3>(0).into();
        let mut jd = SMatrix::<f64, 6, N>::zeros();
        let mut omega = Vector3::zeros();
        for i in 0..N {
            let ax = &axes[i];
            // Velocity of the axis point as a point of the body before joint i.
            let mut sd = Vector3::zeros();
            for (k, axk) in axes.iter().enumerate().take(i) {
                sd += self.column(axk, k, &ax.point).0 * qd[k];
            }
            let zd = omega.cross(&ax.dir);
            let (lin, ang) = match self.links[i].joint {
                JointKind::Revolute => (zd.cross(&(pe - ax.point)) + ax.dir.cross(&(ve - sd)), zd),
                JointKind::Prismatic => (zd, Vector3::zeros()),
            };
            jd.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            jd.fixed_view_mut::<3, 1>(3, i).copy_from(&ang);
            if self.links[i].joint == JointKind::Revolute {
                omega += ax.dir * qd[i];
            }
        }
        Ok(jd)
    }

    /// The chain as its serde description.
    pub fn to_spec(&self) -> ChainSpec {
        ChainSpec::from(self)
    }
}

#[cfg(test)]
pub(crate) mod tests;
