//! `ParallelShoulder`: Lenarčič et al.'s parallel shoulder (parallel-shoulder's `Design` and
//! `Mechanism`): inverse and direct kinematics, Jacobians, metrics, scene data, MJCF.

use nalgebra::{Rotation3, Vector3};
use parallel_shoulder::design::{Design, Mechanism};
use parallel_shoulder::inverse::PlatformAngles;
use parallel_shoulder::jacobian::{CentralLeg, Conditioning};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arrays::{self, Matrix, Vector};
use crate::design::{mjcf, parse_design, to_py};
use crate::errors::{Fault, IntoPy, detached, input};

fn form(name: &str) -> PyResult<CentralLeg> {
    match name {
        "fixed" => Ok(CentralLeg::Fixed),
        "control_law" => Ok(CentralLeg::ControlLaw),
        other => {
            Err(input(format!("form {other:?}: expected 'fixed' (Eqs. 16-18 as printed) or 'control_law'")))
        }
    }
}

fn angles(a: &Vector<'_>) -> PyResult<PlatformAngles> {
    let [f, s, r] = arrays::fixed::<3>("angles (phi_F, phi_A, phi_R)", &a.as_array())?;
    Ok(PlatformAngles::new(f, s, r))
}

fn points<'py>(py: Python<'py>, p: &[Vector3<f64>; 3]) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    arrays::mat(py, p.iter().flat_map(|v| [v.x, v.y, v.z]).collect(), 3, 3)
}

/// Lenarčič et al.'s 4-DOF parallel shoulder. Angles (φ_F, φ_A, φ_R) in radians (Eq. 11);
/// lengths in the design's unit (units of h by default; metres for `physical_model()`).
#[pyclass(module = "shoulder_kinematics", frozen)]
#[derive(Debug, Clone)]
pub struct ParallelShoulder {
    m: Mechanism,
}

#[pymethods]
impl ParallelShoulder {
    /// The mechanism of a design: None (the paper's Tb. 4 with φ_R0 = -π/3, units of h), a dict
    /// of parallel_shoulder's Design fields, or a path to a TOML or JSON design file.
    #[new]
    #[pyo3(signature = (design=None))]
    fn new(py: Python<'_>, design: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let (d, _) = parse_design(py, design, Design::default())?;
        Ok(ParallelShoulder { m: d.build().py()? })
    }

    /// The paper's design at its physical model's size, h = 0.17 m (lengths in metres).
    #[staticmethod]
    fn physical_model() -> PyResult<Self> {
        Ok(ParallelShoulder { m: Design::physical_model().build().py()? })
    }

    /// The design as a dict (every field, defaults filled in).
    #[getter]
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.m.design())
    }

    /// Derived geometry: h, a, l0_min, l0_max, phi_max, phi_r0 (Eqs. 4-6).
    #[getter]
    fn geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let m = &self.m;
        for (k, v) in [
            ("h", m.h()),
            ("a", m.a()),
            ("l0_min", m.l0_min()),
            ("l0_max", m.l0_max()),
            ("phi_max", m.phi_max()),
            ("phi_r0", m.phi_r0()),
        ] {
            d.set_item(k, v)?;
        }
        d.set_item("base_points", points(py, self.m.base_points())?)?;
        d.set_item("platform_points", points(py, self.m.platform_points())?)?;
        Ok(d)
    }

    /// Inverse kinematics (Eqs. 7-14): the actuator lengths [l0, l1, l2, l3] of a pose.
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        angles: Vector<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let a = self::angles(&angles)?;
        Ok(arrays::vec1(py, self.m.actuator_lengths(&a).py()?.to_vec()))
    }

    /// Inverse kinematics of every row of (M, 3) angles: (M, 4) lengths.
    fn inverse_batch<'py>(
        &self,
        py: Python<'py>,
        angles: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let (n, a) = arrays::rows("angles", &angles.as_array(), 3)?;
        let m = &self.m;
        let v = detached(py, || {
            let rows: Vec<Result<[f64; 4], Fault>> = a
                .par_chunks(3)
                .enumerate()
                .map(|(i, r)| {
                    m.actuator_lengths(&PlatformAngles::new(r[0], r[1], r[2]))
                        .map_err(|e| Fault::from(e).at(format!("row {i}")))
                })
                .collect();
            rows.into_iter().map(|r| r.map(Vec::from)).collect::<Result<Vec<_>, _>>().map(|v| v.concat())
        })?;
        arrays::mat(py, v, n, 4)
    }

    /// Every assembly for the leg lengths [l0, l1, l2, l3] (direct kinematics): a list of dicts
    /// with rotation (3, 3), angles (3,), residual, in_workspace and control_law_residual.
    fn direct<'py>(&self, py: Python<'py>, lengths: Vector<'_>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let l = arrays::fixed::<4>("lengths (l0, l1, l2, l3)", &lengths.as_array())?;
        let m = &self.m;
        let dk = detached(py, || Ok(m.direct(l)?))?;
        dk.solutions()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("rotation", arrays::mat(py, arrays::m3(s.rotation.matrix()), 3, 3)?)?;
                d.set_item("angles", arrays::vec1(py, s.angles.to_array().to_vec()))?;
                d.set_item("residual", s.residual)?;
                d.set_item("in_workspace", s.in_workspace)?;
                d.set_item("control_law_residual", s.control_law_residual)?;
                Ok(d)
            })
            .collect()
    }

    /// The Jacobian J = ∂(l1, l2, l3)/∂(φ_F, φ_A, φ_R) (3, 3): form 'fixed' holds l0 as
    /// Eqs. (16)-(18) print it; 'control_law' is the total derivative with l0 of Eq. (13).
    #[pyo3(signature = (angles, form="fixed"))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        angles: Vector<'_>,
        form: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let (_, j) = self.m.jacobian(&self::angles(&angles)?, self::form(form)?).py()?;
        arrays::mat(py, arrays::m3(&j), 3, 3)
    }

    /// Jacobians of every row of (M, 3) angles: (M, 3, 3).
    #[pyo3(signature = (angles, form="fixed"))]
    fn jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        angles: Matrix<'_>,
        form: &str,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let (n, a) = arrays::rows("angles", &angles.as_array(), 3)?;
        let f = self::form(form)?;
        let m = &self.m;
        let v = detached(py, || {
            let rows: Vec<Result<Vec<f64>, Fault>> = a
                .par_chunks(3)
                .enumerate()
                .map(|(i, r)| {
                    m.jacobian(&PlatformAngles::new(r[0], r[1], r[2]), f)
                        .map(|(_, j)| arrays::m3(&j))
                        .map_err(|e| Fault::from(e).at(format!("row {i}")))
                })
                .collect();
            rows.into_iter().collect::<Result<Vec<_>, _>>().map(|v| v.concat())
        })?;
        arrays::shaped(py, v, &[n, 3, 3])
    }

    /// Singular values of J at a pose: (sigma_min, sigma_max, condition number).
    #[pyo3(signature = (angles, form="fixed"))]
    fn conditioning(&self, angles: Vector<'_>, form: &str) -> PyResult<(f64, f64, f64)> {
        let (_, j) = self.m.jacobian(&self::angles(&angles)?, self::form(form)?).py()?;
        let c = Conditioning::of(&j).py()?;
        Ok((c.sigma_min, c.sigma_max, c.condition_number()))
    }

    /// The platform's angular velocity (rad/s, base frame) from the outer legs' rates (Eq. 19).
    #[pyo3(signature = (angles, leg_rates, form="fixed"))]
    fn angular_velocity<'py>(
        &self,
        py: Python<'py>,
        angles: Vector<'_>,
        leg_rates: Vector<'_>,
        form: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let r = Vector3::from(arrays::fixed::<3>("leg_rates", &leg_rates.as_array())?);
        let w = self.m.angular_velocity(&self::angles(&angles)?, &r, self::form(form)?).py()?;
        Ok(arrays::vec1(py, w.as_slice().to_vec()))
    }

    /// What to draw at a pose: base points b_i (3, 3), platform points in the base frame
    /// (3, 3), the centre C (3,), the platform rotation (3, 3), the four leg lengths and the
    /// legs as segments (4, 2, 3): the central leg from O to C, then the outer legs b_i to p_i.
    fn scene<'py>(&self, py: Python<'py>, angles: Vector<'_>) -> PyResult<Bound<'py, PyDict>> {
        let legs = self.m.inverse(&self::angles(&angles)?).py()?;
        let c = legs.centre();
        let b = self.m.base_points();
        let p: [Vector3<f64>; 3] = core::array::from_fn(|i| b[i] + legs.vectors[i]);
        let mut seg = vec![0.0, 0.0, 0.0, c.x, c.y, c.z];
        for i in 0..3 {
            seg.extend([b[i].x, b[i].y, b[i].z, p[i].x, p[i].y, p[i].z]);
        }
        let d = PyDict::new(py);
        d.set_item("base_points", points(py, b)?)?;
        d.set_item("platform_points", points(py, &p)?)?;
        d.set_item("centre", arrays::vec1(py, c.as_slice().to_vec()))?;
        d.set_item("rotation", arrays::mat(py, arrays::m3(legs.rotation.matrix()), 3, 3)?)?;
        d.set_item("lengths", arrays::vec1(py, legs.actuators().to_vec()))?;
        d.set_item("segments", arrays::shaped(py, seg, &[4, 2, 3])?)?;
        Ok(d)
    }

    /// The platform rotation of Eq. (11), Rx(φ_F) Ry(φ_A) Rz(φ_R), (3, 3).
    #[staticmethod]
    fn rotation<'py>(py: Python<'py>, angles: Vector<'_>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let a = self::angles(&angles)?;
        a.check().py()?;
        arrays::mat(py, arrays::m3(a.rotation().matrix()), 3, 3)
    }

    /// The angles (φ_F, φ_A, φ_R) of a rotation matrix (the inverse of `rotation`).
    #[staticmethod]
    fn angles_of<'py>(py: Python<'py>, rotation: Matrix<'_>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let r = arrays::rotation("rotation", &rotation.as_array())?;
        kin_core::input::finite_all("rotation", r.as_slice()).py()?;
        let a = PlatformAngles::from_rotation(&Rotation3::from_matrix(&r));
        Ok(arrays::vec1(py, a.to_array().to_vec()))
    }

    /// The design's metrics at a resolution ('test', 'default', 'full'): a dict name -> value.
    #[pyo3(signature = (resolution="default", groups=None))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        resolution: &str,
        groups: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let v = serde_json::to_value(self.m.design()).map_err(|e| crate::errors::input(e.to_string()))?;
        crate::explore::metrics_of(py, "parallel-shoulder", &v, resolution, groups)
    }

    /// The MuJoCo MJCF model of this design (as `cargo xtask mjcf lenarcic --design`).
    fn to_mjcf(&self) -> PyResult<String> {
        mjcf(parallel_shoulder::mjcf::export(self.m.design(), 0))
    }

    fn __repr__(&self) -> String {
        format!("ParallelShoulder(h={}, phi_r0={})", self.m.h(), self.m.phi_r0())
    }
}
