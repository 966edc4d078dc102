//! The one list of mechanisms: every command (`figures`, `explore`, `urdf`, `mjcf`) finds a
//! mechanism here by its canonical name or an alias, and the figure list is the pipeline's own
//! check followed by each mechanism's figures. Each entry is the mechanism crate's own
//! registration (`workspace_sweep::mechanism::Registration`); adding a mechanism is one line
//! here (docs/ARCHITECTURE.md, "Adding a mechanism").

use workspace_sweep::figure::FigureSpec;
use workspace_sweep::mechanism::Mechanism;

use crate::error::{Result, XtaskError};

/// The mechanisms, in registry order; `chain` is the general DH chain of `serial-arm-dh` (a
/// chain file), which has no figures or metrics of its own.
pub const MECHANISMS: [&dyn Mechanism; 4] = [
    parallel_shoulder::registration::MECHANISM,
    serial_arm_dh::korayem::registration::MECHANISM,
    actuated_arm::registration::MECHANISM,
    serial_arm_dh::korayem::registration::CHAIN,
];

/// What owns the pipeline's own check (`so3_coverage`, kin-core's samplers), as `summary.json`
/// and `--list` name it: it takes no design file.
pub const PIPELINE: &str = "kin-core";

/// One registered figure and the canonical name of the mechanism it belongs to ([`PIPELINE`]
/// for the pipeline's check).
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// The mechanism's canonical name, or [`PIPELINE`].
    pub mechanism: &'static str,
    /// The figure.
    pub spec: FigureSpec,
}

/// Every figure with its mechanism, in `--list` order.
pub fn entries() -> Vec<Entry> {
    let pipeline =
        workspace_sweep::figures::figures().into_iter().map(|spec| Entry { mechanism: PIPELINE, spec });
    let mechanisms = MECHANISMS
        .iter()
        .flat_map(|m| m.figures().into_iter().map(|spec| Entry { mechanism: m.names().canonical, spec }));
    pipeline.chain(mechanisms).collect()
}

/// All figures, in `--list` order.
pub fn all() -> Vec<FigureSpec> {
    entries().into_iter().map(|e| e.spec).collect()
}

/// The mechanisms and their aliases, as an error message lists them.
pub fn known() -> String {
    MECHANISMS.iter().map(|m| m.names().listed()).collect::<Vec<_>>().join(", ")
}

/// The mechanism `name` (canonical or alias) names; an unknown name is an error listing them.
///
/// ```
/// use xtask::registry::resolve;
/// assert_eq!(resolve("suh").unwrap().names().canonical, "actuated-arm");
/// assert_eq!(resolve("serial-arm-dh").unwrap().names().aliases, &["korayem"]);
/// assert!(resolve("kin-core").unwrap_err().to_string().contains("parallel-shoulder (or lenarcic)"));
/// ```
pub fn resolve(name: &str) -> Result<&'static dyn Mechanism> {
    MECHANISMS
        .iter()
        .copied()
        .find(|m| m.names().matches(name))
        .ok_or_else(|| XtaskError::UnknownMechanism { name: name.chars().take(60).collect(), known: known() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_figure_has_a_mechanism_and_every_name_is_unique() {
        for e in entries().iter().filter(|e| e.mechanism != PIPELINE) {
            assert_eq!(resolve(e.mechanism).unwrap().names().canonical, e.mechanism);
        }
        let mut all_names: Vec<&str> = MECHANISMS
            .iter()
            .flat_map(|m| std::iter::once(m.names().canonical).chain(m.names().aliases.iter().copied()))
            .collect();
        let n = all_names.len();
        all_names.sort_unstable();
        all_names.dedup();
        assert_eq!(all_names.len(), n);
        assert!(resolve("chain").unwrap().figures().is_empty());
        let mut ids: Vec<&str> = all().iter().map(|f| f.id).collect();
        let n = ids.len();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), n, "figure ids must be unique");
    }
}
