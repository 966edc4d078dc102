//! `Chain`: the general DH chain of serial-arm-dh (any number of joints from 1 to
//! [`MAX_DOF`]), built from a DH table, a list of joint dicts or a chain file.
//!
//! `serial_arm_dh::SerialChain<N>` is generic in the joint count; [`AnyChain`] holds one of
//! each size and [`dispatch!`] runs a generic function on whichever it holds.

mod batch;
mod dynamics;

use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use nalgebra::{SMatrix, SVector, Vector3};
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use serial_arm_dh::inverse::{IkParams, solve_pose, solve_position};
use serial_arm_dh::workspace::{Torso, WorkspaceSpec, close, sweep};
use serial_arm_dh::{ChainSpec, JointLimits, Pose, SerialChain};

use crate::arrays::{self, Matrix, Tensor, Vector};
use crate::errors::{Fault, IntoPy, detached, input};

pub use dynamics::Dynamics;

/// The most joints a Python chain may have (the sizes compiled in).
pub const MAX_DOF: usize = 8;

macro_rules! any_chain {
    ($($v:ident $n:literal),*) => {
        /// A serial chain of 1 to [`MAX_DOF`] joints.
        #[derive(Debug, Clone)]
        pub enum AnyChain { $(
            #[doc = concat!("A chain of ", stringify!($n), " joints.")]
            $v(SerialChain<$n>)
        ),* }

        impl AnyChain {
            /// A chain from links and limits (as many of each as joints).
            pub fn new(name: &str, links: &[DhLink], limits: &[JointLimits]) -> Result<Self, Fault> {
                match links.len() {
                    $($n => Ok(AnyChain::$v(SerialChain::new(
                        name,
                        links.try_into().map_err(|_| Fault::input("links"))?,
                        limits.try_into().map_err(|_| Fault::input("limits"))?,
                    )?)),)*
                    n => Err(Fault::input(format!("a chain of {n} joints: 1 to {MAX_DOF} are supported"))),
                }
            }

            /// A chain from a chain file's description.
            pub fn from_spec(spec: &ChainSpec) -> Result<Self, Fault> {
                match spec.dof() {
                    $($n => Ok(AnyChain::$v(spec.build::<$n>()?)),)*
                    n => Err(Fault::input(format!("chain '{}' has {n} joints: 1 to {MAX_DOF} are supported", spec.name))),
                }
            }
        }

    };
}

/// Runs `$f(chain, args...)` on the chain inside, whatever its size.
macro_rules! dispatch {
    ($c:expr, $f:ident($($arg:expr),*)) => {
        match $c {
            AnyChain::C1(c) => $f(c, $($arg),*),
            AnyChain::C2(c) => $f(c, $($arg),*),
            AnyChain::C3(c) => $f(c, $($arg),*),
            AnyChain::C4(c) => $f(c, $($arg),*),
            AnyChain::C5(c) => $f(c, $($arg),*),
            AnyChain::C6(c) => $f(c, $($arg),*),
            AnyChain::C7(c) => $f(c, $($arg),*),
            AnyChain::C8(c) => $f(c, $($arg),*),
        }
    };
}

any_chain!(C1 1, C2 2, C3 3, C4 4, C5 5, C6 6, C7 7, C8 8);
pub(crate) use dispatch;

fn dof_of<const N: usize>(_: &SerialChain<N>) -> usize {
    N
}
fn links_of<const N: usize>(c: &SerialChain<N>) -> Vec<DhLink> {
    c.links().to_vec()
}
fn limits_of<const N: usize>(c: &SerialChain<N>) -> Vec<JointLimits> {
    c.limits().to_vec()
}
fn spec_of<const N: usize>(c: &SerialChain<N>) -> ChainSpec {
    c.to_spec()
}

/// The joint vector of `q` for a chain of `N` joints.
pub(crate) fn joints<const N: usize>(name: &str, q: &[f64]) -> Result<SVector<f64, N>, Fault> {
    if q.len() != N {
        return Err(Fault::input(format!("{name}: expected {N} joint values, got {}", q.len())));
    }
    Ok(SVector::from_column_slice(q))
}

/// Row-major 4x4 of a pose.
pub(crate) fn pose16(p: &Pose) -> [f64; 16] {
    let h = p.to_homogeneous();
    core::array::from_fn(|k| h[(k / 4, k % 4)])
}

/// Row-major 6xN of a Jacobian.
pub(crate) fn jac_rows<const N: usize>(j: &SMatrix<f64, 6, N>, out: &mut Vec<f64>) {
    for r in 0..6 {
        for c in 0..N {
            out.push(j[(r, c)]);
        }
    }
}

fn fk_one<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<[f64; 16], Fault> {
    Ok(pose16(&c.end_pose(&joints::<N>("q", q)?)?))
}

fn fk_frames<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    let f = c.forward(&joints::<N>("q", q)?)?;
    Ok((0..=N).flat_map(|i| pose16(&f.frame(i))).collect())
}

fn jacobian_one<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    let j = c.jacobian(&joints::<N>("q", q)?)?;
    let mut out = Vec::with_capacity(6 * N);
    jac_rows(&j, &mut out);
    Ok(out)
}

/// The seed: the given one, or the middle of the joint box (0 where a joint is unlimited).
pub(crate) fn seed_of<const N: usize>(
    c: &SerialChain<N>,
    seed: Option<&[f64]>,
) -> Result<SVector<f64, N>, Fault> {
    match seed {
        Some(s) => joints::<N>("seed", s),
        None => Ok(SVector::from_fn(|i, _| {
            let l = c.limits()[i];
            if l.lower.is_finite() && l.upper.is_finite() { 0.5 * (l.lower + l.upper) } else { 0.0 }
        })),
    }
}

fn ik_position_one<const N: usize>(
    c: &SerialChain<N>,
    target: [f64; 3],
    seed: Option<&[f64]>,
    p: &IkParams,
) -> Result<(Vec<f64>, f64), Fault> {
    let s = solve_position(c, &Vector3::from(target), &seed_of(c, seed)?, p)?;
    Ok((s.joints.as_slice().to_vec(), s.residual_m))
}

pub(crate) fn pose_of(r: [[f64; 3]; 3], p: [f64; 3]) -> Pose {
    Pose { rotation: nalgebra::Matrix3::from_fn(|i, j| r[i][j]), translation: Vector3::from(p) }
}

fn ik_pose_one<const N: usize>(
    c: &SerialChain<N>,
    target: &Pose,
    seed: Option<&[f64]>,
    p: &IkParams,
) -> Result<(Vec<f64>, f64, f64), Fault> {
    let s = solve_pose(c, target, &seed_of(c, seed)?, p)?;
    Ok((s.joints.as_slice().to_vec(), s.pos_err_m, s.ang_err_rad))
}

fn volume<const N: usize>(
    c: &SerialChain<N>,
    spec: &WorkspaceSpec,
    starts: usize,
) -> Result<[f64; 2], Fault> {
    let w = sweep(c, spec)?;
    if starts == 0 {
        return Ok([w.free[0].volume(), w.with_torso[0].volume()]);
    }
    let closed = close(c, &w, 0, &spec.torso, starts)?;
    Ok([closed.free.volume(), closed.with_torso.volume()])
}

fn reach<const N: usize>(c: &SerialChain<N>) -> f64 {
    serial_arm_dh::workspace::reach_bound(c)
}

/// The IK settings from the keyword arguments (the library's defaults where not given).
pub(crate) fn ik_params(tol: Option<f64>, max_iters: Option<usize>, restarts: Option<usize>) -> IkParams {
    let d = IkParams::default();
    IkParams {
        tol_m: tol.unwrap_or(d.tol_m),
        tol_rad: tol.unwrap_or(d.tol_rad),
        max_iters: max_iters.unwrap_or(d.max_iters),
        restarts: restarts.unwrap_or(d.restarts),
        ..d
    }
}

fn convention(name: &str) -> PyResult<DhConvention> {
    match name {
        "standard" => Ok(DhConvention::Standard),
        "modified" => Ok(DhConvention::Modified),
        other => Err(input(format!("convention {other:?}: expected 'standard' or 'modified'"))),
    }
}

fn joint_kind(name: &str) -> PyResult<JointKind> {
    match name {
        "revolute" => Ok(JointKind::Revolute),
        "prismatic" => Ok(JointKind::Prismatic),
        other => Err(input(format!("joint {other:?}: expected 'revolute' or 'prismatic'"))),
    }
}

/// A serial chain of DH links (1 to 8 joints): lengths in metres, angles in radians, joint
/// values radians (revolute) or metres (prismatic).
#[pyclass(module = "shoulder_kinematics", frozen)]
#[derive(Debug, Clone)]
pub struct Chain {
    pub(crate) inner: AnyChain,
}

#[pymethods]
impl Chain {
    /// A chain from a DH table, one row per joint: columns a (m), alpha (rad), d (m), theta (rad).
    #[staticmethod]
    #[pyo3(signature = (table, convention="standard", joints=None, limits=None, name="chain"))]
    fn from_dh(
        table: Matrix<'_>,
        convention: &str,
        joints: Option<Vec<String>>,
        limits: Option<Matrix<'_>>,
        name: &str,
    ) -> PyResult<Self> {
        let conv = self::convention(convention)?;
        let (n, t) = arrays::rows("DH table", &table.as_array(), 4)?;
        if n == 0 || n > MAX_DOF {
            return Err(input(format!("DH table: {n} rows; a chain has 1 to {MAX_DOF} joints")));
        }
        let kinds = match joints {
            None => vec![JointKind::Revolute; n],
            Some(j) if j.len() == n => j.iter().map(|k| joint_kind(k)).collect::<PyResult<_>>()?,
            Some(j) => return Err(input(format!("joints: {} kinds for {n} rows of the DH table", j.len()))),
        };
        let links: Vec<DhLink> = (0..n)
            .map(|i| DhLink {
                params: DhParams::new(t[4 * i], t[4 * i + 1], t[4 * i + 2], t[4 * i + 3]),
                joint: kinds[i],
                convention: conv,
            })
            .collect();
        let lims = match limits {
            None => vec![JointLimits::unlimited(); n],
            Some(l) => {
                let (m, v) = arrays::rows("limits", &l.as_array(), 2)?;
                if m != n {
                    return Err(input(format!("limits: {m} rows for {n} joints")));
                }
                (0..n).map(|i| JointLimits::new(v[2 * i], v[2 * i + 1])).collect::<Result<_, _>>().py()?
            }
        };
        Ok(Chain { inner: AnyChain::new(name, &links, &lims)? })
    }

    /// A chain from a chain-file description (a dict, or its JSON text): `name` and `joints`,
    /// each with convention, joint, a_m, alpha_deg, d_m, theta_deg and range_deg or range_m.
    #[staticmethod]
    fn from_spec(spec: &str) -> PyResult<Self> {
        let file = workspace_sweep::figure::DesignFile { path: "chain.json".into(), text: spec.into() };
        let spec: ChainSpec = file.parse().py()?;
        Ok(Chain { inner: AnyChain::from_spec(&spec)? })
    }

    /// A chain from a list of joint dicts, the chain file's fields: convention ('standard' or
    /// 'modified'), joint ('revolute' or 'prismatic'), a_m, alpha_deg, d_m, theta_deg, and
    /// range_deg (revolute) or range_m (prismatic).
    #[staticmethod]
    #[pyo3(signature = (joints, name="chain"))]
    fn from_joints(py: Python<'_>, joints: &Bound<'_, pyo3::types::PyList>, name: &str) -> PyResult<Self> {
        let spec = pyo3::types::PyDict::new(py);
        spec.set_item("name", name)?;
        spec.set_item("joints", joints)?;
        let text: String = py.import("json")?.call_method1("dumps", (spec,))?.extract()?;
        Self::from_spec(&text)
    }

    /// A chain from a chain file (TOML or JSON: name and [[joints]]), read with the design
    /// files' size cap.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Self> {
        if path.is_instance_of::<pyo3::types::PyDict>() {
            return Err(input("path: expected a path to a chain file (from_joints takes dicts)"));
        }
        let file = crate::design::design_file(py, Some(path))?.ok_or_else(|| input("path: None"))?;
        let spec: ChainSpec = file.parse().py()?;
        Ok(Chain { inner: AnyChain::from_spec(&spec)? })
    }

    /// Korayem's arm (the matrices of Eq. 3-1, the ranges of Eq. 4-1).
    #[staticmethod]
    fn korayem() -> Self {
        Chain { inner: AnyChain::C6(serial_arm_dh::korayem::arm()) }
    }

    /// The number of joints.
    #[getter]
    fn dof(&self) -> usize {
        dispatch!(&self.inner, dof_of())
    }

    /// The DH table (dof, 4): a, alpha, d, theta.
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let links = dispatch!(&self.inner, links_of());
        let v = links.iter().flat_map(|l| [l.params.a, l.params.alpha, l.params.d, l.params.theta]).collect();
        arrays::mat(py, v, links.len(), 4)
    }

    /// The joint limits (dof, 2), lower and upper (inf where unlimited).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let l = dispatch!(&self.inner, limits_of());
        arrays::mat(py, l.iter().flat_map(|l| [l.lower, l.upper]).collect(), l.len(), 2)
    }

    /// The chain-file description as JSON text (degrees, as chain files write them).
    fn to_spec_json(&self) -> String {
        let s = dispatch!(&self.inner, spec_of());
        serde_json::to_string(&s).unwrap_or_default()
    }

    /// The end pose at q: a 4x4 homogeneous transform, base frame. With `out` (a writable,
    /// C-contiguous (4, 4) float64 array) the pose is written there and `out` returned: no
    /// allocation, as `pin.forwardKinematics` writes into its data.
    #[pyo3(signature = (q, out=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'_>,
        out: Option<Bound<'py, numpy::PyArray2<f64>>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = q.as_array();
        let q = q.as_slice().map_or_else(|| q.to_vec(), <[f64]>::to_vec);
        let t = dispatch!(&self.inner, fk_one(&q))?;
        match out {
            Some(o) => {
                {
                    let mut w = o.try_readwrite().map_err(|e| input(format!("out: {e}")))?;
                    if w.as_array().dim() != (4, 4) {
                        return Err(input(format!(
                            "out: expected shape (4, 4), got {:?}",
                            w.as_array().dim()
                        )));
                    }
                    let s = w.as_slice_mut().map_err(|_| input("out: must be C-contiguous"))?;
                    s.copy_from_slice(&t);
                }
                Ok(o.into_any())
            }
            None => Ok(arrays::mat(py, t.to_vec(), 4, 4)?.into_any()),
        }
    }

    /// Every frame at q, (dof + 1, 4, 4): the base (identity), then frames 1 to dof.
    fn fk_all<'py>(&self, py: Python<'py>, q: Vector<'_>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let q = q.as_array().to_vec();
        let v = dispatch!(&self.inner, fk_frames(&q))?;
        let n = v.len() / 16;
        arrays::shaped(py, v, &[n, 4, 4])
    }

    /// The geometric Jacobian (6, dof) at q, base frame, linear rows first.
    fn jacobian<'py>(&self, py: Python<'py>, q: Vector<'_>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let q = q.as_array().to_vec();
        let v = dispatch!(&self.inner, jacobian_one(&q))?;
        let n = v.len() / 6;
        arrays::mat(py, v, 6, n)
    }

    /// Position IK: the joints within the limits nearest `seed` (default: mid-range) that put
    /// the end point at `target` (m). Returns (q, residual_m); raises UnreachableError.
    #[pyo3(signature = (target, seed=None, tol=None, max_iters=None, restarts=None))]
    fn ik_position<'py>(
        &self,
        py: Python<'py>,
        target: Vector<'_>,
        seed: Option<Vector<'_>>,
        tol: Option<f64>,
        max_iters: Option<usize>,
        restarts: Option<usize>,
    ) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, f64)> {
        let t = arrays::fixed::<3>("target", &target.as_array())?;
        let s = seed.map(|s| s.as_array().to_vec());
        let p = ik_params(tol, max_iters, restarts);
        let inner = &self.inner;
        let (q, r) = detached(py, || dispatch!(inner, ik_position_one(t, s.as_deref(), &p)))?;
        Ok((arrays::vec1(py, q), r))
    }

    /// Full-pose IK for a 4x4 target: returns (q, position error m, orientation error rad).
    #[pyo3(signature = (target, seed=None, tol=None, max_iters=None, restarts=None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: Matrix<'_>,
        seed: Option<Vector<'_>>,
        tol: Option<f64>,
        max_iters: Option<usize>,
        restarts: Option<usize>,
    ) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, f64, f64)> {
        let (r, t) = arrays::transform("target", &target.as_array())?;
        let pose = pose_of(r, t);
        let s = seed.map(|s| s.as_array().to_vec());
        let p = ik_params(tol, max_iters, restarts);
        let inner = &self.inner;
        let (q, ep, er) = detached(py, || dispatch!(inner, ik_pose_one(&pose, s.as_deref(), &p)))?;
        Ok((arrays::vec1(py, q), ep, er))
    }

    /// The reachable volume of the end point (m³) at voxel side `voxel_m`, from `samples`
    /// Halton samples of the joint box, the voxels the samples missed closed from
    /// `closure_starts` IK starts each (0: samples only). With a torso (a dict of
    /// serial_arm_dh's Torso fields) also the volume reached clear of it.
    #[pyo3(signature = (samples=100_000, voxel_m=0.02, torso=None, closure_starts=0))]
    fn workspace_volume(
        &self,
        py: Python<'_>,
        samples: usize,
        voxel_m: f64,
        torso: Option<&str>,
        closure_starts: usize,
    ) -> PyResult<(f64, Option<f64>)> {
        let given = torso
            .map(|t| serde_json::from_str::<Torso>(t).map_err(|e| input(format!("torso: {e}"))))
            .transpose()?;
        // Without a torso: a small one beyond the reach, which no link meets.
        let far = dispatch!(&self.inner, reach()) + 1.0;
        let body = given.unwrap_or(Torso {
            centre_x_m: 0.0,
            centre_y_m: 0.0,
            semi_axis_x_m: 0.1,
            semi_axis_y_m: 0.1,
            z_min_m: far,
            z_max_m: far + 0.1,
        });
        let spec =
            WorkspaceSpec { samples, coarsest_voxel_m: voxel_m, levels: 1, torso: body, section_z_m: 0.0 };
        let inner = &self.inner;
        let [free, clear] = detached(py, || dispatch!(inner, volume(&spec, closure_starts)))?;
        Ok((free, given.map(|_| clear)))
    }

    /// The chain as URDF text (massless links unless `dynamics` gives the inertias).
    #[pyo3(signature = (dynamics=None))]
    fn to_urdf(&self, dynamics: Option<&Dynamics>) -> PyResult<String> {
        let links = dispatch!(&self.inner, links_of());
        let limits = dispatch!(&self.inner, limits_of());
        let inertia = match dynamics {
            Some(d) => d.inertia(),
            None => vec![serial_arm_dh::dynamics::LinkInertia::ZERO; links.len()],
        };
        let name = dispatch!(&self.inner, name_of());
        serial_arm_dh::urdf::to_urdf(&links, &inertia, &limits, &name).py()
    }

    /// End poses of every row of `q` (M, dof): (M, 4, 4), computed without the GIL on rayon.
    fn fk_batch<'py>(&self, py: Python<'py>, q: Matrix<'_>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        self.batch_fk_batch(py, q)
    }

    /// End points of every row of `q` (M, dof): (M, 3).
    fn position_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        self.batch_position_batch(py, q)
    }

    /// Jacobians of every row of `q` (M, dof): (M, 6, dof).
    fn jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        self.batch_jacobian_batch(py, q)
    }

    /// Position IK of every target row (M, 3), or full-pose IK of every (M, 4, 4) target, from
    /// `seeds` (M, dof) or one (dof,) seed (default: mid-range). Returns (q (M, dof), errors):
    /// errors (M,) position residuals (m), or (M, 2) position and orientation errors.
    #[pyo3(signature = (targets, seeds=None, tol=None, max_iters=None, restarts=None))]
    fn ik_batch<'py>(
        &self,
        py: Python<'py>,
        targets: Tensor<'_>,
        seeds: Option<Tensor<'_>>,
        tol: Option<f64>,
        max_iters: Option<usize>,
        restarts: Option<usize>,
    ) -> PyResult<arrays::ArrayPair<'py>> {
        self.batch_ik_batch(py, targets, seeds, tol, max_iters, restarts)
    }

    /// For the benchmark: seconds the Rust batch kernel takes on `q` (M, dof) alone (the
    /// reference `fk_batch` is measured against).
    fn _rust_fk_batch_seconds(&self, py: Python<'_>, q: Matrix<'_>) -> PyResult<f64> {
        self.batch_rust_fk_batch_seconds(py, q)
    }

    fn __repr__(&self) -> String {
        format!("Chain({:?}, dof={})", dispatch!(&self.inner, name_of()), self.dof())
    }
}

fn name_of<const N: usize>(c: &SerialChain<N>) -> String {
    c.name().to_string()
}
