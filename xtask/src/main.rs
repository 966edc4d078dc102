//! `cargo xtask`: the figure pipeline and project automation (matklad's cargo-xtask pattern).
//!
//! * `cargo xtask figures [--out DIR] [--only ID]... [--design FILE [--mechanism NAME]] [--snapshot]`
//!   computes the registered figures and writes `DIR/ID.csv`, `DIR/ID.svg` and
//!   `DIR/summary.json` as one atomic set. `DIR` defaults to `target/figures/paper` (or
//!   `target/figures/<design stem>`); `--out docs/figures` refreshes the committed figures.
//! * `cargo xtask figures --check [--exact] [--only ID]...` recomputes the paper's figures at
//!   full resolution and fails on any difference from `docs/figures/` (summary.json's numbers
//!   to 1e-9 relative, or with `--exact` bit for bit).
//! * `cargo xtask figures --list` lists the figure ids with their paper and description.
//! * `cargo xtask urdf MODEL [--design FILE] [--out FILE]` prints (or writes) the URDF of a
//!   serial chain (`korayem`, or `chain` with a design).
//! * `cargo xtask mjcf MODEL [--design FILE] [--out FILE] [--poses N --reference FILE]` writes the
//!   MuJoCo model of `lenarcic`, `suh` or `korayem` (and the reference data of `sim/`).
//! * `cargo xtask view --mechanism NAME [--design FILE] [--out FILE.html] [--snapshot]` writes
//!   the mechanism's 3D view, one self-contained HTML file (default `target/view/<name>.html`).
//! * `cargo xtask check-architecture`, `check-deps`, `check-snapshots FILE`: repository checks.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use xtask::figures::FiguresArgs;
use xtask::{Result, XtaskError, checks, figures, project_root, registry, urdf};

#[derive(Parser)]
#[command(name = "cargo xtask", about = "Figure pipeline of the humanoid shoulder kinematics workspace")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compute the papers' figures as CSV tables, SVG plots and summary.json.
    Figures {
        /// Output folder (default: target/figures/paper, or target/figures/<design stem> with
        /// --design); `--out docs/figures` refreshes the committed figures.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Only these figure ids (repeatable).
        #[arg(long)]
        only: Vec<String>,
        /// List the registered figures and exit.
        #[arg(long)]
        list: bool,
        /// Recompute the paper's figures at full resolution and compare with docs/figures.
        #[arg(long, conflicts_with_all = ["out", "design", "snapshot", "list"])]
        check: bool,
        /// With --check: every number of summary.json bit for bit (on the machine class that
        /// wrote docs/figures, as CI does), instead of to 1e-9 relative (another machine).
        #[arg(long, requires = "check")]
        exact: bool,
        /// A user's design (TOML or JSON) instead of the paper's.
        #[arg(long)]
        design: Option<PathBuf>,
        /// With --design: the mechanism it describes (parallel-shoulder, serial-arm-dh,
        /// actuated-arm, or their aliases lenarcic, korayem, suh).
        #[arg(long)]
        mechanism: Option<String>,
        /// Compute at the snapshot tests' reduced resolution (fast).
        #[arg(long)]
        snapshot: bool,
    },
    /// Explore a design space: Sobol designs, Pareto front, refined designs (README "Design exploration").
    Explore(xtask::explore::ExploreArgs),
    /// Print the URDF of a serial chain (with its inertias), or write it to --out.
    Urdf {
        /// The mechanism: `serial-arm-dh` (or `korayem`, the paper's arm), `chain` with --design,
        /// or the closed loops' spanning trees `parallel-shoulder` / `lenarcic`, `actuated-arm` /
        /// `suh` (with their cut joints as loop_closure elements).
        model: String,
        /// A user's chain (TOML or JSON).
        #[arg(long)]
        design: Option<PathBuf>,
        /// Write to this file (atomically) instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the MuJoCo MJCF model of a mechanism.
    Mjcf {
        /// The mechanism: `parallel-shoulder`, `actuated-arm`, `serial-arm-dh`, or their aliases
        /// `lenarcic`, `suh`, `korayem`.
        model: String,
        /// A user's design (TOML or JSON) of that mechanism instead of the paper's.
        #[arg(long)]
        design: Option<PathBuf>,
        /// Output file (default: target/mjcf/<model>.xml).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write this many reference poses (states for korayem) from our kinematics.
        #[arg(long, default_value_t = 0)]
        poses: usize,
        /// The reference data's file (default: the model's path with `.json`).
        #[arg(long)]
        reference: Option<PathBuf>,
    },
    /// Write a mechanism's 3D view: one self-contained HTML file (three.js inlined).
    View {
        /// The mechanism: `parallel-shoulder`, `actuated-arm`, `serial-arm-dh`, or their aliases
        /// `lenarcic`, `suh`, `korayem`.
        #[arg(long)]
        mechanism: String,
        /// A user's design (TOML or JSON) of that mechanism instead of the paper's.
        #[arg(long)]
        design: Option<PathBuf>,
        /// Output file (default: target/view/<mechanism>.html).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Fewer poses and cloud points (the snapshot tests' resolution): faster.
        #[arg(long)]
        snapshot: bool,
    },
    /// Check that docs/ARCHITECTURE.md lists exactly the crate edges of cargo metadata.
    CheckArchitecture,
    /// Check that every declared dependency is used.
    CheckDeps,
    /// Check that every .snap file was read by the test run that filled REFERENCES.
    CheckSnapshots {
        /// The file insta wrote (INSTA_SNAPSHOT_REFERENCES_FILE).
        references: PathBuf,
    },
}

fn main() -> ExitCode {
    xtask::output::interrupt::install();
    let cli = Cli::parse();
    let root = project_root();
    let result = match cli.command {
        Command::Figures { list: true, .. } => list_figures(),
        Command::Figures { check: true, only, exact, .. } => figures::check(
            &root,
            &only,
            if exact { figures::Compare::Exact } else { figures::Compare::Tolerant },
        ),
        Command::Figures { out, only, design, mechanism, snapshot, .. } => {
            figures::figures(&root, &FiguresArgs { out, only, design, mechanism, snapshot })
        }
        Command::Urdf { model, design, out } => urdf::urdf(&model, design.as_deref(), out.as_deref()),
        Command::Mjcf { model, design, out, poses, reference } => {
            mjcf(&root, &model, design.as_deref(), out, poses, reference)
        }
        Command::View { mechanism, design, out, snapshot } => {
            xtask::view::run(&root, &mechanism, design.as_deref(), out, snapshot)
        }
        Command::CheckArchitecture => checks::architecture(&root),
        Command::CheckDeps => checks::dependencies(&root),
        Command::CheckSnapshots { references } => checks::snapshots(&root, &references),
        Command::Explore(args) => xtask::explore::run(&args, &root),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(XtaskError::Interrupted) => {
            xtask::diag!("error: {}", XtaskError::Interrupted);
            ExitCode::from(130)
        }
        Err(e) => {
            xtask::diag!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn list_figures() -> Result<()> {
    let mut out = std::io::stdout().lock();
    for registry::Entry { mechanism, spec: f } in registry::entries() {
        writeln!(out, "{:<28} {:<18} {}\n{:<28} {}", f.id, mechanism, f.paper, "", f.description)
            .map_err(XtaskError::Stdout)?;
    }
    out.flush().map_err(XtaskError::Stdout)
}

/// `cargo xtask mjcf`: the model (and with `--poses` the reference data), each file atomic.
fn mjcf(
    root: &std::path::Path,
    model: &str,
    design: Option<&std::path::Path>,
    out: Option<PathBuf>,
    poses: usize,
    reference: Option<PathBuf>,
) -> Result<()> {
    let design = design.map(xtask::design::read_design).transpose()?;
    let export = xtask::mjcf::export(model, design.as_ref(), poses)?;
    let out = out.unwrap_or_else(|| root.join("target/mjcf").join(format!("{model}.xml")));
    xtask::output::write_file_atomic(&out, export.mjcf.as_bytes())?;
    xtask::diag!("{model}: {}", out.display());
    if let Some(text) = export.reference_json().map_err(XtaskError::Mjcf)? {
        let path = reference.unwrap_or_else(|| out.with_extension("json"));
        xtask::output::write_file_atomic(&path, (text + "\n").as_bytes())?;
        xtask::diag!("{model}: reference data -> {}", path.display());
    }
    Ok(())
}
