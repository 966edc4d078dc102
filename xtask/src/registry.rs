//! Every registered figure, in `--list` order (the pipeline's own check, then each paper's), and
//! the names every command (`figures`, `explore`, `urdf`, `mjcf`) knows the mechanisms by.

use workspace_sweep::figure::{FigureSpec, Mechanism};

use crate::error::{Result, XtaskError};

/// All figures.
pub fn all() -> Vec<FigureSpec> {
    let mut v = workspace_sweep::figures::figures();
    v.extend(parallel_shoulder::figures::figures());
    v.extend(serial_arm_dh::korayem::figures::figures());
    v.extend(actuated_arm::figures::figures());
    v
}

/// One mechanism's names: the canonical one (its crate's) and the aliases every command takes
/// as well (the paper's first author).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Names {
    /// The crate's name: what `summary.json`, space files and the figure list write.
    pub canonical: &'static str,
    /// Other names for it.
    pub aliases: &'static [&'static str],
}

/// The mechanisms, in registry order; `chain` is the general DH chain of `serial-arm-dh` (a
/// chain file), which only `urdf` exports.
pub const MECHANISMS: [Names; 4] = [
    Names { canonical: "parallel-shoulder", aliases: &["lenarcic"] },
    Names { canonical: "serial-arm-dh", aliases: &["korayem"] },
    Names { canonical: "actuated-arm", aliases: &["suh"] },
    Names { canonical: "chain", aliases: &[] },
];

/// The mechanisms and their aliases, as an error message lists them.
pub fn known() -> String {
    MECHANISMS
        .iter()
        .map(|m| match m.aliases {
            [] => m.canonical.to_string(),
            a => format!("{} (or {})", m.canonical, a.join(", ")),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The mechanism `name` (canonical or alias) names; an unknown name is an error listing them.
///
/// ```
/// use xtask::registry::resolve;
/// assert_eq!(resolve("suh").unwrap().canonical, "actuated-arm");
/// assert_eq!(resolve("serial-arm-dh").unwrap().aliases, &["korayem"]);
/// assert!(resolve("kin-core").unwrap_err().to_string().contains("parallel-shoulder (or lenarcic)"));
/// ```
pub fn resolve(name: &str) -> Result<&'static Names> {
    MECHANISMS
        .iter()
        .find(|m| m.canonical == name || m.aliases.contains(&name))
        .ok_or_else(|| XtaskError::UnknownMechanism { name: name.to_string(), known: known() })
}

/// The figures' mechanism of `name` (canonical or alias); `chain` has no figures of its own.
pub fn figure_mechanism(name: &str) -> Result<Mechanism> {
    let names = resolve(name)?;
    names.canonical.parse().map_err(|_| XtaskError::NoFigureOfMechanism(names.canonical.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_figure_mechanism_has_names_and_every_name_is_unique() {
        for f in all().iter().filter(|f| f.mechanism != Mechanism::KinCore) {
            assert_eq!(figure_mechanism(f.mechanism.name()).unwrap(), f.mechanism);
        }
        let mut all_names: Vec<&str> = MECHANISMS
            .iter()
            .flat_map(|m| std::iter::once(m.canonical).chain(m.aliases.iter().copied()))
            .collect();
        let n = all_names.len();
        all_names.sort_unstable();
        all_names.dedup();
        assert_eq!(all_names.len(), n);
        assert!(matches!(figure_mechanism("chain"), Err(XtaskError::NoFigureOfMechanism(_))));
    }
}
