//! The workspace: which platform orientations the figures sweep. **Our reading**, not the
//! paper's words (the paper says only "all orientations inside the workspace").
//!
//! Default: the inclination of Eq. (14) at most φ_max (Tb. 4), and the shoulder rotation
//! φ_R - φ_R0 inside the range of s_R in Tb. 3, [-π/10, π/30]. Both limits are configurable
//! through [`WorkspaceLimits`] in the design file. The constraint φ <= φ_max alone bounds φ_F and
//! φ_A (each |φ_F|, |φ_A| <= φ) since cos φ = cos φ_F cos φ_A.
//!
//! [`WorkspaceGrid`] samples it in (inclination, azimuth of the platform normal, rotation),
//! including both ends of every range, so extrema on the boundary are sampled exactly.

use core::f64::consts::{FRAC_PI_2, TAU};
use kin_core::input::{count, in_range};

pub use crate::design::WorkspaceLimits;

use crate::design::Mechanism;
use crate::error::Result;
use crate::inverse::PlatformAngles;

/// The inclination (rad) and azimuth (rad) of the platform normal to Eq. (11)'s (φ_F, φ_A):
/// the normal `(s_A, -s_F c_A, c_F c_A)` is `(sin φ cos ψ, sin φ sin ψ, cos φ)`.
///
/// Errors: `inclination` outside [0, π/2] (Euler φ_F of Eq. 11 covers the upper hemisphere of
/// normals), `azimuth` outside [-2π, 2π] or `phi_r` outside [-4π, 4π] (rad), or not finite.
pub fn tilt_to_angles(inclination: f64, azimuth: f64, phi_r: f64) -> Result<PlatformAngles> {
    in_range("inclination (rad)", inclination, 0.0, FRAC_PI_2)?;
    in_range("azimuth (rad)", azimuth, -TAU, TAU)?;
    in_range("phi_R (rad)", phi_r, -2.0 * TAU, 2.0 * TAU)?;
    Ok(tilt_to_angles_unchecked(inclination, azimuth, phi_r))
}

/// [`tilt_to_angles`] for checked input.
#[inline]
pub(crate) fn tilt_to_angles_unchecked(inclination: f64, azimuth: f64, phi_r: f64) -> PlatformAngles {
    let (si, ci) = kin_core::trig::sin_cos(inclination);
    let (sz, cz) = kin_core::trig::sin_cos(azimuth);
    PlatformAngles::new((-si * sz).atan2(ci), (si * cz).clamp(-1.0, 1.0).asin(), phi_r)
}

impl Mechanism {
    /// The largest inclination of the workspace (rad).
    #[inline]
    pub fn workspace_inclination_max(&self) -> f64 {
        self.design().workspace.inclination_max_rad.unwrap_or(self.phi_max())
    }

    /// The range of φ_R (rad) of the workspace: φ_R0 plus the rotation limits.
    #[inline]
    pub fn workspace_rotation_range(&self) -> (f64, f64) {
        let w = &self.design().workspace;
        (self.phi_r0() + w.rotation_min_rad, self.phi_r0() + w.rotation_max_rad)
    }

    /// Whether a pose lies in the workspace, with a tolerance `slack` (rad) on each limit
    /// (φ_R is compared modulo 2π).
    pub fn in_workspace(&self, angles: &PlatformAngles, slack: f64) -> bool {
        if angles.inclination() > self.workspace_inclination_max() + slack {
            return false;
        }
        let (lo, hi) = self.workspace_rotation_range();
        let mid = 0.5 * (lo + hi);
        let off = kin_core::wrap_to_pi(angles.phi_r - mid);
        off.abs() <= 0.5 * (hi - lo) + slack
    }
}

/// Pose `index` of the seeded random stream `seed` over the workspace: uniform in the disk of
/// normals (inclination = limit · sqrt(u), so equal areas of the tilt disk are equally likely),
/// uniform azimuth, uniform φ_R over its range. Reproducible and independent per index, so a
/// parallel sweep sees the same poses for any thread count.
pub fn random_pose(m: &Mechanism, seed: u64, index: u64) -> PlatformAngles {
    let mut g = kin_core::so3::SplitMix64::for_index(seed, index);
    let inclination = m.workspace_inclination_max() * g.next_f64().sqrt();
    let azimuth = TAU * g.next_f64();
    let (lo, hi) = m.workspace_rotation_range();
    tilt_to_angles_unchecked(inclination, azimuth, lo + (hi - lo) * g.next_f64())
}

/// The largest [`WorkspaceGrid`]: 2^22 poses (41 times the full grid of Figs. 6-8), a survey of
/// about a second.
pub const MAX_GRID_SAMPLES: usize = 1 << 22;

/// A grid over the workspace: `n_inclination` values of φ from 0 to the limit (both included),
/// `n_azimuth` azimuths of the normal in [0, 2π) and `n_rotation` values of φ_R over its range
/// (both ends included). Sample order: rotation fastest, then azimuth, then inclination.
///
/// Fields are private: a grid exists only through [`WorkspaceGrid::new`], so its counts are
/// valid and its size is capped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WorkspaceGrid {
    n_inclination: usize,
    n_azimuth: usize,
    n_rotation: usize,
}

impl WorkspaceGrid {
    /// A grid; `n_inclination` and `n_rotation` must be at least 2 (both ends of the range),
    /// `n_azimuth` at least 1, and the product at most [`MAX_GRID_SAMPLES`].
    ///
    /// ```
    /// use parallel_shoulder::workspace::WorkspaceGrid;
    /// assert_eq!(WorkspaceGrid::new(5, 16, 9)?.len(), 720);
    /// assert!(WorkspaceGrid::new(5, 0, 9).is_err());
    /// # Ok::<(), parallel_shoulder::ShoulderError>(())
    /// ```
    pub fn new(n_inclination: usize, n_azimuth: usize, n_rotation: usize) -> Result<Self> {
        let max = MAX_GRID_SAMPLES;
        count("grid inclinations", n_inclination, 2, max)?;
        count("grid azimuths", n_azimuth, 1, max)?;
        count("grid rotations", n_rotation, 2, max)?;
        let total = n_inclination.checked_mul(n_azimuth).and_then(|n| n.checked_mul(n_rotation));
        count("grid samples", total.unwrap_or(usize::MAX), 4, max)?;
        Ok(Self { n_inclination, n_azimuth, n_rotation })
    }

    /// A grid from counts the caller knows to be valid (the figures' fixed grids).
    pub(crate) const fn from_valid_counts(n_inclination: usize, n_azimuth: usize, n_rotation: usize) -> Self {
        Self { n_inclination, n_azimuth, n_rotation }
    }

    /// Inclination values (>= 2).
    #[inline]
    pub fn n_inclination(&self) -> usize {
        self.n_inclination
    }

    /// Azimuth values (>= 1).
    #[inline]
    pub fn n_azimuth(&self) -> usize {
        self.n_azimuth
    }

    /// Rotation values (>= 2).
    #[inline]
    pub fn n_rotation(&self) -> usize {
        self.n_rotation
    }

    /// Number of samples (at most [`MAX_GRID_SAMPLES`]).
    #[inline]
    pub fn len(&self) -> usize {
        self.n_inclination * self.n_azimuth * self.n_rotation
    }

    /// Never true: a grid has at least four samples.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample `index` of the workspace of `m`. Errors: `index >= len()`.
    pub fn sample(&self, m: &Mechanism, index: usize) -> Result<PlatformAngles> {
        count("grid sample index", index, 0, self.len() - 1)?;
        Ok(self.sample_unchecked(m, index))
    }

    /// [`WorkspaceGrid::sample`] for an index known to be below `len()` (the sweeps).
    #[inline]
    pub(crate) fn sample_unchecked(&self, m: &Mechanism, index: usize) -> PlatformAngles {
        let k = index % self.n_rotation;
        let j = (index / self.n_rotation) % self.n_azimuth;
        let i = index / (self.n_rotation * self.n_azimuth);
        let (lo, hi) = m.workspace_rotation_range();
        tilt_to_angles_unchecked(
            self.inclination_value(m, i),
            self.azimuth_value(j),
            self.rotation_value(lo, hi, k),
        )
    }

    /// Inclination value `i` (rad).
    #[inline]
    fn inclination_value(&self, m: &Mechanism, i: usize) -> f64 {
        m.workspace_inclination_max() * i as f64 / (self.n_inclination - 1) as f64
    }

    /// Azimuth value `j` (rad).
    #[inline]
    fn azimuth_value(&self, j: usize) -> f64 {
        TAU * j as f64 / self.n_azimuth as f64
    }

    /// Rotation value `k` (rad) of the range `[lo, hi]`.
    #[inline]
    fn rotation_value(&self, lo: f64, hi: f64, k: usize) -> f64 {
        lo + (hi - lo) * k as f64 / (self.n_rotation - 1) as f64
    }
}

/// The poses one survey sweeps for one mechanism: every pose of a [`WorkspaceGrid`], plus, when
/// the workspace's φ_R range contains 0 and no grid value is exactly 0, a layer of the grid's
/// (inclination, azimuth) pairs at φ_R = 0, so that the singular pose φ_F = φ_A = φ_R = 0 of
/// Sec. 4 is sampled wherever the workspace holds it.
#[derive(Debug, Clone)]
pub struct WorkspaceSamples<'a> {
    grid: WorkspaceGrid,
    m: &'a Mechanism,
    zero_layer: bool,
    /// `(φ_F, φ_A)` of every (inclination, azimuth) pair, in grid order: the tilt map's atan2 and
    /// asin once per pair rather than once per pose (the same numbers, so the same poses).
    tilts: Vec<(f64, f64)>,
}

impl<'a> WorkspaceSamples<'a> {
    /// The samples of `grid` over the workspace of `m`.
    pub fn new(m: &'a Mechanism, grid: &WorkspaceGrid) -> Self {
        let (lo, hi) = m.workspace_rotation_range();
        let on_grid = (0..grid.n_rotation).any(|k| grid.rotation_value(lo, hi, k) == 0.0);
        let tilts = (0..grid.n_inclination * grid.n_azimuth)
            .map(|t| {
                let (i, j) = (t / grid.n_azimuth, t % grid.n_azimuth);
                let p = tilt_to_angles_unchecked(grid.inclination_value(m, i), grid.azimuth_value(j), 0.0);
                (p.phi_f, p.phi_a)
            })
            .collect();
        Self { grid: *grid, m, zero_layer: lo <= 0.0 && 0.0 <= hi && !on_grid, tilts }
    }

    /// Whether the extra φ_R = 0 layer is swept.
    #[inline]
    pub fn has_zero_layer(&self) -> bool {
        self.zero_layer
    }

    /// Number of poses (at most `grid.len()` plus one layer).
    #[inline]
    pub fn len(&self) -> usize {
        let layer = if self.zero_layer { self.grid.n_inclination * self.grid.n_azimuth } else { 0 };
        self.grid.len() + layer
    }

    /// Never true: a grid has at least four samples.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pose `index` (below `len()`): the grid's ([`WorkspaceGrid::sample`]), then the φ_R = 0
    /// layer in grid order.
    #[inline]
    pub(crate) fn sample_unchecked(&self, index: usize) -> PlatformAngles {
        let g = &self.grid;
        let (tilt, phi_r) = if index < g.len() {
            let (lo, hi) = self.m.workspace_rotation_range();
            (index / g.n_rotation, g.rotation_value(lo, hi, index % g.n_rotation))
        } else {
            (index - g.len(), 0.0)
        };
        let (phi_f, phi_a) = self.tilts[tilt];
        PlatformAngles::new(phi_f, phi_a, phi_r)
    }

    /// Pose `index` of the samples. Errors: `index >= len()`.
    pub fn sample(&self, index: usize) -> Result<PlatformAngles> {
        count("workspace sample index", index, 0, self.len() - 1)?;
        Ok(self.sample_unchecked(index))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use approx::assert_relative_eq;
    use kin_core::tol;

    #[test]
    fn tilt_parametrisation_gives_the_inclination() {
        for &(inc, az) in &[(0.3, 0.0), (0.5, 1.0), (0.1, -2.5), (0.0, 1.3)] {
            let p = tilt_to_angles(inc, az, 0.4).unwrap();
            assert_relative_eq!(p.inclination(), inc, epsilon = tol::EXACT);
            let n = p.rotation() * nalgebra::Vector3::z();
            if inc > 0.0 {
                assert_relative_eq!(n.y.atan2(n.x), az, epsilon = tol::EXACT);
            }
        }
    }

    #[test]
    fn grid_samples_lie_in_the_workspace_and_reach_its_limits() {
        let m = Design::default().build().unwrap();
        let g = WorkspaceGrid::new(5, 8, 4).unwrap();
        let mut max_inc: f64 = 0.0;
        for i in 0..g.len() {
            let p = g.sample(&m, i).unwrap();
            assert!(m.in_workspace(&p, 1e-12), "{p:?}");
            max_inc = max_inc.max(p.inclination());
        }
        assert_relative_eq!(max_inc, m.phi_max(), epsilon = tol::EXACT);
        let (lo, hi) = m.workspace_rotation_range();
        assert_relative_eq!(g.sample(&m, 0).unwrap().phi_r, lo);
        assert!(g.sample(&m, g.len()).is_err());
        assert_relative_eq!(g.sample(&m, 3).unwrap().phi_r, hi, epsilon = tol::EXACT);
        assert!(!m.in_workspace(&PlatformAngles::new(0.0, 0.0, m.phi_r0() + 0.2), 0.0));
        assert!(!m.in_workspace(&PlatformAngles::new(0.6, 0.0, m.phi_r0()), 0.0));
        assert!(WorkspaceGrid::new(1, 8, 4).is_err());
    }

    /// The tilt table changes no pose: the samples are the grid's, bit for bit, then the φ_R = 0
    /// layer of the grid's tilts.
    #[test]
    fn samples_are_the_grid_poses_then_the_zero_layer() {
        let m = Design::default().with_phi_r0(0.05).build().unwrap();
        let g = WorkspaceGrid::new(4, 7, 6).unwrap();
        let s = WorkspaceSamples::new(&m, &g);
        assert!(s.has_zero_layer() && s.len() == g.len() + 28);
        for i in 0..g.len() {
            assert_eq!(s.sample(i).unwrap(), g.sample(&m, i).unwrap(), "pose {i}");
        }
        for t in 0..28 {
            let on_grid = g.sample(&m, t * g.n_rotation()).unwrap();
            let layer = s.sample(g.len() + t).unwrap();
            assert_eq!((layer.phi_f, layer.phi_a, layer.phi_r), (on_grid.phi_f, on_grid.phi_a, 0.0));
        }
        assert!(s.sample(s.len()).is_err());
    }

    #[test]
    fn random_poses_are_reproducible_and_inside() {
        let m = Design::default().build().unwrap();
        for i in 0..100 {
            let p = random_pose(&m, 3, i);
            assert_eq!(p, random_pose(&m, 3, i));
            assert!(m.in_workspace(&p, 1e-12));
        }
    }

    #[test]
    fn workspace_limits_are_validated() {
        let d = Design::default();
        let w = WorkspaceLimits { rotation_min_rad: 0.1, rotation_max_rad: 0.0, ..Default::default() };
        assert!(matches!(
            Design { workspace: w, ..d }.build(),
            Err(crate::ShoulderError::EmptyRotationRange { .. })
        ));
        let w = WorkspaceLimits { inclination_max_rad: Some(1.0), ..Default::default() };
        assert!(Design { workspace: w, ..d }.build().is_err());
        let w = WorkspaceLimits { inclination_max_rad: Some(0.3), ..Default::default() };
        assert_relative_eq!(Design { workspace: w, ..d }.build().unwrap().workspace_inclination_max(), 0.3);
    }
}
