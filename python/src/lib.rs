//! # shoulder-kinematics-py: the toolkit from Python
//!
//! PyO3 bindings, built by maturin into the `shoulder_kinematics` package (`pip install
//! ./python`). The library crates are bound as they are: each mechanism's design type and
//! kinematics (`shoulder`, `arm`), the general DH chain and its dynamics (`chain`), and
//! design exploration through each crate's metric registration (`explore`). numpy arrays go
//! in and out (`arrays`); batch calls release the GIL and run on rayon; every library error
//! becomes a Python exception with the library's message, and a panic an `InternalError`
//! (`errors`).

mod arm;
mod arrays;
mod chain;
mod design;
mod errors;
mod explore;
mod shoulder;

use pyo3::prelude::*;

use crate::errors::{Fault, detached};

/// Korayem's arm as URDF (de Leva's inertias for `body`, a JSON object of BodyParams).
#[pyfunction]
#[pyo3(signature = (body=None))]
fn korayem_urdf(body: Option<&str>) -> PyResult<String> {
    let mut d = serial_arm_dh::korayem::Design::default();
    if let Some(b) = body {
        d.body = serde_json::from_str(b).map_err(|e| errors::input(format!("body: {e}")))?;
    }
    errors::IntoPy::py(serial_arm_dh::korayem::urdf::korayem_urdf(&d))
}

/// Korayem's arm as MJCF (`cargo xtask mjcf korayem`).
#[pyfunction]
fn korayem_mjcf() -> PyResult<String> {
    design::mjcf(serial_arm_dh::korayem::mjcf::export(&serial_arm_dh::korayem::Design::default(), 0))
}

/// A test hook: panics inside the library boundary (detached, on a rayon worker when
/// `worker`), so that the tests can check that a panic becomes an `InternalError`.
#[pyfunction]
fn _panic_for_test(py: Python<'_>, worker: bool) -> PyResult<()> {
    detached(py, || -> Result<(), Fault> {
        if worker {
            rayon::scope(|s| s.spawn(|_| panic!("a test panic on a rayon worker")));
        }
        panic!("a test panic")
    })
}

/// The native module `shoulder_kinematics._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_DOF", chain::MAX_DOF)?;
    m.add("MAX_BATCH", arrays::MAX_BATCH)?;
    m.add_class::<chain::Chain>()?;
    m.add_class::<chain::Dynamics>()?;
    m.add_class::<shoulder::ParallelShoulder>()?;
    m.add_class::<arm::ActuatedArm>()?;
    m.add_class::<explore::Space>()?;
    m.add_function(wrap_pyfunction!(explore::mechanisms, m)?)?;
    m.add_function(wrap_pyfunction!(explore::metric_specs, m)?)?;
    m.add_function(wrap_pyfunction!(explore::paper_design, m)?)?;
    m.add_function(wrap_pyfunction!(explore::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(korayem_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(korayem_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
