//! This crate's one registration ([`workspace_sweep::mechanism::Registration`]): names
//! `actuated-arm` (alias `suh`), the one [`Design`], the figures ([`crate::figures`]) and the
//! metric groups ([`crate::metrics`]).

use workspace_sweep::explore::metric::{DesignError, MetricGroup};
use workspace_sweep::figure::FigureSpec;
use workspace_sweep::mechanism::{Mechanism, MjcfFn, Names, Registered, Registration, SceneFn, UrdfFn};

use crate::design::Design;

/// Suh, Deacon and Keller's closed-loop arm driven by linear actuators.
///
/// ```
/// let m = actuated_arm::registration::MECHANISM;
/// assert!(m.names().matches("suh") && m.check(&m.paper_design()).is_ok());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ActuatedArm;

impl Registration for ActuatedArm {
    type Design = Design;
    type Built = Design;
    const NAMES: Names = Names { canonical: "actuated-arm", aliases: &["suh"] };
    const DESIGN_TYPE: &'static str = "actuated_arm::design::Design";
    const GROUPS: &'static [MetricGroup<Design>] = crate::metrics::GROUPS;
    const SCENE: Option<SceneFn<Design>> = Some(crate::scene::scene);
    const MJCF: Option<MjcfFn<Design>> = Some(crate::mjcf::export);
    const URDF: Option<UrdfFn<Design>> = Some(crate::mjcf::urdf);

    fn paper_design() -> Design {
        Design::default()
    }

    fn build(design: &Design) -> Result<Design, DesignError> {
        design.validate()?;
        Ok(*design)
    }

    fn figures() -> Vec<FigureSpec> {
        crate::figures::figures()
    }
}

/// The registration as the registries list it.
pub const MECHANISM: &dyn Mechanism = &Registered::<ActuatedArm>::new();
