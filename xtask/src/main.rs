//! `cargo xtask`: the figure pipeline and project automation (matklad's cargo-xtask pattern).
//!
//! * `cargo xtask figures [--out DIR] [--only ID]... [--design FILE [--mechanism NAME]] [--snapshot]`
//!   regenerates every registered figure: `DIR/ID.csv`, `DIR/ID.svg` and `DIR/summary.json`.
//! * `cargo xtask figures --list` lists the figure ids with their paper and description.
//! * `cargo xtask urdf MODEL [--design FILE]` prints the URDF of a serial chain (`korayem`).

use xtask::{plot, registry};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use workspace_sweep::figure::{DesignFile, Figure, FigureContext, FigureSpec, Resolution};

#[derive(Parser)]
#[command(name = "cargo xtask", about = "Figure pipeline of the humanoid shoulder kinematics workspace")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Regenerate the papers' figures as CSV tables, SVG plots and summary.json.
    Figures {
        /// Output folder (default: docs/figures, or target/figures/<design stem> with --design).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Only these figure ids (repeatable).
        #[arg(long)]
        only: Vec<String>,
        /// List the registered figures and exit.
        #[arg(long)]
        list: bool,
        /// A user's design (TOML or JSON) instead of the paper's.
        #[arg(long)]
        design: Option<PathBuf>,
        /// With --design: the mechanism it describes (parallel-shoulder, serial-arm-dh, actuated-arm).
        #[arg(long)]
        mechanism: Option<String>,
        /// Compute at the snapshot tests' reduced resolution (fast).
        #[arg(long)]
        snapshot: bool,
    },
    /// Explore a design space: Sobol designs, Pareto front, refined designs (README "Design exploration").
    Explore(xtask::explore::ExploreArgs),
    /// Print the URDF of a serial chain (with its inertias) on standard output.
    Urdf {
        /// The model: `korayem` (the paper's arm), or `chain` with --design.
        model: String,
        /// A user's chain (TOML or JSON).
        #[arg(long)]
        design: Option<PathBuf>,
    },
}

fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn read_design(path: &Path) -> Result<DesignFile, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read design file {}: {e}", path.display()))?;
    Ok(DesignFile { path: path.display().to_string(), text })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Figures { out, only, list, design, mechanism, snapshot } => {
            if list {
                list_figures();
                Ok(())
            } else {
                figures(out, &only, design.as_deref(), mechanism.as_deref(), snapshot)
            }
        }
        Command::Urdf { model, design } => urdf(&model, design.as_deref()),
        Command::Explore(args) => xtask::explore::run(&args, &project_root()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn list_figures() {
    for f in registry::all() {
        println!("{:<28} {:<18} {}\n{:<28} {}", f.id, f.mechanism, f.paper, "", f.description);
    }
}

fn select(
    only: &[String],
    design: Option<&Path>,
    mechanism: Option<&str>,
) -> Result<Vec<FigureSpec>, String> {
    let all = registry::all();
    for id in only {
        if !all.iter().any(|f| f.id == id) {
            return Err(format!("unknown figure id `{id}`; `cargo xtask figures --list` shows them"));
        }
    }
    let mut chosen: Vec<FigureSpec> =
        all.into_iter().filter(|f| only.is_empty() || only.iter().any(|o| o == f.id)).collect();
    if design.is_some() {
        let mech = match mechanism {
            Some(m) => m.to_string(),
            None => {
                let mut ms: Vec<&str> = chosen.iter().map(|f| f.mechanism).collect();
                ms.sort_unstable();
                ms.dedup();
                match ms.as_slice() {
                    [m] => m.to_string(),
                    _ => {
                        return Err(
                            "--design needs --mechanism NAME (or --only ids of one mechanism) to know which \
                                    figures the design is for"
                                .into(),
                        );
                    }
                }
            }
        };
        chosen.retain(|f| f.mechanism == mech);
        if chosen.is_empty() {
            return Err(format!("no figure of mechanism `{mech}` is selected"));
        }
    }
    Ok(chosen)
}

fn figures(
    out: Option<PathBuf>,
    only: &[String],
    design: Option<&Path>,
    mechanism: Option<&str>,
    snapshot: bool,
) -> Result<(), String> {
    let chosen = select(only, design, mechanism)?;
    let design_file = design.map(read_design).transpose()?;
    let out = out.unwrap_or_else(|| match design {
        Some(d) => project_root()
            .join("target/figures")
            .join(d.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "design".into())),
        None => project_root().join("docs/figures"),
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let ctx = FigureContext {
        resolution: if snapshot { Resolution::Snapshot } else { Resolution::Full },
        design: design_file,
    };
    let summary_path = out.join("summary.json");
    let mut summary: BTreeMap<String, serde_json::Value> = std::fs::read_to_string(&summary_path)
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .and_then(|v| v.get("figures").cloned())
        .and_then(|v| serde_json::from_value(v).ok())
        .unwrap_or_default();
    for spec in &chosen {
        let start = Instant::now();
        let fig = (spec.run)(&ctx).map_err(|e| format!("figure {}: {e}", spec.id))?;
        let secs = start.elapsed().as_secs_f64();
        write_figure(&out, spec, &fig)?;
        eprintln!("{:<28} {:>8.2} s  {} rows -> {}", spec.id, secs, fig.table.rows.len(), out.display());
        summary.insert(
            spec.id.to_string(),
            serde_json::json!({
                "paper": spec.paper,
                "description": spec.description,
                "mechanism": spec.mechanism,
                "design": ctx.design.as_ref().map(|d| d.path.clone()).unwrap_or_else(|| "paper".into()),
                "resolution": if snapshot { "snapshot" } else { "full" },
                "headlines": fig.headlines,
            }),
        );
    }
    let json = serde_json::to_string_pretty(&serde_json::json!({ "figures": summary }))
        .map_err(|e| format!("summary.json: {e}"))?;
    std::fs::write(&summary_path, json + "\n")
        .map_err(|e| format!("cannot write {}: {e}", summary_path.display()))?;
    Ok(())
}

fn write_figure(out: &Path, spec: &FigureSpec, fig: &Figure) -> Result<(), String> {
    let csv = out.join(format!("{}.csv", spec.id));
    std::fs::write(&csv, fig.table.to_csv()).map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    if let Some(p) = &fig.plot {
        let svg = out.join(format!("{}.svg", spec.id));
        plot::render_svg(&svg, spec, &fig.table, p)?;
    }
    Ok(())
}

fn urdf(model: &str, design: Option<&Path>) -> Result<(), String> {
    let design = design.map(read_design).transpose()?;
    let text = serial_arm_dh::urdf::cli_urdf(model, design.as_ref())?;
    print!("{text}");
    Ok(())
}
