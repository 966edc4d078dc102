//! The reachable workspace of a chain's end point: a deterministic rayon sweep of the joint
//! ranges, its voxel volume without and with a body ([`Torso`], an elliptical cylinder), the
//! bounding box, a plan-view section, and the convergence of the volume in sample count and
//! voxel size (Korayem's Figs. 3-4 are this sweep of his arm, [`crate::korayem::figures`]).
//!
//! Joint samples are a Halton sequence of the joint box ([`crate::sampling`]), so the first `n`
//! samples of `2n` are the same and doubling the count refines the same estimate. A sample
//! counts "with the torso" only if no link segment (the lines between consecutive frame
//! origins) passes through the body, decided by collision's exact
//! [`EllipticCylinder::segment_enters_interior`]. Voxels are
//! [`workspace_sweep::voxel::OccupancyGrid`]s.

use collision::{EllipticCylinder, Shape};
use nalgebra::{Isometry3, Point3, SVector, Vector3};
use serde::{Deserialize, Serialize};
use workspace_sweep::sweep::{Reduce, reduce};
use workspace_sweep::voxel::OccupancyGrid;

use crate::chain::SerialChain;
use crate::error::{ArmError, MAX_LENGTH_M, Result, check_positive};
use crate::sampling::halton_joints_towards_limits_unchecked;

mod closure;
mod convergence;
mod monte_carlo;

/// The workspace modules' test fixture: the mixed test chain with every joint limited to
/// [-1, 1.5] rad (or m), and a torso beside its base.
#[cfg(test)]
pub(crate) fn test_chain_and_torso() -> (SerialChain<6>, Torso) {
    let limits = [crate::chain::JointLimits::new(-1.0, 1.5).unwrap(); 6];
    let chain = crate::chain::tests::mixed_chain().with_limits(limits).unwrap();
    let torso = Torso {
        centre_x_m: 0.35,
        centre_y_m: 0.0,
        semi_axis_x_m: 0.1,
        semi_axis_y_m: 0.2,
        z_min_m: -0.3,
        z_max_m: 0.1,
    };
    (chain, torso)
}
pub use closure::{ClosedWorkspace, MAX_CLOSURE_SEARCHES, close};
pub use convergence::{Convergence, ConvergenceRow, MAX_COUNTS, converged_volume, convergence};
pub use monte_carlo::{DEFAULT_STARTS, MembershipSurvey, membership_survey, monte_carlo_volume};

/// Most joint samples of one sweep.
pub const MAX_SAMPLES: usize = 1 << 32;

/// A body as an elliptical cylinder with its axis parallel to z, given by the centre of its
/// cross-section, its semi-axes and its z range (base-frame metres). Korayem's body is one
/// ([`crate::korayem::torso`] gives the dimensions assumed for the paper's figures).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Torso {
    /// Centre of the cross-section, x (m).
    pub centre_x_m: f64,
    /// Centre of the cross-section, y (m).
    pub centre_y_m: f64,
    /// Semi-axis along x (m).
    pub semi_axis_x_m: f64,
    /// Semi-axis along y (m).
    pub semi_axis_y_m: f64,
    /// Smallest z of the cylinder (m).
    pub z_min_m: f64,
    /// Largest z of the cylinder (m).
    pub z_max_m: f64,
}

impl Torso {
    /// Checks: coordinates finite and within ±[`MAX_LENGTH_M`], positive semi-axes,
    /// `z_min < z_max`.
    pub fn validate(&self) -> Result<()> {
        let all = [self.centre_x_m, self.centre_y_m, self.z_min_m, self.z_max_m];
        kin_core::input::bounded_all("torso coordinate (m)", &all, MAX_LENGTH_M)?;
        check_positive("torso semi-axis x (m)", self.semi_axis_x_m)?;
        check_positive("torso semi-axis y (m)", self.semi_axis_y_m)?;
        kin_core::input::in_range("torso z_min (m)", self.z_min_m, -MAX_LENGTH_M, self.z_max_m)?;
        if !(self.z_min_m < self.z_max_m) {
            return Err(ArmError::InvalidChain { reason: "torso z_min must be below z_max".into() });
        }
        Ok(())
    }

    /// The torso as collision's solid ([`collision::EllipticCylinder`], centred on its local
    /// origin) and the base-frame position of that origin.
    pub fn cylinder(&self) -> Result<(EllipticCylinder, Vector3<f64>)> {
        self.validate()?;
        let cyl = EllipticCylinder::new(
            self.semi_axis_x_m,
            self.semi_axis_y_m,
            0.5 * (self.z_max_m - self.z_min_m),
        )
        .map_err(|e| ArmError::InvalidChain { reason: format!("torso: {e}") })?;
        Ok((cyl, Vector3::new(self.centre_x_m, self.centre_y_m, 0.5 * (self.z_min_m + self.z_max_m))))
    }

    /// Whether `p` lies strictly inside ([`EllipticCylinder::contains_strictly`]).
    /// False for an invalid torso ([`Torso::validate`] says why).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.cylinder().is_ok_and(|(cyl, centre)| cyl.contains_strictly(&(p - centre)))
    }

    /// Whether the segment `a`-`b` passes through the interior (touching the surface does not
    /// count): collision's exact [`EllipticCylinder::segment_enters_interior`].
    /// False for an invalid torso ([`Torso::validate`] says why).
    pub fn segment_passes_through(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        self.cylinder().is_ok_and(|(cyl, centre)| cyl.segment_enters_interior(&(a - centre), &(b - centre)))
    }

    /// The torso as a [`collision`] shape and its pose, for clearance queries with thick links.
    pub fn collision_shape(&self) -> Result<(Isometry3<f64>, Shape)> {
        let (cyl, centre) = self.cylinder()?;
        let shape = Shape::elliptic_cylinder(cyl.semi_axis_x(), cyl.semi_axis_y(), cyl.half_height())
            .map_err(|e| ArmError::InvalidChain { reason: format!("torso: {e}") })?;
        Ok((Isometry3::translation(centre.x, centre.y, centre.z), shape))
    }
}

/// What to sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Joint samples (Halton points of the joint box).
    pub samples: usize,
    /// Largest voxel side (m); the ladder halves it `levels - 1` times.
    pub coarsest_voxel_m: f64,
    /// Number of voxel sizes.
    pub levels: usize,
    /// The body.
    pub torso: Torso,
    /// Height of the plan-view section (m).
    pub section_z_m: f64,
}

impl WorkspaceSpec {
    /// Checks the counts, sizes and torso.
    pub fn validate(&self) -> Result<()> {
        kin_core::input::count("workspace samples", self.samples, 1, MAX_SAMPLES)?;
        kin_core::input::count("voxel levels", self.levels, 1, 8)?;
        check_positive("coarsest voxel (m)", self.coarsest_voxel_m)?;
        kin_core::input::in_range("section height (m)", self.section_z_m, -MAX_LENGTH_M, MAX_LENGTH_M)?;
        self.torso.validate()
    }
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundingBox {
    /// Smallest coordinates (m).
    pub min: Vector3<f64>,
    /// Largest coordinates (m).
    pub max: Vector3<f64>,
}

impl BoundingBox {
    /// A box from its corners: finite, within ±[`MAX_LENGTH_M`], `min <= max` componentwise.
    pub fn new(min: Vector3<f64>, max: Vector3<f64>) -> Result<Self> {
        let b = Self { min, max };
        b.validate()?;
        Ok(b)
    }

    /// Checks the corners: finite, within ±[`MAX_LENGTH_M`], `min <= max` componentwise (an
    /// empty sweep's box, `+inf..-inf`, fails).
    pub fn validate(&self) -> Result<()> {
        kin_core::input::bounded_all("bounding box min (m)", self.min.as_slice(), MAX_LENGTH_M)?;
        kin_core::input::bounded_all("bounding box max (m)", self.max.as_slice(), MAX_LENGTH_M)?;
        for k in 0..3 {
            kin_core::input::in_range_at("bounding box max (m)", k, self.max[k], self.min[k], MAX_LENGTH_M)?;
        }
        Ok(())
    }

    fn empty() -> Self {
        Self { min: Vector3::repeat(f64::INFINITY), max: Vector3::repeat(f64::NEG_INFINITY) }
    }
    fn add(&mut self, p: &Vector3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }
    fn merge(&mut self, o: &Self) {
        self.min = self.min.inf(&o.min);
        self.max = self.max.sup(&o.max);
    }
    /// Edge lengths (m).
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }
}

/// A bound on the distance of any frame origin from the base: [`max_reach`] with each prismatic
/// joint's travel capped at 1000, so that a voxel grid over it stays finite.
pub fn reach_bound<const N: usize>(chain: &SerialChain<N>) -> f64 {
    reach_with_travel_cap(chain, 1e3)
}

/// The farthest any frame origin can be from the base within the joint limits: the sum over the
/// links of |a| + |d| plus, for a prismatic joint, its largest travel |q| (each link moves the
/// next origin by a translation of at most that length). `None` when a prismatic joint's travel
/// is unlimited.
///
/// ```
/// use serial_arm_dh::{korayem, workspace::max_reach};
/// // Korayem's arm: shoulder, upper arm and forearm end to end (0.11 + 0.27 + 0.23 m).
/// assert!((max_reach(&korayem::arm()).unwrap() - 0.61).abs() < 1e-12);
/// ```
pub fn max_reach<const N: usize>(chain: &SerialChain<N>) -> Option<f64> {
    Some(reach_with_travel_cap(chain, f64::INFINITY)).filter(|r| r.is_finite())
}

fn reach_with_travel_cap<const N: usize>(chain: &SerialChain<N>, cap: f64) -> f64 {
    chain
        .links()
        .iter()
        .zip(chain.limits())
        .map(|(l, lim)| {
            let travel = match l.joint {
                kin_core::dh::JointKind::Revolute => 0.0,
                kin_core::dh::JointKind::Prismatic => lim.lower.abs().max(lim.upper.abs()).min(cap),
            };
            l.params.a.abs() + l.params.d.abs() + travel
        })
        .sum()
}

/// The result of one sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// Occupancy of all wrist points, largest voxel first.
    pub free: Vec<OccupancyGrid>,
    /// Occupancy of the wrist points whose arm clears the torso.
    pub with_torso: Vec<OccupancyGrid>,
    /// Bounding box of all wrist points.
    pub bbox_free: BoundingBox,
    /// Bounding box of the clear ones.
    pub bbox_torso: BoundingBox,
    /// Samples swept.
    pub samples: usize,
    /// Samples whose arm clears the torso.
    pub clear: usize,
}

/// One evaluated sample: the wrist point and whether the arm clears the torso.
type Sample = (Vector3<f64>, bool);

impl Reduce<Sample> for Workspace {
    fn add(&mut self, index: usize, item: &Sample) {
        let _ = index;
        let (p, clear) = item;
        let point = Point3::from(*p);
        // The two ladders have the same sizes and extent: one cell index serves both. The
        // ladder halves from level to level (`empty_workspace`), so the finest cell's
        // coordinates, halved, give every coarser cell (`OccupancyGrid::halved_cell`: the same
        // index as `cell`, without its divisions).
        let mut finer: Option<(usize, [usize; 3])> = None;
        for k in (0..self.free.len()).rev() {
            let derived = finer.and_then(|(f, c)| self.free[k].halved_cell(&self.free[f], c));
            let cell = match derived {
                Some((index, coords)) => {
                    finer = Some((k, coords));
                    Some(index)
                }
                None => {
                    let coords = self.free[k].cell_coords(&point);
                    finer = coords.map(|c| (k, c));
                    coords.and_then(|c| self.free[k].index_of(c))
                }
            };
            if let Some(c) = cell {
                self.free[k].insert_cell(c);
                if *clear {
                    self.with_torso[k].insert_cell(c);
                }
            }
        }
        self.bbox_free.add(p);
        self.samples += 1;
        if *clear {
            self.bbox_torso.add(p);
            self.clear += 1;
        }
    }
    fn merge(&mut self, later: Self) {
        for (a, b) in self.free.iter_mut().zip(later.free) {
            a.merge_from(b);
        }
        for (a, b) in self.with_torso.iter_mut().zip(later.with_torso) {
            a.merge_from(b);
        }
        self.bbox_free.merge(&later.bbox_free);
        self.bbox_torso.merge(&later.bbox_torso);
        self.samples += later.samples;
        self.clear += later.clear;
    }
}

/// Whether no link segment of the chain at `q` passes through the torso.
pub fn clears_torso<const N: usize>(
    chain: &SerialChain<N>,
    q: &SVector<f64, N>,
    torso: &Torso,
) -> Result<bool> {
    let body = torso.cylinder()?;
    chain.check_limits(q)?;
    Ok(frames_clear(&chain.origins_unchecked(q), &body))
}

/// Whether no segment between consecutive frame origins (the base origin, then `origins`)
/// passes through the cylinder (centred at `centre`).
#[inline]
fn frames_clear<const N: usize>(
    origins: &[Vector3<f64>; N],
    (cyl, centre): &(EllipticCylinder, Vector3<f64>),
) -> bool {
    let mut prev = -centre;
    for origin in origins {
        let o = origin - centre;
        if cyl.segment_enters_interior(&prev, &o) {
            return false;
        }
        prev = o;
    }
    true
}

/// Sweeps the first `spec.samples` Halton samples of the chain's joint box. Deterministic: the
/// same result for any thread count.
pub fn sweep<const N: usize>(chain: &SerialChain<N>, spec: &WorkspaceSpec) -> Result<Workspace> {
    spec.validate()?;
    let mut w = sweep_range(chain, spec, 0, spec.samples)?;
    w.settle();
    Ok(w)
}

/// The empty workspace of a spec: its voxel ladder, empty boxes, no samples.
fn empty_workspace<const N: usize>(chain: &SerialChain<N>, spec: &WorkspaceSpec) -> Result<Workspace> {
    let half = reach_bound(chain) + spec.coarsest_voxel_m;
    let ladder = (0..spec.levels)
        .map(|k| OccupancyGrid::new(spec.coarsest_voxel_m / f64::powi(2.0, k as i32), half))
        .collect::<core::result::Result<Vec<_>, _>>()?;
    Ok(Workspace {
        free: ladder.clone(),
        with_torso: ladder,
        bbox_free: BoundingBox::empty(),
        bbox_torso: BoundingBox::empty(),
        samples: 0,
        clear: 0,
    })
}

/// The samples `start..end` of the sweep (a checked spec), unsettled. Occupancy, boxes and counts
/// merge exactly, so sweeping `0..a` and `a..b` and merging equals sweeping `0..b`.
fn sweep_range<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    start: usize,
    end: usize,
) -> Result<Workspace> {
    let empty = empty_workspace(chain, spec)?;
    let limits = *chain.limits();
    let body = spec.torso.cylinder()?;
    Ok(reduce(
        end.saturating_sub(start),
        || empty.clone(),
        |i| {
            let q = halton_joints_towards_limits_unchecked(&limits, (start + i) as u64);
            let origins = chain.origins_unchecked(&q);
            (origins.last().copied().unwrap_or_default(), frames_clear(&origins, &body))
        },
    ))
}

impl Workspace {
    fn settle(&mut self) {
        self.free.iter_mut().chain(&mut self.with_torso).for_each(OccupancyGrid::settle);
    }
}

/// The plan-view section: centres `(x, y)` of the voxels (of ladder level `level`) cut by the
/// plane `z`, with whether the voxel is also reachable with the torso.
pub fn plan_section(w: &Workspace, level: usize, z: f64) -> Vec<(f64, f64, bool)> {
    let (Some(free), Some(torso)) = (w.free.get(level), w.with_torso.get(level)) else {
        return Vec::new();
    };
    let h = free.size();
    // The layer of cells holding the plane: centre - z in (-h/2, h/2].
    let slab = |c: &Point3<f64>| c.z - z > -0.5 * h && c.z - z <= 0.5 * h;
    free.centres().into_iter().filter(slab).map(|c| (c.x, c.y, torso.contains(&c))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::JointLimits;

    /// `max_reach` bounds every frame origin, the joint limits and their corners included, and is
    /// `None` for an unlimited prismatic joint.
    #[test]
    fn max_reach_bounds_every_frame_origin() {
        let (chain, _) = test_chain_and_torso(); // revolute and prismatic joints, both conventions
        let r = max_reach(&chain).unwrap();
        assert!(r <= reach_bound(&chain));
        let mut farthest: f64 = 0.0;
        for i in 0..20_000 {
            let q = halton_joints_towards_limits_unchecked(chain.limits(), i);
            for o in chain.origins_unchecked(&q) {
                farthest = farthest.max(o.norm());
            }
        }
        assert!(farthest <= r && farthest > 0.5 * r, "{farthest} {r}");
        let open = chain.with_limits([JointLimits::unlimited(); 6]).unwrap();
        assert_eq!(max_reach(&open), None);
        assert!(reach_bound(&open).is_finite());
    }
}
