//! `Dynamics`: a DH chain with link inertias and gravity (serial-arm-dh's `DynamicChain`):
//! inverse dynamics by recursive Newton-Euler, the mass matrix by composite rigid bodies.

use nalgebra::{Matrix3, Vector3};
use pyo3::prelude::*;
use rayon::prelude::*;
use serial_arm_dh::dynamics::{DynamicChain, LinkInertia, Wrench};

use super::{AnyChain, Chain, joints};
use crate::arrays::{self, Matrix, Tensor, Vector};
use crate::errors::{Fault, IntoPy, detached, input};

macro_rules! any_dynamics {
    ($($v:ident $n:literal),*) => {
        /// A dynamic chain of 1 to 8 joints.
        #[derive(Debug, Clone)]
        pub enum AnyDynamics { $(
            #[doc = concat!("A chain of ", stringify!($n), " joints.")]
            $v(Box<DynamicChain<$n>>)
        ),* }

        impl AnyDynamics {
            fn new(chain: &AnyChain, inertia: &[LinkInertia], gravity: Vector3<f64>) -> Result<Self, Fault> {
                match chain { $(AnyChain::$v(c) => {
                    let inertia: [LinkInertia; $n] = inertia.try_into().map_err(|_| {
                        Fault::input(format!("inertia: {} links for a chain of {} joints", inertia.len(), $n))
                    })?;
                    Ok(AnyDynamics::$v(Box::new(DynamicChain::from_chain(c, inertia)?.with_gravity(gravity)?)))
                })* }
            }
        }

    };
}

/// Runs `$f(chain, args...)` on the chain inside, whatever its size.
macro_rules! dyn_dispatch {
    ($c:expr, $f:ident($($arg:expr),*)) => {
        match $c {
            AnyDynamics::C1(c) => $f(&**c, $($arg),*),
            AnyDynamics::C2(c) => $f(&**c, $($arg),*),
            AnyDynamics::C3(c) => $f(&**c, $($arg),*),
            AnyDynamics::C4(c) => $f(&**c, $($arg),*),
            AnyDynamics::C5(c) => $f(&**c, $($arg),*),
            AnyDynamics::C6(c) => $f(&**c, $($arg),*),
            AnyDynamics::C7(c) => $f(&**c, $($arg),*),
            AnyDynamics::C8(c) => $f(&**c, $($arg),*),
        }
    };
}

any_dynamics!(C1 1, C2 2, C3 3, C4 4, C5 5, C6 6, C7 7, C8 8);

fn n_of<const N: usize>(_: &DynamicChain<N>) -> usize {
    N
}
fn inertia_of<const N: usize>(c: &DynamicChain<N>) -> Vec<LinkInertia> {
    c.inertia().to_vec()
}

fn rnea_one<const N: usize>(c: &DynamicChain<N>, s: &[f64], w: Option<&Wrench>) -> Result<Vec<f64>, Fault> {
    let q = joints::<N>("q", &s[..N])?;
    let qd = joints::<N>("qd", &s[N..2 * N])?;
    let qdd = joints::<N>("qdd", &s[2 * N..])?;
    Ok(c.inverse_dynamics(&q, &qd, &qdd, w)?.as_slice().to_vec())
}

fn crba_one<const N: usize>(c: &DynamicChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    let h = c.mass_matrix(&joints::<N>("q", q)?)?;
    Ok((0..N).flat_map(|i| (0..N).map(move |j| h[(i, j)])).collect())
}

fn rnea_rows<const N: usize>(
    c: &DynamicChain<N>,
    states: &[f64],
    w: Option<&Wrench>,
) -> Result<Vec<f64>, Fault> {
    batch(states, 3 * N, |s| rnea_one(c, s, w))
}

fn crba_rows<const N: usize>(c: &DynamicChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    batch(q, N, |s| crba_one(c, s))
}

/// `f` over the rows of `flat` (each `width` values), in parallel, results in row order.
fn batch(
    flat: &[f64],
    width: usize,
    f: impl Fn(&[f64]) -> Result<Vec<f64>, Fault> + Sync,
) -> Result<Vec<f64>, Fault> {
    let rows: Vec<Result<Vec<f64>, Fault>> =
        flat.par_chunks(width).enumerate().map(|(i, r)| f(r).map_err(|e| e.at(format!("row {i}")))).collect();
    let mut out = Vec::new();
    for r in rows {
        out.extend(r?);
    }
    Ok(out)
}

/// A chain with link inertias and gravity: inverse dynamics (RNEA) and the mass matrix (CRBA).
#[pyclass(module = "shoulder_kinematics", frozen)]
#[derive(Debug, Clone)]
pub struct Dynamics {
    inner: AnyDynamics,
}

impl Dynamics {
    /// The links' inertias.
    pub fn inertia(&self) -> Vec<LinkInertia> {
        dyn_dispatch!(&self.inner, inertia_of())
    }

    fn dof(&self) -> usize {
        dyn_dispatch!(&self.inner, n_of())
    }

    fn wrench(force: Option<Vector<'_>>, moment: Option<Vector<'_>>) -> PyResult<Option<Wrench>> {
        if force.is_none() && moment.is_none() {
            return Ok(None);
        }
        let f = force.map(|f| arrays::fixed::<3>("force", &f.as_array())).transpose()?.unwrap_or_default();
        let m = moment.map(|m| arrays::fixed::<3>("moment", &m.as_array())).transpose()?.unwrap_or_default();
        Ok(Some(Wrench { force: Vector3::from(f), moment: Vector3::from(m) }))
    }

    fn state(&self, q: Vector<'_>, qd: Vector<'_>, qdd: Vector<'_>) -> PyResult<Vec<f64>> {
        let n = self.dof();
        let mut s = arrays::exact("q", &q.as_array(), n)?;
        s.extend(arrays::exact("qd", &qd.as_array(), n)?);
        s.extend(arrays::exact("qdd", &qdd.as_array(), n)?);
        Ok(s)
    }
}

#[pymethods]
impl Dynamics {
    /// The chain's dynamics: `masses` (dof,) kg, `coms` (dof, 3) m in each link's DH frame,
    /// `inertias` (dof, 3, 3) kg m² about the centre of mass, `gravity` (3,) m/s² in the base.
    #[new]
    #[pyo3(signature = (chain, masses, coms, inertias, gravity=None))]
    fn new(
        chain: &Chain,
        masses: Vector<'_>,
        coms: Matrix<'_>,
        inertias: Tensor<'_>,
        gravity: Option<Vector<'_>>,
    ) -> PyResult<Self> {
        let masses = masses.as_array();
        let n = masses.len();
        let (m, coms) = arrays::rows("coms", &coms.as_array(), 3)?;
        let i = inertias.as_array();
        if m != n || i.shape() != [n, 3, 3] {
            return Err(input(format!(
                "masses ({n},), coms ({m}, 3) and inertias {:?} must describe the same links (n, 3, 3)",
                i.shape()
            )));
        }
        let iv: Vec<f64> = i.iter().copied().collect();
        let links: Vec<LinkInertia> = (0..n)
            .map(|k| LinkInertia {
                mass: masses[k],
                com: Vector3::new(coms[3 * k], coms[3 * k + 1], coms[3 * k + 2]),
                inertia: Matrix3::from_fn(|r, c| iv[9 * k + 3 * r + c]),
            })
            .collect();
        let g = match gravity {
            Some(g) => Vector3::from(arrays::fixed::<3>("gravity", &g.as_array())?),
            None => Vector3::new(0.0, 0.0, -serial_arm_dh::dynamics::STANDARD_GRAVITY),
        };
        Ok(Dynamics { inner: AnyDynamics::new(&chain.inner, &links, g)? })
    }

    /// Korayem's arm with de Leva's inertias for a subject (a JSON object of BodyParams:
    /// mass_kg, height_m, sex, include_hand; default de Leva's 73 kg man), gravity +z in the base.
    #[staticmethod]
    #[pyo3(signature = (body=None))]
    fn korayem(body: Option<&str>) -> PyResult<Self> {
        let body: serial_arm_dh::korayem::anthropometry::BodyParams = match body {
            Some(b) => serde_json::from_str(b).map_err(|e| input(format!("body: {e}")))?,
            None => Default::default(),
        };
        body.validate().py()?;
        let c = serial_arm_dh::korayem::anthropometry::korayem_dynamic_chain(&body).py()?;
        Ok(Dynamics { inner: AnyDynamics::C6(Box::new(c)) })
    }

    /// Gravity in the base frame (m/s²).
    #[getter]
    fn gravity(&self) -> [f64; 3] {
        fn g<const N: usize>(c: &DynamicChain<N>) -> [f64; 3] {
            c.gravity().into()
        }
        dyn_dispatch!(&self.inner, g())
    }

    /// Joint torques τ = H q̈ + C q̇ + G − Jᵀ F_ext (RNEA), F_ext the environment's force and
    /// moment on the end link, base frame.
    #[pyo3(signature = (q, qd, qdd, force=None, moment=None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'_>,
        qd: Vector<'_>,
        qdd: Vector<'_>,
        force: Option<Vector<'_>>,
        moment: Option<Vector<'_>>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let w = Self::wrench(force, moment)?;
        let s = self.state(q, qd, qdd)?;
        Ok(arrays::vec1(py, dyn_dispatch!(&self.inner, rnea_one(&s, w.as_ref()))?))
    }

    /// The joint-space mass matrix H(q) (dof, dof) (CRBA).
    fn crba<'py>(&self, py: Python<'py>, q: Vector<'_>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let q = q.as_array().to_vec();
        let n = self.dof();
        arrays::mat(py, dyn_dispatch!(&self.inner, crba_one(&q))?, n, n)
    }

    /// RNEA of every row of (M, dof) arrays q, qd, qdd: (M, dof).
    #[pyo3(signature = (q, qd, qdd, force=None, moment=None))]
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
        qd: Matrix<'_>,
        qdd: Matrix<'_>,
        force: Option<Vector<'_>>,
        moment: Option<Vector<'_>>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let n = self.dof();
        let w = Self::wrench(force, moment)?;
        let (m, q) = arrays::rows("q", &q.as_array(), n)?;
        let (m2, qd) = arrays::rows("qd", &qd.as_array(), n)?;
        let (m3, qdd) = arrays::rows("qdd", &qdd.as_array(), n)?;
        if m2 != m || m3 != m {
            return Err(input(format!("q, qd, qdd: {m}, {m2} and {m3} rows; they must be equal")));
        }
        let states: Vec<f64> = (0..m)
            .flat_map(|i| {
                q[i * n..(i + 1) * n]
                    .iter()
                    .chain(&qd[i * n..(i + 1) * n])
                    .chain(&qdd[i * n..(i + 1) * n])
                    .copied()
            })
            .collect::<Vec<f64>>();
        let inner = &self.inner;
        let v = detached(py, || dyn_dispatch!(inner, rnea_rows(&states, w.as_ref())))?;
        arrays::mat(py, v, m, n)
    }

    /// Mass matrices of every row of q (M, dof): (M, dof, dof).
    fn crba_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let n = self.dof();
        let (m, q) = arrays::rows("q", &q.as_array(), n)?;
        let inner = &self.inner;
        let v = detached(py, || dyn_dispatch!(inner, crba_rows(&q)))?;
        arrays::shaped(py, v, &[m, n, n])
    }

    fn __repr__(&self) -> String {
        format!("Dynamics(dof={})", self.dof())
    }
}
