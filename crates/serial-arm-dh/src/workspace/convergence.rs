//! The convergence of the voxel volume in the sample count: one sweep, grown count by count.
//!
//! The Halton samples are nested (the first `n` of `2n` are the same) and occupancy, boxes and
//! counts merge exactly, so a sweep grown from `n` to `m` samples sweeps only the samples `n..m`
//! and is, bit for bit, the sweep of `m` samples. A table of ascending counts therefore costs the
//! largest count's sweep, not the sum of all; and a [`Convergence`] kept between two tables (two
//! figures of one ladder) costs the larger table only.

use kin_core::input::count;
use workspace_sweep::sweep::Reduce;

use super::{MAX_SAMPLES, Workspace, WorkspaceSpec, empty_workspace, sweep_range};
use crate::chain::SerialChain;
use crate::error::Result;

/// One row of the convergence table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergenceRow {
    /// Joint samples.
    pub samples: usize,
    /// Voxel side (m).
    pub voxel_m: f64,
    /// Volume of all wrist points (m^3).
    pub volume_free_m3: f64,
    /// Volume with the torso (m^3).
    pub volume_torso_m3: f64,
}

/// Most sample counts of one convergence table.
pub const MAX_COUNTS: usize = 64;

/// A sweep that grows: the settled [`Workspace`] of the first [`Convergence::samples`] Halton
/// samples of a chain's joint box, with a [`ConvergenceRow`] per voxel size of the spec's ladder
/// at every count it was grown to.
///
/// ```
/// use serial_arm_dh::korayem;
/// use serial_arm_dh::workspace::{Convergence, WorkspaceSpec, sweep};
/// let spec = WorkspaceSpec {
///     samples: 1, coarsest_voxel_m: 0.1, levels: 2, torso: korayem::torso(), section_z_m: 0.0,
/// };
/// let mut ladder = Convergence::new(&korayem::arm(), &spec)?;
/// ladder.grow_to(500)?;
/// let grown = ladder.grow_to(2_000)?.clone(); // sweeps samples 500..2000 only
/// assert_eq!(grown, sweep(&korayem::arm(), &WorkspaceSpec { samples: 2_000, ..spec })?);
/// assert_eq!(ladder.rows().len(), 4); // two counts, two voxel sizes each
/// # Ok::<(), serial_arm_dh::ArmError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Convergence<const N: usize> {
    chain: SerialChain<N>,
    spec: WorkspaceSpec,
    workspace: Workspace,
    rows: Vec<ConvergenceRow>,
    counts: Vec<usize>,
}

impl<const N: usize> Convergence<N> {
    /// No samples yet. The spec's `samples` is ignored ([`Convergence::grow_to`] gives the counts).
    ///
    /// Errors: the spec's voxel ladder, section or torso invalid ([`WorkspaceSpec::validate`]).
    pub fn new(chain: &SerialChain<N>, spec: &WorkspaceSpec) -> Result<Self> {
        let spec = WorkspaceSpec { samples: 1, ..*spec };
        spec.validate()?;
        let workspace = empty_workspace(chain, &spec)?;
        Ok(Self { chain: chain.clone(), spec, workspace, rows: Vec::new(), counts: Vec::new() })
    }

    /// Sweeps on to `n` samples and records the rows at `n` (one per voxel size, largest first).
    ///
    /// Errors: `n` below the samples already swept (a sweep does not shrink) or above
    /// [`MAX_SAMPLES`]; more than [`MAX_COUNTS`] counts.
    pub fn grow_to(&mut self, n: usize) -> Result<&Workspace> {
        count("convergence sample count", n, self.workspace.samples.max(1), MAX_SAMPLES)?;
        count("convergence sample counts", self.counts.len() + 1, 1, MAX_COUNTS)?;
        let more = sweep_range(&self.chain, &self.spec, self.workspace.samples, n)?;
        self.workspace.merge(more);
        self.workspace.settle();
        self.counts.push(n);
        let w = &self.workspace;
        self.rows.extend(w.free.iter().zip(&w.with_torso).map(|(f, t)| ConvergenceRow {
            samples: n,
            voxel_m: f.size(),
            volume_free_m3: f.volume(),
            volume_torso_m3: t.volume(),
        }));
        Ok(&self.workspace)
    }

    /// Samples swept so far.
    pub fn samples(&self) -> usize {
        self.workspace.samples
    }

    /// The workspace of the samples swept so far.
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// The counts grown to so far, in order.
    pub fn counts(&self) -> &[usize] {
        &self.counts
    }

    /// The rows recorded so far, in the order of the counts grown to.
    pub fn rows(&self) -> &[ConvergenceRow] {
        &self.rows
    }

    /// The chain swept.
    pub fn chain(&self) -> &SerialChain<N> {
        &self.chain
    }

    /// The spec swept (its `samples` is 1: the counts are [`Convergence::grow_to`]'s).
    pub fn spec(&self) -> &WorkspaceSpec {
        &self.spec
    }
}

/// The volume at `counts` samples and every voxel size of the spec's ladder: a [`Convergence`]
/// grown through the counts (started afresh where a count is below the previous one).
///
/// Errors: no count or more than [`MAX_COUNTS`], a count of 0 or above [`MAX_SAMPLES`], an
/// invalid spec ([`WorkspaceSpec::validate`]).
pub fn convergence<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    counts: &[usize],
) -> Result<Vec<ConvergenceRow>> {
    count("convergence sample counts", counts.len(), 1, MAX_COUNTS)?;
    for &n in counts {
        WorkspaceSpec { samples: n, ..*spec }.validate()?;
    }
    let mut rows = Vec::new();
    let mut ladder = Convergence::new(chain, spec)?;
    for &n in counts {
        if n < ladder.samples() {
            rows.extend_from_slice(ladder.rows());
            ladder = Convergence::new(chain, spec)?;
        }
        ladder.grow_to(n)?;
    }
    rows.extend_from_slice(ladder.rows());
    Ok(rows)
}

/// The converged volume: at the largest sample count, the finest voxel size at which doubling
/// the samples changed the volume by under `rel_tol` (both without and with the torso).
/// Returns `(voxel_m, volume_free_m3, volume_torso_m3, change_free, change_torso)`, or `None`
/// when no size has converged.
pub fn converged_volume(rows: &[ConvergenceRow], rel_tol: f64) -> Option<(f64, f64, f64, f64, f64)> {
    let n_max = rows.iter().map(|r| r.samples).max()?;
    let n_half = rows.iter().map(|r| r.samples).filter(|&n| 2 * n == n_max).max()?;
    let at = |n: usize, h: f64| rows.iter().find(|r| r.samples == n && r.voxel_m == h);
    let mut best: Option<(f64, f64, f64, f64, f64)> = None;
    for r in rows.iter().filter(|r| r.samples == n_max) {
        let prev = at(n_half, r.voxel_m)?;
        let cf = (r.volume_free_m3 - prev.volume_free_m3).abs() / r.volume_free_m3;
        let ct = (r.volume_torso_m3 - prev.volume_torso_m3).abs() / r.volume_torso_m3;
        if cf < rel_tol && ct < rel_tol && best.is_none_or(|(h, ..)| r.voxel_m < h) {
            best = Some((r.voxel_m, r.volume_free_m3, r.volume_torso_m3, cf, ct));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::{sweep, test_chain_and_torso};

    fn spec() -> WorkspaceSpec {
        let (_, torso) = test_chain_and_torso();
        WorkspaceSpec { samples: 1, coarsest_voxel_m: 0.2, levels: 3, torso, section_z_m: 0.0 }
    }

    /// Grown in steps, the ladder is the sweep of the last count, bit for bit, and its rows are
    /// the volumes of the sweeps of each count.
    #[test]
    fn a_grown_sweep_is_the_sweep_of_its_count() {
        let (chain, _) = test_chain_and_torso();
        let mut ladder = Convergence::new(&chain, &spec()).unwrap();
        for n in [300, 1000, 1000, 5000] {
            let grown = ladder.grow_to(n).unwrap().clone();
            let direct = sweep(&chain, &WorkspaceSpec { samples: n, ..spec() }).unwrap();
            assert_eq!(grown, direct, "{n} samples");
            let rows = &ladder.rows()[ladder.rows().len() - 3..];
            for (r, g) in rows.iter().zip(&direct.free) {
                assert_eq!((r.samples, r.voxel_m, r.volume_free_m3), (n, g.size(), g.volume()));
            }
        }
        assert_eq!(ladder.rows().len(), 12);
    }

    #[test]
    fn a_sweep_does_not_shrink_and_counts_are_capped() {
        let (chain, _) = test_chain_and_torso();
        let mut ladder = Convergence::new(&chain, &spec()).unwrap();
        assert!(ladder.grow_to(0).is_err(), "no sweep of zero samples");
        ladder.grow_to(100).unwrap();
        let err = ladder.grow_to(99).unwrap_err().to_string();
        assert!(err.contains("99") && err.contains("100"), "{err}");
        for n in 1..MAX_COUNTS {
            ladder.grow_to(100 + n).unwrap();
        }
        assert!(ladder.grow_to(1000).unwrap_err().to_string().contains(&MAX_COUNTS.to_string()));
        assert_eq!(ladder.samples(), 100 + MAX_COUNTS - 1);
    }

    /// Descending counts start afresh: the rows are those of separate sweeps.
    #[test]
    fn convergence_restarts_below_the_previous_count() {
        let (chain, _) = test_chain_and_torso();
        let rows = convergence(&chain, &spec(), &[2000, 500]).unwrap();
        let alone = convergence(&chain, &spec(), &[500]).unwrap();
        assert_eq!(rows[3..], alone[..]);
        assert_eq!(rows[..3], convergence(&chain, &spec(), &[2000]).unwrap()[..]);
    }
}
