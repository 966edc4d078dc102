//! The chain file: a serde description of a [`SerialChain`] (lengths in m, angles in degrees),
//! read by `workspace_sweep::figure::DesignFile::parse::<ChainSpec>()`.

use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use serde::{Deserialize, Serialize};

use super::{JointLimits, MAX_JOINTS, SerialChain};
use crate::error::{ArmError, Result};

/// One joint of a chain file: DH parameters (lengths in m, angles in degrees, labelled) and the
/// limits (`range_deg` for a revolute joint, `range_m` for a prismatic one; omitted: unlimited).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Optional name.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// `standard` or `modified`.
    pub convention: DhConvention,
    /// `revolute` or `prismatic`.
    pub joint: JointKind,
    /// Link length a (m).
    pub a_m: f64,
    /// Link twist α (deg).
    pub alpha_deg: f64,
    /// Link offset d (m); for a prismatic joint, its value at q = 0.
    pub d_m: f64,
    /// Joint angle θ (deg); for a revolute joint, its value at q = 0.
    #[serde(default)]
    pub theta_deg: f64,
    /// Limits of a revolute joint (deg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_deg: Option<[f64; 2]>,
    /// Limits of a prismatic joint (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_m: Option<[f64; 2]>,
}

/// A chain file (TOML or JSON):
///
/// ```toml
/// name = "two-link"
/// [[joints]]
/// convention = "standard"
/// joint = "revolute"
/// a_m = 0.3
/// alpha_deg = 0.0
/// d_m = 0.0
/// range_deg = [-90.0, 90.0]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    /// The chain's name.
    pub name: String,
    /// The joints, base to end.
    pub joints: Vec<JointSpec>,
}

impl ChainSpec {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The links and limits, checked: 1 to [`MAX_JOINTS`] joints, finite parameters, limits of
    /// the right unit and not crossed (the joint count need not be known at compile time).
    pub fn links_and_limits(&self) -> Result<(Vec<DhLink>, Vec<JointLimits>)> {
        kin_core::input::count("joints of the chain file", self.joints.len(), 1, MAX_JOINTS)?;
        let mut links = Vec::with_capacity(self.joints.len());
        let mut limits = Vec::with_capacity(self.joints.len());
        for (i, j) in self.joints.iter().enumerate() {
            let link = DhLink {
                params: DhParams::new(j.a_m, j.alpha_deg.to_radians(), j.d_m, j.theta_deg.to_radians()),
                joint: j.joint,
                convention: j.convention,
            };
            super::check_link(i, &link)?;
            links.push(link);
            let range = match (j.joint, j.range_deg, j.range_m) {
                (JointKind::Revolute, Some(r), None) => Some([r[0].to_radians(), r[1].to_radians()]),
                (JointKind::Prismatic, None, Some(r)) => Some(r),
                (_, None, None) => None,
                (kind, _, _) => {
                    return Err(ArmError::InvalidChain {
                        reason: format!(
                            "joint {i} ({kind:?}): give range_deg for a revolute joint or range_m for a \
                             prismatic one, not the other"
                        ),
                    });
                }
            };
            limits.push(match range {
                Some([lo, hi]) => JointLimits::new(lo, hi)?,
                None => JointLimits::unlimited(),
            });
        }
        Ok((links, limits))
    }

    /// The chain, checked: exactly `N` joints, finite parameters, limits of the right unit and
    /// not crossed.
    pub fn build<const N: usize>(&self) -> Result<SerialChain<N>> {
        let (links, limits) = self.links_and_limits()?;
        let (Ok(links), Ok(limits)) = (<[DhLink; N]>::try_from(links), <[JointLimits; N]>::try_from(limits))
        else {
            return Err(ArmError::InvalidChain {
                reason: format!("chain '{}' has {} joints, {N} expected", self.name, self.joints.len()),
            });
        };
        SerialChain::new(&self.name, links, limits)
    }
}

impl<const N: usize> From<&SerialChain<N>> for ChainSpec {
    fn from(c: &SerialChain<N>) -> Self {
        let joints = (0..N)
            .map(|i| {
                let l = c.links()[i];
                let lim = c.limits()[i];
                let limited = lim.lower.is_finite() || lim.upper.is_finite();
                let (range_deg, range_m) = match (l.joint, limited) {
                    (_, false) => (None, None),
                    (JointKind::Revolute, true) => {
                        (Some([lim.lower.to_degrees(), lim.upper.to_degrees()]), None)
                    }
                    (JointKind::Prismatic, true) => (None, Some([lim.lower, lim.upper])),
                };
                JointSpec {
                    name: String::new(),
                    convention: l.convention,
                    joint: l.joint,
                    a_m: l.params.a,
                    alpha_deg: l.params.alpha.to_degrees(),
                    d_m: l.params.d,
                    theta_deg: l.params.theta.to_degrees(),
                    range_deg,
                    range_m,
                }
            })
            .collect();
        ChainSpec { name: c.name().to_string(), joints }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::tests::mixed_chain;
    use approx::assert_relative_eq;
    use kin_core::tol;
    use workspace_sweep::figure::DesignFile;

    fn parse<const N: usize>(path: &str, text: &str) -> core::result::Result<SerialChain<N>, String> {
        let f = DesignFile { path: path.into(), text: text.into() };
        let spec: ChainSpec = f.parse().map_err(|e| e.to_string())?;
        spec.build().map_err(|e| e.to_string())
    }

    #[test]
    fn toml_and_json_round_trip() {
        let chain = mixed_chain()
            .with_limits(core::array::from_fn(|i| JointLimits::new(-1.0 - i as f64 * 0.1, 2.0).unwrap()))
            .unwrap();
        let toml = toml::to_string(&chain.to_spec()).unwrap();
        let json = serde_json::to_string(&chain.to_spec()).unwrap();
        for b in [parse::<6>("c.toml", &toml).unwrap(), parse::<6>("c.json", &json).unwrap()] {
            for i in 0..6 {
                let (x, y) = (chain.links()[i], b.links()[i]);
                assert_eq!((x.joint, x.convention), (y.joint, y.convention));
                // Degrees at the file boundary: one rounding each way.
                assert_relative_eq!(x.params.alpha, y.params.alpha, epsilon = tol::EXACT);
                assert_relative_eq!(x.params.theta, y.params.theta, epsilon = tol::EXACT);
                assert_eq!((x.params.a, x.params.d), (y.params.a, y.params.d));
                assert_relative_eq!(chain.limits()[i].lower, b.limits()[i].lower, epsilon = tol::EXACT);
            }
        }
    }

    #[test]
    fn bad_chain_files_are_clear_errors() {
        let one = "name = \"x\"\n[[joints]]\nconvention = \"standard\"\njoint = \"revolute\"\na_m = 0.1\n\
                   alpha_deg = 0.0\nd_m = 0.0\n";
        assert!(parse::<1>("c.toml", one).is_ok());
        let e = parse::<2>("c.toml", one).unwrap_err();
        assert!(e.contains("1 joints, 2 expected"), "{e}");
        let crossed = format!("{one}range_deg = [10.0, -10.0]\n");
        assert!(parse::<1>("c.toml", &crossed).unwrap_err().contains("crossed"));
        let wrong_unit = format!("{one}range_m = [0.0, 1.0]\n");
        assert!(parse::<1>("c.toml", &wrong_unit).unwrap_err().contains("range_deg"));
        let typo = one.replace("a_m", "a_mm");
        assert!(parse::<1>("c.toml", &typo).is_err());
        let nan = one.replace("a_m = 0.1", "a_m = nan");
        assert!(parse::<1>("c.toml", &nan).unwrap_err().contains("finite"));
        let huge = one.replace("a_m = 0.1", "a_m = 1e154");
        assert!(parse::<1>("c.toml", &huge).unwrap_err().contains("valid range"));
    }
}
