//! `ActuatedArm`: Suh, Deacon and Keller's closed-loop arm (actuated-arm's `Design` and `Arm`):
//! forward kinematics (every assembly), inverse kinematics, actuator lengths, the shoulder's
//! leg Jacobian, frames, metrics and MJCF. Lengths in mm, angles in radians.

use actuated_arm::arm::{ActuatorInputs, Arm, ArmPose, FRAME_NAMES, JointAngles};
use actuated_arm::design::Design;
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{self, Matrix, Vector};
use crate::design::{mjcf, parse_design, to_py};
use crate::errors::{IntoPy, detached};

fn inputs_of(x: &Vector<'_>) -> PyResult<ActuatorInputs> {
    let [s1, s2, s3, l1_mm, theta2, l3_mm] =
        arrays::fixed::<6>("inputs (d_S1, d_S2, d_S3, d_L1 mm, theta_2 rad, d_L3 mm)", &x.as_array())?;
    Ok(ActuatorInputs { shoulder_mm: [s1, s2, s3], l1_mm, theta2, l3_mm })
}

fn inputs_vec(x: &ActuatorInputs) -> Vec<f64> {
    vec![x.shoulder_mm[0], x.shoulder_mm[1], x.shoulder_mm[2], x.l1_mm, x.theta2, x.l3_mm]
}

fn joints_of(shoulder: &Matrix<'_>, theta: &Vector<'_>) -> PyResult<JointAngles> {
    let r = arrays::rotation("shoulder", &shoulder.as_array())?;
    let [theta1, theta2, theta3] =
        arrays::fixed::<3>("theta (theta_1, theta_2, theta_3)", &theta.as_array())?;
    Ok(JointAngles { shoulder: Rotation3::from_matrix_unchecked(r), theta1, theta2, theta3 })
}

fn pose_dict<'py>(py: Python<'py>, p: &ArmPose) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("shoulder", arrays::mat(py, arrays::m3(p.joints.shoulder.matrix()), 3, 3)?)?;
    d.set_item("theta", arrays::vec1(py, vec![p.joints.theta1, p.joints.theta2, p.joints.theta3]))?;
    d.set_item("inputs", arrays::vec1(py, inputs_vec(&p.inputs)))?;
    d.set_item("tool", arrays::mat(py, arrays::iso16(&p.tool).to_vec(), 4, 4)?)?;
    Ok(d)
}

/// Suh et al.'s closed-loop arm. Inputs ρ = (d_S1, d_S2, d_S3, d_L1, θ_2, d_L3) (mm, the
/// servo θ_2 in rad); joints: the shoulder rotation R_e^s (3, 3) and DH θ = (θ_1, θ_2, θ_3).
#[pyclass(module = "shoulder_kinematics", frozen)]
#[derive(Debug, Clone)]
pub struct ActuatedArm {
    arm: Arm,
}

#[pymethods]
impl ActuatedArm {
    /// The arm of a design: None (the paper's), a dict of actuated_arm's Design fields, or a
    /// path to a TOML or JSON design file.
    #[new]
    #[pyo3(signature = (design=None))]
    fn new(py: Python<'_>, design: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let (d, _) = parse_design(py, design, Design::default())?;
        Ok(ActuatedArm { arm: Arm::new(&d).py()? })
    }

    /// The design as a dict (every field, defaults filled in).
    #[getter]
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.arm.design())
    }

    /// The frame names of `frames`: e, 0, 1, 2, 3, T.
    #[classattr]
    fn frame_names() -> Vec<&'static str> {
        FRAME_NAMES.to_vec()
    }

    /// Forward kinematics (Sec. IV-C, complete): every pose for the inputs (each shoulder
    /// assembly times each elbow and wrist root), a list of dicts with shoulder (3, 3),
    /// theta (3,), inputs (6,) and tool (4, 4).
    fn forward_all<'py>(&self, py: Python<'py>, inputs: Vector<'_>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let x = inputs_of(&inputs)?;
        let arm = &self.arm;
        let poses = detached(py, || Ok(arm.forward_all(&x)?))?;
        poses.iter().map(|p| pose_dict(py, p)).collect()
    }

    /// Inverse kinematics (Sec. VI): every solution for a goal tool pose g_T^s (4, 4, mm) inside
    /// every stroke and range, as `forward_all`'s dicts.
    fn inverse<'py>(&self, py: Python<'py>, goal: Matrix<'_>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let (r, t) = arrays::transform("goal", &goal.as_array())?;
        let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
        kin_core::input::finite_all("goal", m.as_slice()).py()?;
        let g = Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), UnitQuaternion::from_matrix(&m));
        let arm = &self.arm;
        let poses = detached(py, || Ok(arm.inverse(&g)?))?;
        poses.iter().map(|p| pose_dict(py, p)).collect()
    }

    /// The inputs (6,) of a joint configuration, checked against the strokes and ranges.
    fn actuators_of<'py>(
        &self,
        py: Python<'py>,
        shoulder: Matrix<'_>,
        theta: Vector<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let q = joints_of(&shoulder, &theta)?;
        Ok(arrays::vec1(py, inputs_vec(&self.arm.actuators_of(&q).py()?)))
    }

    /// The tool pose g_T^s (4, 4, mm) of a joint configuration.
    fn tool<'py>(
        &self,
        py: Python<'py>,
        shoulder: Matrix<'_>,
        theta: Vector<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let q = joints_of(&shoulder, &theta)?;
        arrays::mat(py, arrays::iso16(&self.arm.chain().tool(&q).py()?).to_vec(), 4, 4)
    }

    /// Every frame (6, 4, 4) of a joint configuration, in the order of `frame_names`: the
    /// scene data of the arm's serial chain.
    fn frames<'py>(
        &self,
        py: Python<'py>,
        shoulder: Matrix<'_>,
        theta: Vector<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let q = joints_of(&shoulder, &theta)?;
        let f = self.arm.chain().frames(&q).py()?;
        arrays::shaped(py, f.iter().flat_map(arrays::iso16).collect(), &[6, 4, 4])
    }

    /// The shoulder's leg Jacobian ∂(d_S1, d_S2, d_S3)/∂ω (3, 3, mm/rad) at rotation R_e^s.
    fn shoulder_jacobian<'py>(
        &self,
        py: Python<'py>,
        shoulder: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let r = arrays::rotation("shoulder", &shoulder.as_array())?;
        // The rotation check of a configuration (finite, orthonormal to 1e-9, det +1).
        JointAngles { shoulder: Rotation3::from_matrix_unchecked(r), theta1: 0.0, theta2: 0.0, theta3: 0.0 }
            .check()
            .py()?;
        let j = self.arm.shoulder().legs().jacobian(&Rotation3::from_matrix_unchecked(r));
        arrays::mat(py, arrays::m3(&j), 3, 3)
    }

    /// The shoulder actuators' vectors S_i = R r_i^e - r_i^s (3, 3, mm) and their base
    /// attachment points r_i^s (3, 3): the shoulder's scene data.
    fn shoulder_legs<'py>(&self, py: Python<'py>, shoulder: Matrix<'_>) -> PyResult<Bound<'py, PyDict>> {
        let r = Rotation3::from_matrix_unchecked(arrays::rotation("shoulder", &shoulder.as_array())?);
        let v = self.arm.shoulder().vectors(&r).py()?;
        let b = self.arm.shoulder().legs().base;
        let d = PyDict::new(py);
        d.set_item("vectors", arrays::mat(py, v.iter().flat_map(|x| [x.x, x.y, x.z]).collect(), 3, 3)?)?;
        d.set_item("base_points", arrays::mat(py, b.iter().flat_map(|x| [x.x, x.y, x.z]).collect(), 3, 3)?)?;
        Ok(d)
    }

    /// The design's metrics at a resolution ('test', 'default', 'full'): a dict name -> value.
    #[pyo3(signature = (resolution="default", groups=None))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        resolution: &str,
        groups: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let v = serde_json::to_value(self.arm.design()).map_err(|e| crate::errors::input(e.to_string()))?;
        crate::explore::metrics_of(py, "actuated-arm", &v, resolution, groups)
    }

    /// The MuJoCo MJCF model of this design (as `cargo xtask mjcf suh --design`).
    fn to_mjcf(&self) -> PyResult<String> {
        mjcf(actuated_arm::mjcf::export(self.arm.design(), 0))
    }

    fn __repr__(&self) -> String {
        "ActuatedArm(...)".to_string()
    }
}
