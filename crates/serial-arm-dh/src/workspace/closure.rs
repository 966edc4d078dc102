//! Closing a sampled occupancy grid: the voxels that the workspace meets but no joint sample
//! landed in.
//!
//! A sweep marks the voxels its samples land in, so it misses the voxels that the workspace only
//! grazes: a thin sliver of a boundary voxel is the image of a thin sliver of the joint box, hit
//! by few samples. The count of voxels therefore keeps growing with the samples, slowly, long
//! after the volume seems to have settled. The closure finds them
//! directly. The workspace is connected and the closure of its interior, so every voxel whose
//! interior it meets is joined to a sampled one by a path through the workspace's interior, and
//! such a path can be moved off the voxels' edges and corners: it passes from voxel to voxel
//! through faces. A breadth-first growth over the 6 face neighbours, testing each candidate
//! once, therefore reaches every voxel the workspace meets in more than a face, provided no test
//! misses (a voxel met only on its boundary has no sample land in it either). The part of the
//! workspace reached clear of the torso may fall into pieces; a piece that no sample reached
//! stays unfound.
//!
//! A candidate voxel is tested by the bounded search of the Monte-Carlo check
//! ([`super::monte_carlo`]'s `reach_box`: Gauss-Newton on the distance to the voxel's cube, joints
//! resting on their limits where they must). It runs from the table starts whose end points lie
//! nearest the cube's centre (those clearing the torso, for the torso's grid). A voxel found is
//! certified: the end point of the configuration found, put through the grid's own binning,
//! falls in that voxel (and that configuration's links clear the torso, for the torso's grid).
//! So the closure only adds voxels that samples could land in. It can miss a voxel whose
//! reaching configurations are all far, in joint space, from every start near it, so it still
//! errs low, by much less than the samples alone.
//!
//! Each round tests the new candidates in parallel, and the test of a voxel depends on nothing
//! but that voxel and the start table, so the result is the same for any thread count and
//! any order.

use nalgebra::{Point3, SVector, Vector3};
use rayon::prelude::*;
use workspace_sweep::voxel::OccupancyGrid;

use super::monte_carlo::membership::reach_box;
use super::monte_carlo::starts::{MAX_STARTS, StartTable};
use super::{Torso, Workspace, frames_clear};
use crate::chain::SerialChain;
use crate::error::Result;
use collision::EllipticCylinder;

/// The search aims at the voxel's cube shrunk by this share of its side on every face, with
/// the same tolerance. An end point within the tolerance of the shrunk cube lies inside the cube
/// by at least the rounding of the binning.
const MARGIN: f64 = 1e-3;

/// Most searches of one closure (candidate voxels times starts, each search a few Jacobian
/// evaluations, a microsecond or a few): seconds of one core at most. A finer grid's boundary
/// needs more; [`close`] refuses before a round would pass this.
pub const MAX_CLOSURE_SEARCHES: usize = 1 << 20;

/// A sweep's occupancy at one voxel size, closed ([`close`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedWorkspace {
    /// The voxels the wrist reaches: the sampled ones and those the closure added.
    pub free: OccupancyGrid,
    /// The voxels reached with the arm clear of the torso (a subset of `free`).
    pub with_torso: OccupancyGrid,
    /// Candidate voxels tested for `free`, and how many were added.
    pub free_tested_added: (usize, usize),
    /// Candidate voxels tested for `with_torso`, and how many were added.
    pub torso_tested_added: (usize, usize),
}

/// Closes level `level` of the sweep `w` of `chain` (module docs): the voxels of both grids grown
/// over their face neighbours, each candidate searched from its `starts` (1 to 64) nearest table
/// starts. `torso` must be the sweep's. The torso's grid grows only into voxels of the closed
/// free grid. Errors: `starts` or `level` out of range, an invalid torso, or a boundary that
/// would take more than [`MAX_CLOSURE_SEARCHES`] searches (a coarser voxel, or fewer starts, needs
/// fewer).
///
/// ```
/// use serial_arm_dh::{korayem, workspace::{close, sweep, WorkspaceSpec}};
/// let arm = korayem::arm();
/// let spec = WorkspaceSpec {
///     samples: 2_000, coarsest_voxel_m: 0.1, levels: 1, torso: korayem::torso(), section_z_m: 0.0,
/// };
/// let w = sweep(&arm, &spec).unwrap();
/// let c = close(&arm, &w, 0, &spec.torso, 4).unwrap();
/// assert!(c.free.len() > w.free[0].len() && c.with_torso.len() >= w.with_torso[0].len());
/// assert!(close(&arm, &w, 1, &spec.torso, 4).is_err()); // one level only
/// ```
pub fn close<const N: usize>(
    chain: &SerialChain<N>,
    w: &Workspace,
    level: usize,
    torso: &Torso,
    starts: usize,
) -> Result<ClosedWorkspace> {
    kin_core::input::count("closure starts", starts, 1, MAX_STARTS)?;
    let levels = w.free.len().min(w.with_torso.len());
    kin_core::input::count("workspace levels", levels, 1, usize::MAX)?;
    kin_core::input::count("workspace level", level, 0, levels - 1)?;
    let (free, clear) = (&w.free[level], &w.with_torso[level]);
    let body = torso.cylinder()?;
    let table = StartTable::new(chain, Some(&body));
    let grow = Growth {
        chain,
        table: &table,
        starts,
        reach: super::max_reach(chain).map_or(f64::INFINITY, |r| r * (1.0 + 1e-12)),
    };
    let (free, free_tested_added) = grow.closed(free, None, 0)?;
    let (with_torso, torso_tested_added) = grow.closed(clear, Some((&body, &free)), free_tested_added.0)?;
    Ok(ClosedWorkspace { free, with_torso, free_tested_added, torso_tested_added })
}

/// What one growth needs: the chain, its start table and the starts per candidate.
struct Growth<'a, const N: usize> {
    chain: &'a SerialChain<N>,
    table: &'a StartTable<N>,
    starts: usize,
    /// [`super::max_reach`] with a margin for rounding (infinite where it is unbounded): no end
    /// point lies farther from the base.
    reach: f64,
}

/// The torso and the grid a torso's growth stays within.
type Within<'a> = Option<(&'a (EllipticCylinder, Vector3<f64>), &'a OccupancyGrid)>;

impl<const N: usize> Growth<'_, N> {
    /// `sampled` grown to its closure, with the candidates tested and the voxels added, after
    /// `before` candidates tested by an earlier growth (for the [`MAX_CLOSURE_SEARCHES`] cap).
    fn closed(
        &self,
        sampled: &OccupancyGrid,
        within: Within<'_>,
        before: usize,
    ) -> Result<(OccupancyGrid, (usize, usize))> {
        let mut grid = sampled.clone().settled();
        let n = grid.cells_per_axis();
        // Voxels occupied or already queued: each is tested once.
        let mut seen = vec![0u64; (n * n * n).div_ceil(64)];
        let occupied = grid.occupied_cells();
        for &c in &occupied {
            seen[c as usize / 64] |= 1 << (c % 64);
        }
        let (mut tested, mut added) = (0, 0);
        let mut frontier = candidates(&grid, &occupied, &mut seen, within.map(|w| w.1));
        while !frontier.is_empty() {
            tested += frontier.len();
            let searches = (before + tested).saturating_mul(self.starts);
            kin_core::input::count(
                "closure searches (candidate voxels x starts)",
                searches,
                0,
                MAX_CLOSURE_SEARCHES,
            )?;
            let hits: Vec<bool> = frontier.par_iter().map(|&c| self.meets(&grid, c, within)).collect();
            let found: Vec<u32> = frontier.iter().zip(hits).filter(|(_, h)| *h).map(|(&c, _)| c).collect();
            added += found.len();
            for &c in &found {
                grid.insert_cell(c);
            }
            grid.settle();
            frontier = candidates(&grid, &found, &mut seen, within.map(|w| w.1));
        }
        Ok((grid, (tested, added)))
    }

    /// Whether a configuration found from the nearest starts puts the end point in voxel `cell`
    /// (with its links clear of the torso, for a torso's growth).
    fn meets(&self, grid: &OccupancyGrid, cell: u32, within: Within<'_>) -> bool {
        let Some((lo, hi)) = grid.coords_of(cell).and_then(|c| grid.cell_bounds(c)) else { return false };
        // A voxel wholly beyond the end point's reach is met by no search: none is tried.
        let nearest_point = Vector3::zeros().sup(&lo.coords).inf(&hi.coords);
        if nearest_point.norm() > self.reach {
            return false;
        }
        let m = MARGIN * grid.size();
        let (aim_lo, aim_hi) = (lo.coords.add_scalar(m), hi.coords.add_scalar(-m));
        let centre = (lo.coords + hi.coords) * 0.5;
        let body = within.map(|w| w.0);
        let certified = |q: SVector<f64, N>| {
            let origins = self.chain.origins_unchecked(&q);
            let p = origins.last().copied().unwrap_or_default();
            grid.cell(&Point3::from(p)) == Some(cell) && body.is_none_or(|b| frames_clear(&origins, b))
        };
        let near = self.table.nearest(&centre, self.starts, body.is_some());
        near.indices().any(|k| {
            reach_box(self.chain, (&aim_lo, &aim_hi), self.table.joints(k), m).is_some_and(certified)
        })
    }
}

/// The neighbours of `from` not yet seen (and inside `within`, if given), marked seen, in index
/// order.
fn candidates(
    grid: &OccupancyGrid,
    from: &[u32],
    seen: &mut [u64],
    within: Option<&OccupancyGrid>,
) -> Vec<u32> {
    let mut out = Vec::new();
    for c in from.iter().filter_map(|&c| grid.coords_of(c)) {
        for nb in grid.face_neighbours(c) {
            let (word, bit) = (nb as usize / 64, 1u64 << (nb % 64));
            if seen[word] & bit == 0 && within.is_none_or(|g| g.is_occupied(nb)) {
                seen[word] |= bit;
                out.push(nb);
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::{WorkspaceSpec, sweep};

    fn chain() -> SerialChain<6> {
        crate::workspace::test_chain_and_torso().0
    }

    fn torso() -> Torso {
        crate::workspace::test_chain_and_torso().1
    }

    fn spec(samples: usize, voxel: f64) -> WorkspaceSpec {
        WorkspaceSpec { samples, coarsest_voxel_m: voxel, levels: 1, torso: torso(), section_z_m: 0.0 }
    }

    /// The same closure on one thread and on two.
    #[test]
    fn the_closure_is_the_same_on_any_thread_count() {
        let c = chain();
        let w = sweep(&c, &spec(2_000, 0.12)).unwrap();
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| close(&c, &w, 0, &torso(), 4).unwrap())
        };
        let one = run(1);
        assert!(one.free_tested_added.1 > 0 && one.torso_tested_added.1 > 0, "{one:?}");
        assert_eq!(one, run(2));
    }

    #[test]
    fn bad_levels_and_starts_are_errors() {
        let c = chain();
        let w = sweep(&c, &spec(100, 0.2)).unwrap();
        for (level, starts) in [(1, 4), (usize::MAX, 4), (0, 0), (0, 65)] {
            let e = close(&c, &w, level, &torso(), starts).unwrap_err().to_string();
            assert!(e.contains("level") || e.contains("starts"), "{e}");
        }
        let empty = Workspace { free: vec![], with_torso: vec![], ..w.clone() };
        assert!(close(&c, &empty, 0, &torso(), 4).is_err());
        // A fine grid's boundary needs more searches than the cap: refused, not run for minutes.
        let fine = sweep(&c, &spec(20_000, 2.0 * crate::workspace::reach_bound(&c) / 400.0)).unwrap();
        let e = close(&c, &fine, 0, &torso(), 64).unwrap_err().to_string();
        assert!(e.contains("closure searches"), "{e}");
    }
}
