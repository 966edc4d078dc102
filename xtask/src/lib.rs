//! # xtask: the command line, and the only crate that reads or writes files
//!
//! `cargo xtask figures` computes the papers' figures and writes them atomically; `cargo xtask
//! urdf` exports a serial chain; `cargo xtask check-architecture`, `check-deps` and
//! `check-snapshots` are the repository checks `.ci/run` calls. The library crates compute and
//! print nothing; this crate owns files, standard output, progress display and SIGINT.
//!
//! ```
//! // The registry lists every figure; `--only` ids are checked against it.
//! let all = xtask::registry::all();
//! assert!(all.iter().any(|f| f.id == "so3_coverage"));
//! assert!(xtask::figures::select(&["no_such_figure".into()], false, None).is_err());
//! ```

/// `eprintln!` that ignores a failed write: a closed or broken standard error (`2>&-`, a pipe
/// into `head` that has exited) must not turn a run, or its error message, into a panic.
#[macro_export]
macro_rules! diag {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub mod checks;
pub mod design;
pub mod error;
pub mod explore;
pub mod figures;
pub mod gallery;
pub mod mjcf;
pub mod output;
pub mod plot;
pub mod progress;
pub mod reference;
pub mod registry;
pub mod spans;
pub mod urdf;
pub mod view;

pub use error::{Result, XtaskError};

/// The repository root (the folder above `xtask/`).
pub fn project_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_else(|| std::path::PathBuf::from("."))
}

/// A hidden test hook: fails with [`XtaskError::Injected`] when the environment variable
/// `XTASK_FAIL_AT` equals `at` (a figure id, `commit` or `urdf`), so that the atomicity tests
/// can make a run fail at each step.
pub fn fail_point(at: &str) -> Result<()> {
    match std::env::var("XTASK_FAIL_AT") {
        Ok(v) if v == at => Err(XtaskError::Injected(at.to_string())),
        _ => Ok(()),
    }
}
