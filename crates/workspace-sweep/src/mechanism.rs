//! One registration per mechanism: everything every command needs of a mechanism, written once,
//! in the mechanism's own crate.
//!
//! A mechanism crate implements [`Registration`] for a unit type of its own (its names, its one
//! design type, the paper's design, how a design is validated and prepared, its figures and its
//! metric groups, its 3D scene, its MJCF and URDF exports). The xtask and the Python package hold the one list of registrations, as
//! `&'static dyn` [`Mechanism`]s made by [`Registered`]; every command (`figures`, `explore`,
//! `urdf`, `mjcf`) finds a mechanism in it by [`Names::matches`], so each accepts the canonical
//! names and the aliases. This crate knows no mechanism: it defines the seam.
//!
//! ```
//! use workspace_sweep::mechanism::{Mechanism, Names, Registered, Registration};
//! use workspace_sweep::explore::metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};
//!
//! /// A toy mechanism: a rod whose only metric is its length.
//! struct Rod;
//! #[derive(serde::Serialize, serde::Deserialize)]
//! #[serde(deny_unknown_fields)]
//! struct RodDesign { length_m: f64 }
//! fn length(d: &RodDesign, _: MetricResolution) -> Result<Vec<f64>, DesignError> { Ok(vec![d.length_m]) }
//! impl Registration for Rod {
//!     type Design = RodDesign;
//!     type Built = RodDesign;
//!     const NAMES: Names = Names { canonical: "rod", aliases: &["stick"] };
//!     const DESIGN_TYPE: &'static str = "RodDesign";
//!     fn paper_design() -> RodDesign { RodDesign { length_m: 1.0 } }
//!     fn build(d: &RodDesign) -> Result<RodDesign, DesignError> {
//!         if d.length_m > 0.0 { Ok(RodDesign { length_m: d.length_m }) } else { Err("length_m must be positive".into()) }
//!     }
//!     const GROUPS: &'static [MetricGroup<RodDesign>] = &[MetricGroup {
//!         name: "size",
//!         resolution: "exact at every level",
//!         metrics: &[MetricSpec::new("length", "m", Better::Lower, "the rod's length")],
//!         eval: length,
//!     }];
//! }
//! static ROD: Registered<Rod> = Registered::new();
//! let m: &dyn Mechanism = &ROD;
//! assert!(m.names().matches("stick"));
//! let v = m.evaluate(&serde_json::json!({"length_m": 2.0}), &[0], MetricResolution::Test).unwrap();
//! assert_eq!(v, vec![vec![2.0]]);
//! assert!(m.check(&serde_json::json!({"length_m": -1.0})).is_err());
//! ```

use std::marker::PhantomData;

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use thiserror::Error;

use crate::explore::metric::{DesignError, MetricGroup, MetricResolution, MetricSpec};
use crate::export::{Export, ExportError};
use crate::figure::{DesignFile, FigureError, FigureSpec, Resolution};
use crate::scene::{Scene, SceneError};

/// A mechanism's names: the canonical one (its crate's, or `chain`) and the aliases every
/// command takes as well (the paper's first author).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Names {
    /// What `summary.json`, space files and the figure list write.
    pub canonical: &'static str,
    /// Other names for it.
    pub aliases: &'static [&'static str],
}

impl Names {
    /// Whether `name` is the canonical name or an alias.
    pub fn matches(&self, name: &str) -> bool {
        self.canonical == name || self.aliases.contains(&name)
    }

    /// `canonical (or alias, ...)`, as error messages list a mechanism.
    pub fn listed(&self) -> String {
        match self.aliases {
            [] => self.canonical.to_string(),
            a => format!("{} (or {})", self.canonical, a.join(", ")),
        }
    }
}

/// What a mechanism crate implements, once: the typed side of the seam.
///
/// The design is deserialised once per evaluation ([`Registration::build`]) and every metric
/// group evaluates the prepared [`Registration::Built`].
pub trait Registration: Send + Sync + 'static {
    /// The one design type of the mechanism: what every design file, space file and command
    /// reads (serde, unknown fields refused).
    type Design: Serialize + DeserializeOwned;
    /// A validated design, prepared for the metric groups (the built mechanism).
    type Built;
    /// Its names.
    const NAMES: Names;
    /// The design type's path as users name it (`parallel_shoulder::design::Design`).
    const DESIGN_TYPE: &'static str;
    /// Its metric groups for `cargo xtask explore` (none by default).
    const GROUPS: &'static [MetricGroup<Self::Built>] = &[];
    /// Its 3D scene of a design at a resolution (parts, poses, clouds: what `cargo xtask view`
    /// draws); `None` (the default): no view.
    const SCENE: Option<SceneFn<Self::Design>> = None;
    /// Its MuJoCo model of a design with `poses` reference poses (`cargo xtask mjcf`); `None`
    /// (the default): no MJCF model.
    const MJCF: Option<MjcfFn<Self::Design>> = None;
    /// Its URDF of a design (a tree, or a closed loop's spanning tree with its cut joints;
    /// `cargo xtask urdf`); `None` (the default): no URDF.
    const URDF: Option<UrdfFn<Self::Design>> = None;
    /// Whether [`Registration::paper_design`] is a paper's design; `false` (the general chain):
    /// the exports need a design file.
    const HAS_PAPER_DESIGN: bool = true;
    /// The paper's design.
    fn paper_design() -> Self::Design;
    /// Validates a design and prepares it; the error names the value and its valid range.
    fn build(design: &Self::Design) -> Result<Self::Built, DesignError>;
    /// Its figures (none by default).
    fn figures() -> Vec<FigureSpec> {
        Vec::new()
    }
}

/// A mechanism's scene function ([`Registration::SCENE`]).
pub type SceneFn<D> = fn(&D, Resolution) -> Result<Scene, SceneError>;

/// A mechanism's MJCF export ([`Registration::MJCF`]).
pub type MjcfFn<D> = fn(&D, usize) -> Result<Export, ExportError>;

/// A mechanism's URDF export ([`Registration::URDF`]).
pub type UrdfFn<D> = fn(&D) -> Result<String, ExportError>;

/// Why a mechanism's 3D scene could not be made.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// The design file does not parse into the mechanism's design.
    #[error(transparent)]
    Design(#[from] FigureError),
    /// The mechanism registers no scene.
    #[error("mechanism `{0}` has no 3D view")]
    NoView(&'static str),
    /// The scene refused the design or its geometry.
    #[error("{mechanism}: {source}")]
    Scene {
        /// The mechanism's canonical name.
        mechanism: &'static str,
        /// The scene's error.
        source: SceneError,
    },
}

/// Why a design's metrics could not be evaluated.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EvaluationError {
    /// The design does not deserialise or does not validate.
    #[error("design validation: {0}")]
    Design(#[source] DesignError),
    /// A group index beyond the mechanism's groups.
    #[error("metric group {index} does not exist (the mechanism has {count})")]
    NoGroup {
        /// The index given.
        index: usize,
        /// How many groups there are.
        count: usize,
    },
    /// A group's computation failed or gave a non-finite value.
    #[error("{group} metrics: {source}")]
    Group {
        /// The group.
        group: &'static str,
        /// Its error.
        #[source]
        source: DesignError,
    },
}

/// One metric group as the untyped side lists it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GroupInfo {
    /// Short name (`survey`, `dexterity`, ...).
    pub name: &'static str,
    /// What the three resolution levels mean for it.
    pub resolution: &'static str,
    /// Its metrics, in evaluation order.
    pub metrics: &'static [MetricSpec],
}

/// A registered mechanism as every command uses it: the design as a serde value (the form in
/// which space files vary fields), dispatched to the typed [`Registration`] by [`Registered`].
pub trait Mechanism: Send + Sync {
    /// Its names.
    fn names(&self) -> Names;
    /// The design type's path, for messages (`parallel_shoulder::design::Design`).
    fn design_type(&self) -> &'static str;
    /// The paper's design as a serde value.
    fn paper_design(&self) -> Value;
    /// Deserialises and validates a design value.
    fn check(&self, design: &Value) -> Result<(), DesignError>;
    /// The metric groups.
    fn groups(&self) -> Vec<GroupInfo>;
    /// The values of groups `groups` (indices into [`Mechanism::groups`]) for one design, one
    /// vector per group in the order given, every value finite: the design is deserialised and
    /// built once.
    fn evaluate(
        &self,
        design: &Value,
        groups: &[usize],
        res: MetricResolution,
    ) -> Result<Vec<Vec<f64>>, EvaluationError>;
    /// The figures.
    fn figures(&self) -> Vec<FigureSpec>;
    /// Whether its default design is a paper's ([`Registration::HAS_PAPER_DESIGN`]).
    fn has_paper_design(&self) -> bool;
    /// Whether it has an MJCF model ([`Mechanism::mjcf`]).
    fn has_mjcf(&self) -> bool;
    /// Whether it has a URDF ([`Mechanism::urdf`]).
    fn has_urdf(&self) -> bool;
    /// Its MJCF export of a design file's design (the paper's without one), or `None`: no model.
    fn mjcf(&self, design: Option<&DesignFile>, poses: usize) -> Option<Result<Export, ExportError>>;
    /// Its URDF export of a design file's design (the paper's without one), or `None`: no URDF.
    fn urdf(&self, design: Option<&DesignFile>) -> Option<Result<String, ExportError>>;
    /// Whether it has a 3D view ([`Mechanism::scene`]).
    fn has_scene(&self) -> bool;
    /// The 3D scene of a design file's design (the paper's without one) at `res`.
    fn scene(&self, design: Option<&DesignFile>, res: Resolution) -> Result<Scene, ViewError>;
}

impl core::fmt::Debug for dyn Mechanism {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.names().canonical)
    }
}

impl dyn Mechanism {
    /// Every metric with its group index and its index inside the group, in registry order.
    pub fn metrics(&self) -> Vec<(usize, usize, MetricSpec)> {
        self.groups()
            .iter()
            .enumerate()
            .flat_map(|(g, group)| group.metrics.iter().enumerate().map(move |(k, m)| (g, k, *m)))
            .collect()
    }

    /// The group and in-group index of metric `name`.
    pub fn find_metric(&self, name: &str) -> Option<(usize, usize)> {
        self.metrics().into_iter().find(|(_, _, m)| m.name == name).map(|(g, k, _)| (g, k))
    }

    /// Every metric of `design` at `res`, `(name, value)` in registry order.
    pub fn evaluate_all(
        &self,
        design: &Value,
        res: MetricResolution,
    ) -> Result<Vec<(&'static str, f64)>, EvaluationError> {
        let groups = self.groups();
        let all: Vec<usize> = (0..groups.len()).collect();
        let values = self.evaluate(design, &all, res)?;
        Ok(groups.iter().zip(values).flat_map(|(g, v)| g.metrics.iter().map(|m| m.name).zip(v)).collect())
    }
}

/// The `dyn` [`Mechanism`] of a [`Registration`]: a zero-sized value, so that a registry is a
/// list of `&'static dyn Mechanism` (`static P: Registered<MyMechanism> = Registered::new();`).
pub struct Registered<R>(PhantomData<fn() -> R>);

impl<R> Registered<R> {
    /// The registration of `R`.
    pub const fn new() -> Self {
        Self(PhantomData)
    }
}

impl<R> Default for Registered<R> {
    fn default() -> Self {
        Self::new()
    }
}

/// A design file's design, or the paper's without one.
fn design_of<R: Registration>(design: Option<&DesignFile>) -> Result<R::Design, FigureError> {
    match design {
        Some(f) => f.parse(),
        None => Ok(R::paper_design()),
    }
}

fn parse<R: Registration>(design: &Value) -> Result<R::Built, DesignError> {
    let d = R::Design::deserialize(design)?;
    R::build(&d)
}

use serde::Deserialize as _;

impl<R: Registration> Mechanism for Registered<R> {
    fn names(&self) -> Names {
        R::NAMES
    }

    fn design_type(&self) -> &'static str {
        R::DESIGN_TYPE
    }

    fn paper_design(&self) -> Value {
        serde_json::to_value(R::paper_design()).unwrap_or(Value::Null)
    }

    fn check(&self, design: &Value) -> Result<(), DesignError> {
        parse::<R>(design).map(|_| ())
    }

    fn groups(&self) -> Vec<GroupInfo> {
        R::GROUPS
            .iter()
            .map(|g| GroupInfo { name: g.name, resolution: g.resolution, metrics: g.metrics })
            .collect()
    }

    fn evaluate(
        &self,
        design: &Value,
        groups: &[usize],
        res: MetricResolution,
    ) -> Result<Vec<Vec<f64>>, EvaluationError> {
        let count = R::GROUPS.len();
        let chosen = groups
            .iter()
            .map(|&index| R::GROUPS.get(index).ok_or(EvaluationError::NoGroup { index, count }))
            .collect::<Result<Vec<_>, _>>()?;
        let built = parse::<R>(design).map_err(EvaluationError::Design)?;
        chosen
            .into_iter()
            .map(|g| {
                let values = (g.eval)(&built, res)
                    .and_then(|v| {
                        if v.len() == g.metrics.len() {
                            Ok(v)
                        } else {
                            Err(format!("returned {} values for {} metrics", v.len(), g.metrics.len()).into())
                        }
                    })
                    .and_then(|v| kin_core::input::finite_output(g.name, &v).map(|()| v).map_err(Into::into));
                values.map_err(|source| EvaluationError::Group { group: g.name, source })
            })
            .collect()
    }

    fn figures(&self) -> Vec<FigureSpec> {
        R::figures()
    }

    fn has_paper_design(&self) -> bool {
        R::HAS_PAPER_DESIGN
    }

    fn has_mjcf(&self) -> bool {
        R::MJCF.is_some()
    }

    fn has_urdf(&self) -> bool {
        R::URDF.is_some()
    }

    fn mjcf(&self, design: Option<&DesignFile>, poses: usize) -> Option<Result<Export, ExportError>> {
        let export = R::MJCF?;
        Some(design_of::<R>(design).map_err(ExportError::design).and_then(|d| export(&d, poses)))
    }

    fn urdf(&self, design: Option<&DesignFile>) -> Option<Result<String, ExportError>> {
        let export = R::URDF?;
        Some(design_of::<R>(design).map_err(ExportError::design).and_then(|d| export(&d)))
    }

    fn has_scene(&self) -> bool {
        R::SCENE.is_some()
    }

    fn scene(&self, design: Option<&DesignFile>, res: Resolution) -> Result<Scene, ViewError> {
        let scene = R::SCENE.ok_or(ViewError::NoView(R::NAMES.canonical))?;
        scene(&design_of::<R>(design)?, res)
            .map_err(|source| ViewError::Scene { mechanism: R::NAMES.canonical, source })
    }
}
