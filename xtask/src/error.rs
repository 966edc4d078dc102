//! The errors of the command line: everything a run can refuse or fail at, with the file or the
//! figure it concerns. Only the CLI has these; the library crates know nothing of files.

use std::path::PathBuf;

use thiserror::Error;
use workspace_sweep::export::ExportError;
use workspace_sweep::figure::FigureError;

/// Why a command failed (printed as `error: ...`, exit code 1).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum XtaskError {
    /// `--only` names a figure that is not registered.
    #[error("unknown figure id `{0}`; `cargo xtask figures --list` shows them")]
    UnknownFigure(String),
    /// A mechanism name (`--mechanism`, `urdf`/`mjcf MODEL`) that is neither a canonical name
    /// nor an alias.
    #[error("unknown mechanism `{name}`; the mechanisms are: {known}")]
    UnknownMechanism {
        /// The name given.
        name: String,
        /// The valid names ([`crate::registry::known`]).
        known: String,
    },
    /// `--design` without a way to tell which mechanism the file describes.
    #[error(
        "--design needs --mechanism NAME (or --only ids of one mechanism) to know which figures the design is for; the mechanisms are: {}",
        crate::registry::known()
    )]
    DesignNeedsMechanism,
    /// `--design` and `--mechanism` select no figure.
    #[error("no figure of mechanism `{0}` is selected")]
    NoFigureOfMechanism(String),
    /// A file or folder could not be read or written.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done (`"cannot read"`, `"cannot write"`, ...).
        action: &'static str,
        /// The path.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An output folder (`--out` of figures or explore) names something that is not a folder.
    #[error(
        "--out {} is {what}, not a folder: this command writes a folder of files there and replaces nothing else; name a new or existing folder",
        path.display()
    )]
    OutNotFolder {
        /// The path.
        path: PathBuf,
        /// What it is (`a regular file`, `a character device`, ...).
        what: &'static str,
    },
    /// A single-file output names something that is not a regular file.
    #[error(
        "{} is {what}: only a regular file is replaced by an output; remove it or name another file",
        path.display()
    )]
    OutNotFile {
        /// The path.
        path: PathBuf,
        /// What it is (`a directory`, `a character device`, ...).
        what: &'static str,
    },
    /// A design file larger than [`crate::design::MAX_DESIGN_BYTES`] (or not a regular file that ends).
    #[error("design file {} is larger than {max} bytes: a design is a few kilobytes of TOML or JSON", path.display())]
    DesignTooLarge {
        /// The file.
        path: PathBuf,
        /// The cap.
        max: u64,
    },
    /// A design file that is not UTF-8 text.
    #[error("design file {} is not UTF-8 text", path.display())]
    DesignNotText {
        /// The file.
        path: PathBuf,
    },
    /// A figure's computation failed.
    #[error("figure {id}: {source}")]
    Figure {
        /// The figure id.
        id: &'static str,
        /// The mechanism crate's error.
        source: FigureError,
    },
    /// A figure produced a NaN or infinite number (in a cell or a headline).
    #[error("figure {id}: {place} is {value}, not a finite number")]
    NonFinite {
        /// The figure id.
        id: &'static str,
        /// Where (`column "x" (unit), row 3` or `headline "..."`).
        place: String,
        /// The value (`NaN`, `inf` or `-inf`).
        value: f64,
    },
    /// The SVG renderer failed.
    #[error("figure {id}: plot: {message}")]
    Plot {
        /// The figure id.
        id: &'static str,
        /// The renderer's message.
        message: String,
    },
    /// Writing to standard output failed (a closed pipe, a full disk).
    #[error("cannot write to standard output: {0}")]
    Stdout(std::io::Error),
    /// The run was interrupted (SIGINT); nothing was changed.
    #[error("interrupted; the output folder is unchanged")]
    Interrupted,
    /// A failure injected by the hidden test hook `XTASK_FAIL_AT` (for the atomicity tests).
    #[error("injected failure at {0} (XTASK_FAIL_AT)")]
    Injected(String),
    /// `cargo xtask urdf` was given a mechanism it has no URDF for.
    #[error(
        "mechanism `{0}` has no URDF; the URDF models are: serial-arm-dh (or korayem), chain (with --design FILE), and the closed loops' spanning trees parallel-shoulder (or lenarcic), actuated-arm (or suh)"
    )]
    UnknownModel(String),
    /// `cargo xtask urdf chain` without `--design`.
    #[error("model \"chain\" needs --design FILE (a chain file with [chain] and [[inertia]])")]
    ChainNeedsDesign,
    /// The exploration machinery refused a space file, shard or merge.
    #[error("explore: {0}")]
    Explore(#[from] workspace_sweep::explore::ExploreError),
    /// A space file that does not parse or does not fit its mechanism.
    #[error("explore: {}: {source}", path.display())]
    Space {
        /// The file.
        path: PathBuf,
        /// Why.
        source: workspace_sweep::explore::ExploreError,
    },
    /// A journal of an unfinished or shard run that cannot be used.
    #[error("explore: journal {}: {source}\n{advice}", path.display())]
    Journal {
        /// The journal file.
        path: PathBuf,
        /// Why (the journal reader's or the record check's error).
        source: Box<dyn std::error::Error + Send + Sync>,
        /// What to do (`rerun with --restart ...`).
        advice: String,
    },
    /// An output folder's staging folder (`DIR.partial`) that explore did not make.
    #[error("explore: {}: {what}", path.display())]
    Stage {
        /// The staging folder.
        path: PathBuf,
        /// What is wrong and what to do.
        what: String,
    },
    /// `explore --fields` or `--metrics` of a mechanism without metrics.
    #[error("explore: mechanism `{name}` has no metrics to explore; the explorable mechanisms are: {known}")]
    NoMetrics {
        /// Its canonical name.
        name: &'static str,
        /// The mechanisms with metrics.
        known: String,
    },
    /// A journal append failed; the designs journalled before are kept.
    #[error(
        "explore: journal: {0}; the designs journalled so far are kept: rerun the same command to resume"
    )]
    JournalAppend(Box<XtaskError>),
    /// `explore` with nothing to do.
    #[error("explore: a space file is needed (or --merge, --list, --fields, --metrics, --reference)")]
    NoSpace,
    /// `explore --merge` with no folder.
    #[error("explore: --merge needs at least one folder")]
    MergeNeedsFolder,
    /// An output could not be serialised.
    #[error("{what}: {source}")]
    Json {
        /// Which output.
        what: &'static str,
        /// The serialiser's error.
        source: serde_json::Error,
    },
    /// `cargo xtask view` refused the mechanism or design, or its scene could not be built.
    #[error("view: {0}")]
    View(String),
    /// `cargo xtask mjcf` was given a mechanism it has no MJCF model for.
    #[error("mechanism `{0}` has no MJCF model; the models are: {models}", models = crate::mjcf::models())]
    NoMjcfModel(String),
    /// The MJCF exporter refused the model or design.
    #[error("mjcf: {0}")]
    Mjcf(#[source] ExportError),
    /// The URDF writer refused the model or design.
    #[error("urdf: {0}")]
    Urdf(#[source] ExportError),
    /// `figures --check`: the recomputed figures differ from the committed ones.
    #[error(
        "{count} committed figure file(s) differ from a fresh computation (run `cargo xtask figures --out docs/figures`):\n{details}"
    )]
    FiguresDiffer {
        /// How many files differ.
        count: usize,
        /// One line per difference.
        details: String,
    },
    /// A repository check (architecture, dependencies, snapshots, docs) failed.
    #[error("{check}:\n{details}")]
    Check {
        /// Which check.
        check: &'static str,
        /// One line per finding.
        details: String,
    },
}

impl XtaskError {
    /// An I/O error at `path`.
    pub fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| XtaskError::Io { action, path, source }
    }
}

/// Result alias of the xtask.
pub type Result<T, E = XtaskError> = core::result::Result<T, E>;
