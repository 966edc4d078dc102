//! Every library error as a Python exception with the library's message.
//!
//! The exception classes live in Python (`shoulder_kinematics/errors.py`), so that they can
//! inherit from both the package's base class and the built-in class that says who is at fault
//! (`ValueError` for input, `ArithmeticError` for a singularity, `RuntimeError` for a solver or
//! an internal fault). This module only decides which class an error is ([`Kind`]).

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// Which Python exception class an error becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The caller's input is at fault (`InputError`, a `ValueError`).
    Input,
    /// No solution for this target or these lengths (`UnreachableError`, a `ValueError`).
    Unreachable,
    /// A singular Jacobian or mass matrix (`SingularityError`, an `ArithmeticError`).
    Singular,
    /// A solver did not converge (`ConvergenceError`, a `RuntimeError`).
    Convergence,
    /// A result overflowed from valid input (`ComputationError`, an `ArithmeticError`).
    Computation,
    /// A panic inside the library, caught at the boundary (`InternalError`, a `RuntimeError`).
    Internal,
}

impl Kind {
    fn class_name(self) -> &'static str {
        match self {
            Kind::Input => "InputError",
            Kind::Unreachable => "UnreachableError",
            Kind::Singular => "SingularityError",
            Kind::Convergence => "ConvergenceError",
            Kind::Computation => "ComputationError",
            Kind::Internal => "InternalError",
        }
    }
}

static ERRORS_MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

fn class(py: Python<'_>, kind: Kind) -> PyResult<Bound<'_, PyType>> {
    let module =
        ERRORS_MODULE.get_or_try_init(py, || py.import("shoulder_kinematics.errors").map(Bound::unbind))?;
    Ok(module.bind(py).getattr(kind.class_name())?.cast_into::<PyType>()?)
}

/// A Python exception of `kind` with `message`.
pub fn py_err(kind: Kind, message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| match class(py, kind) {
        Ok(cls) => PyErr::from_type(cls, message),
        // The package's Python half is missing (the native module imported on its own): the
        // built-in class the package's class would derive from.
        Err(_) => match kind {
            Kind::Input | Kind::Unreachable => pyo3::exceptions::PyValueError::new_err(message),
            Kind::Singular | Kind::Computation => pyo3::exceptions::PyArithmeticError::new_err(message),
            Kind::Convergence | Kind::Internal => pyo3::exceptions::PyRuntimeError::new_err(message),
        },
    })
}

/// An input error (the caller's fault) with `message`.
pub fn input(message: impl Into<String>) -> PyErr {
    py_err(Kind::Input, message)
}

/// A library error's class.
pub trait Classify: std::fmt::Display {
    /// Which exception class the error becomes.
    fn kind(&self) -> Kind;
}

/// Converts a library error into its Python exception.
pub fn to_py<E: Classify>(e: E) -> PyErr {
    py_err(e.kind(), e.to_string())
}

/// `Result<T, E>` to `PyResult<T>` for any classified library error.
pub trait IntoPy<T> {
    /// The error as its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T, E: Classify> IntoPy<T> for Result<T, E> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

impl Classify for kin_core::KinError {
    fn kind(&self) -> Kind {
        use kin_core::KinError as E;
        match self {
            E::Input(_) | E::CrossedBounds { .. } | E::Degenerate(_) => Kind::Input,
            E::NotConverged { .. } | E::NonFiniteResidual { .. } => Kind::Convergence,
            _ => Kind::Computation,
        }
    }
}

impl Classify for kin_core::InputError {
    fn kind(&self) -> Kind {
        Kind::Input
    }
}

impl Classify for parallel_shoulder::ShoulderError {
    fn kind(&self) -> Kind {
        use parallel_shoulder::ShoulderError as E;
        match self {
            E::Input(_)
            | E::InclinationLimits { .. }
            | E::CentralLegRange { .. }
            | E::EmptyRotationRange { .. }
            | E::DegenerateWrist(_) => Kind::Input,
            E::Singular { .. } | E::NoSingularValues { .. } => Kind::Singular,
            E::SvdNotConverged { .. } | E::TrackerNotConverged { .. } => Kind::Convergence,
            E::Wrist(k) => k.kind(),
            _ => Kind::Computation,
        }
    }
}

impl Classify for serial_arm_dh::ArmError {
    fn kind(&self) -> Kind {
        use serial_arm_dh::ArmError as E;
        match self {
            E::Input(_) | E::OutOfLimits { .. } | E::InvalidChain { .. } => Kind::Input,
            E::Unreachable { .. } | E::PoseUnreachable { .. } => Kind::Unreachable,
            E::Solver(k) => k.kind(),
            _ => Kind::Computation,
        }
    }
}

impl Classify for serial_arm_dh::dynamics::DynamicsError {
    fn kind(&self) -> Kind {
        use serial_arm_dh::dynamics::DynamicsError as E;
        match self {
            E::Input(_)
            | E::BadMass { .. }
            | E::BadInertia { .. }
            | E::LengthMismatch { .. }
            | E::Segment { .. } => Kind::Input,
            E::SingularMassMatrix { .. } => Kind::Singular,
            E::Kinematics(a) => a.kind(),
            _ => Kind::Computation,
        }
    }
}

impl Classify for actuated_arm::ArmError {
    fn kind(&self) -> Kind {
        use actuated_arm::ArmError as E;
        match self {
            E::Input(_)
            | E::InvalidDesign { .. }
            | E::OutOfStroke { .. }
            | E::NoAngleInRange { .. }
            | E::AmbiguousAngle { .. }
            | E::AngleOutOfRange { .. }
            | E::ElbowMismatch { .. } => Kind::Input,
            E::NotAssemblable { .. } | E::Unreachable { .. } | E::NoInverseSolution { .. } => {
                Kind::Unreachable
            }
            E::NotConverged { .. } => Kind::Convergence,
            E::Kin(k) => k.kind(),
            _ => Kind::Computation,
        }
    }
}

impl Classify for workspace_sweep::explore::ExploreError {
    fn kind(&self) -> Kind {
        Kind::Input
    }
}

impl Classify for workspace_sweep::export::ExportError {
    fn kind(&self) -> Kind {
        match self {
            // Valid input whose output overflowed.
            workspace_sweep::export::ExportError::NonFinite { .. } => Kind::Computation,
            _ => Kind::Input,
        }
    }
}

impl Classify for workspace_sweep::figure::FigureError {
    fn kind(&self) -> Kind {
        match self {
            workspace_sweep::figure::FigureError::Compute(_) => Kind::Computation,
            _ => Kind::Input,
        }
    }
}

/// The text of a panic's payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// Runs `f` without the GIL, so that other Python threads run meanwhile; a panic inside it
/// (in this thread or a rayon worker) becomes an `InternalError`, never a crash of the
/// interpreter.
pub fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Fault> + Send) -> PyResult<T> {
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match outcome {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(fault)) => Err(py_err(fault.kind, fault.message)),
        Err(payload) => Err(py_err(
            Kind::Internal,
            format!(
                "internal error (a panic in the Rust library, please report it): {}",
                panic_message(&*payload)
            ),
        )),
    }
}

/// An error met without the GIL: its class and message, raised once the GIL is held again.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// The exception class.
    pub kind: Kind,
    /// The message.
    pub message: String,
}

impl Fault {
    /// An input error.
    pub fn input(message: impl Into<String>) -> Self {
        Fault { kind: Kind::Input, message: message.into() }
    }

    /// The same fault with `prefix` before its message (a batch's row).
    pub fn at(self, prefix: impl std::fmt::Display) -> Self {
        Fault { kind: self.kind, message: format!("{prefix}: {}", self.message) }
    }
}

impl<E: Classify> From<E> for Fault {
    fn from(e: E) -> Self {
        Fault { kind: e.kind(), message: e.to_string() }
    }
}

impl From<Fault> for PyErr {
    fn from(f: Fault) -> Self {
        py_err(f.kind, f.message)
    }
}
