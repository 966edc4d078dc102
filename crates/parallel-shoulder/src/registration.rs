//! This crate's one registration ([`workspace_sweep::mechanism::Registration`]): its names
//! (`parallel-shoulder`, alias `lenarcic`), its design ([`Design`], Tb. 4), its figures
//! ([`crate::figures`]) and its metric groups ([`crate::metrics`]).

use workspace_sweep::explore::metric::{DesignError, MetricGroup};
use workspace_sweep::figure::FigureSpec;
use workspace_sweep::mechanism::{
    Mechanism as Registry, MjcfFn, Names, Registered, Registration, SceneFn, UrdfFn,
};

use crate::design::{Design, Mechanism};

/// Lenarčič, Stanišić and Parenti-Castelli's parallel shoulder, as every command knows it.
///
/// ```
/// let m = parallel_shoulder::registration::MECHANISM;
/// assert!(m.names().matches("lenarcic"));
/// assert!(m.check(&m.paper_design()).is_ok());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ParallelShoulder;

impl Registration for ParallelShoulder {
    type Design = Design;
    type Built = Mechanism;
    const NAMES: Names = Names { canonical: "parallel-shoulder", aliases: &["lenarcic"] };
    const DESIGN_TYPE: &'static str = "parallel_shoulder::design::Design";
    const GROUPS: &'static [MetricGroup<Mechanism>] = crate::metrics::GROUPS;
    const SCENE: Option<SceneFn<Design>> = Some(crate::scene::scene);
    const MJCF: Option<MjcfFn<Design>> = Some(crate::mjcf::export);
    const URDF: Option<UrdfFn<Design>> = Some(crate::mjcf::urdf);

    fn paper_design() -> Design {
        Design::default()
    }

    fn build(design: &Design) -> Result<Mechanism, DesignError> {
        Ok(design.build()?)
    }

    fn figures() -> Vec<FigureSpec> {
        crate::figures::figures()
    }
}

/// The registration as the registries list it.
pub const MECHANISM: &dyn Registry = &Registered::<ParallelShoulder>::new();
