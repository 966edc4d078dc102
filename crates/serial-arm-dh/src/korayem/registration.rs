//! Korayem's registration ([`workspace_sweep::mechanism::Registration`]): names `serial-arm-dh`
//! (alias `korayem`), the one [`Design`], the figures ([`super::figures`]) and the metric groups
//! ([`super::metrics`]). The general DH chain of this crate registers as `chain`
//! ([`crate::urdf::ChainDesign`]).

use workspace_sweep::explore::metric::{DesignError, MetricGroup};
use workspace_sweep::export::ExportError;
use workspace_sweep::figure::FigureSpec;
use workspace_sweep::mechanism::{Mechanism, MjcfFn, Names, Registered, Registration, SceneFn, UrdfFn};

use super::design::{Design, NEEDS_KORAYEM_ARM};
use crate::urdf::ChainDesign;

/// Korayem's arm with its body and wheelchair task.
///
/// ```
/// let m = serial_arm_dh::korayem::registration::MECHANISM;
/// assert!(m.names().matches("korayem") && m.check(&m.paper_design()).is_ok());
/// // The metric groups need Korayem's arm: a general chain is refused with the reason.
/// let chain = serde_json::json!({"chain": {"name": "c", "joints": [
///     {"convention": "standard", "joint": "revolute", "a_m": 0.3, "alpha_deg": 0.0, "d_m": 0.0}]}});
/// assert!(m.check(&chain).unwrap_err().to_string().contains("Korayem's arm"));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Korayem;

impl Registration for Korayem {
    type Design = Design;
    type Built = Design;
    const NAMES: Names = Names { canonical: "serial-arm-dh", aliases: &["korayem"] };
    const DESIGN_TYPE: &'static str = "serial_arm_dh::korayem::Design";
    const GROUPS: &'static [MetricGroup<Design>] = super::metrics::GROUPS;
    const SCENE: Option<SceneFn<Design>> = Some(super::scene::scene);
    const MJCF: Option<MjcfFn<Design>> = Some(super::mjcf::export);
    const URDF: Option<UrdfFn<Design>> = Some(|d| super::urdf::korayem_urdf(d).map_err(ExportError::design));

    fn paper_design() -> Design {
        Design::default()
    }

    /// The design validated for the metric groups, which need Korayem's arm
    /// ([`NEEDS_KORAYEM_ARM`]); the kinematic figures also take a general `chain`.
    fn build(design: &Design) -> Result<Design, DesignError> {
        if !design.is_korayem_arm() {
            return Err(format!("the exploration metrics {NEEDS_KORAYEM_ARM}").into());
        }
        design.validate()?;
        Ok(design.clone())
    }

    fn figures() -> Vec<FigureSpec> {
        super::figures::figures()
    }
}

/// Korayem's registration as the registries list it.
pub const MECHANISM: &dyn Mechanism = &Registered::<Korayem>::new();

/// The general DH chain (a chain file: [`ChainDesign`]), which the URDF export takes.
#[derive(Debug, Clone, Copy)]
pub struct Chain;

impl Registration for Chain {
    type Design = ChainDesign;
    type Built = ChainDesign;
    const NAMES: Names = Names { canonical: "chain", aliases: &[] };
    const DESIGN_TYPE: &'static str = "serial_arm_dh::urdf::ChainDesign";
    const URDF: Option<UrdfFn<ChainDesign>> =
        Some(|d| crate::urdf::chain_design_urdf(d).map_err(ExportError::design));
    const HAS_PAPER_DESIGN: bool = false;

    /// A chain has no paper: its default design is Korayem's arm as a chain file (massless).
    fn paper_design() -> ChainDesign {
        ChainDesign { chain: super::arm().to_spec(), inertia: Vec::new() }
    }

    fn build(design: &ChainDesign) -> Result<ChainDesign, DesignError> {
        let (links, _) = design.chain.links_and_limits()?;
        if !design.inertia.is_empty() && design.inertia.len() != links.len() {
            return Err(format!(
                "the chain file gives {} inertias for {} joints (give one per joint, or none)",
                design.inertia.len(),
                links.len()
            )
            .into());
        }
        for (i, b) in design.inertia.iter().enumerate() {
            b.validate(i)?;
        }
        Ok(design.clone())
    }
}

/// The chain's registration as the registries list it.
pub const CHAIN: &dyn Mechanism = &Registered::<Chain>::new();
