//! Algorithm 1, the dexterity space: which rotations of the shoulder keep all three actuators
//! inside their stroke, and (beyond the paper) which of them are also free of collisions.
//!
//! * [`dexterity`]: the Haar fraction of SO(3) in the dexterity space 𝒟, by Monte Carlo over
//!   [`kin_core::so3::random_rotation`] with its binomial standard error, and the largest tilt of
//!   the arm axis (e's z axis) off the shoulder's z axis, in one deterministic parallel pass of
//!   [`workspace_sweep::sweep::reduce`]; with [`DexterityParams::bodies`] it also measures the
//!   clearance of every in-stroke sample and reports the collision-free share.
//! * [`planar_range`]: the range of arm directions covered in one plane through z (the paper's
//!   "≈150° of cover space along a single plane").
//! * [`section`]: the boundary of 𝒟 in a plane of swing directions at a fixed twist (Fig. 3).

use core::f64::consts::PI;

use nalgebra::{Rotation3, Unit, Vector3};
use rayon::prelude::*;

use kin_core::rotation::rot_z;
use kin_core::so3::random_rotation;
use workspace_sweep::sweep::{Coverage, Extremum, Reduce, reduce};

use kin_core::input;

use crate::bodies::ShoulderBodies;
use crate::error::Result;
use crate::revolute::MAX_ANGLE_RAD;
use crate::shoulder::Shoulder;

/// The tilt (rad, in [0, π]) of the arm axis `R e_z` off the shoulder's z axis.
///
/// Errors: `r` not a rotation (finite, orthonormal to 1e-9).
pub fn tilt(r: &Rotation3<f64>) -> Result<f64> {
    crate::error::check_rotation("rotation matrix entries", r)?;
    Ok(tilt_unchecked(r))
}

/// [`tilt`] unchecked, for sweeps over generated rotations.
#[inline]
pub(crate) fn tilt_unchecked(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    m[(0, 2)].hypot(m[(1, 2)]).atan2(m[(2, 2)])
}

/// The swing-twist rotation: the arm axis turned by `tilt` (rad) towards azimuth `azimuth` (rad)
/// in the shoulder's xy plane, after a twist `twist` (rad) about the arm's own axis:
/// `Rot(n, tilt) Rz(twist)` with `n = (-sin az, cos az, 0)`.
///
/// Errors: an angle not finite or beyond ±1e6 rad.
pub fn swing_twist(azimuth: f64, tilt: f64, twist: f64) -> Result<Rotation3<f64>> {
    for (name, v) in [("azimuth (rad)", azimuth), ("tilt (rad)", tilt), ("twist (rad)", twist)] {
        input::in_range(name, v, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
    }
    Ok(swing_twist_unchecked(azimuth, tilt, twist))
}

/// [`swing_twist`] unchecked.
#[inline]
pub(crate) fn swing_twist_unchecked(azimuth: f64, tilt: f64, twist: f64) -> Rotation3<f64> {
    let (s, c) = azimuth.sin_cos();
    let n = Unit::new_unchecked(Vector3::new(-s, c, 0.0));
    Rotation3::from_axis_angle(&n, tilt) * rot_z(twist)
}

/// Settings of the dexterity search.
///
/// The default is the figure's: 10^6 rotations of seed 2017, strokes only (Algorithm 1 as
/// printed).
#[derive(Debug, Clone, Copy)]
pub struct DexterityParams<'a> {
    /// Number of random rotations.
    pub samples: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Bodies to check for collisions (None: Algorithm 1 as printed, strokes only).
    pub bodies: Option<&'a ShoulderBodies>,
    /// Required clearances (mm) at which the collision-free share is reported.
    pub clearances_mm: &'a [f64],
}

impl Default for DexterityParams<'_> {
    fn default() -> Self {
        Self { samples: 1_000_000, seed: 2017, bodies: None, clearances_mm: &[] }
    }
}

/// Most rotations a single search draws.
pub const MAX_SAMPLES: usize = 100_000_000;

/// Largest magnitude of a required clearance (mm).
pub const MAX_CLEARANCE_MM: f64 = 1e6;

/// The collision-free part of 𝒟 at one required clearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionFree {
    /// The required clearance (mm).
    pub clearance_mm: f64,
    /// Haar fraction of SO(3) in stroke and with at least this clearance.
    pub fraction: f64,
    /// Its standard error.
    pub standard_error: f64,
    /// Largest arm tilt (rad) among those samples (0 if none).
    pub max_tilt: f64,
}

/// What Algorithm 1 found.
#[derive(Debug, Clone, PartialEq)]
pub struct DexterityReport {
    /// Samples drawn.
    pub samples: usize,
    /// Haar fraction of SO(3) inside 𝒟 (all lengths in stroke).
    pub fraction: f64,
    /// Binomial standard error of `fraction`.
    pub standard_error: f64,
    /// The largest tilt (rad) of the arm axis inside 𝒟 (a lower bound of the true supremum).
    pub max_tilt: f64,
    /// A rotation attaining it.
    pub max_tilt_rotation: Option<Rotation3<f64>>,
    /// The collision-free share at each requested clearance (empty without bodies).
    pub collision_free: Vec<CollisionFree>,
}

/// Per-sample result: in stroke, tilt, clearance (NaN when not computed).
#[derive(Debug, Clone, Copy)]
struct Sample {
    inside: bool,
    tilt: f64,
    clearance: f64,
    rotation: Rotation3<f64>,
}

/// The accumulator: stroke coverage and tilt, plus per-clearance coverage and tilt for the
/// first `active` thresholds (none without bodies: the sweep then pays for nothing it does not
/// report).
struct Acc<const K: usize> {
    active: usize,
    coverage: Coverage,
    tilt: Extremum<Rotation3<f64>>,
    thresholds: [f64; K],
    free: [Coverage; K],
    free_tilt: [f64; K],
}

impl<const K: usize> Reduce<Sample> for Acc<K> {
    fn add(&mut self, index: usize, s: &Sample) {
        self.coverage.add_sample(s.inside, 1.0);
        if s.inside {
            self.tilt.offer_with(s.tilt, index, || s.rotation);
        }
        for k in 0..self.active {
            let ok = s.inside && s.clearance >= self.thresholds[k];
            self.free[k].add_sample(ok, 1.0);
            if ok {
                self.free_tilt[k] = self.free_tilt[k].max(s.tilt);
            }
        }
    }
    fn merge(&mut self, later: Self) {
        Reduce::<(bool, f64)>::merge(&mut self.coverage, later.coverage);
        self.tilt.merge_from(later.tilt);
        for k in 0..self.active {
            Reduce::<(bool, f64)>::merge(&mut self.free[k], later.free[k]);
            self.free_tilt[k] = self.free_tilt[k].max(later.free_tilt[k]);
        }
    }
}

/// Most clearance thresholds a single search reports.
pub const MAX_CLEARANCES: usize = 8;

/// Algorithm 1 over `params.samples` Haar-random rotations (deterministic for a seed, whatever
/// the thread count).
///
/// ```
/// use actuated_arm::{design::Design, shoulder::Shoulder, dexterity::{dexterity, DexterityParams}};
/// let s = Shoulder::new(&Design::default().shoulder).unwrap();
/// let rep = dexterity(&s, &DexterityParams { samples: 20_000, seed: 1, bodies: None, clearances_mm: &[] })?;
/// assert!(rep.fraction > 0.2 && rep.fraction < 0.35); // about 26% of SO(3)
/// # Ok::<(), actuated_arm::ArmError>(())
/// ```
///
/// Errors: `samples` outside `[1, MAX_SAMPLES]`, more than [`MAX_CLEARANCES`] clearances, a
/// clearance not finite or beyond [`MAX_CLEARANCE_MM`].
pub fn dexterity(shoulder: &Shoulder, params: &DexterityParams) -> Result<DexterityReport> {
    input::count("dexterity samples", params.samples, 1, MAX_SAMPLES)?;
    let k = input::count("clearances", params.clearances_mm.len(), 0, MAX_CLEARANCES)?;
    input::bounded_all("required clearance (mm)", params.clearances_mm, MAX_CLEARANCE_MM)?;
    let mut thresholds = [f64::INFINITY; MAX_CLEARANCES];
    thresholds[..k].copy_from_slice(&params.clearances_mm[..k]);
    let bodies = params.bodies;
    let active = if bodies.is_some() { k } else { 0 };
    let make = || Acc::<MAX_CLEARANCES> {
        active,
        coverage: Coverage::default(),
        tilt: Extremum::max(),
        thresholds,
        free: [Coverage::default(); MAX_CLEARANCES],
        free_tilt: [0.0; MAX_CLEARANCES],
    };
    let seed = params.seed;
    let acc = reduce(params.samples, make, |i| {
        let rotation = random_rotation(seed, i as u64).to_rotation_matrix();
        let inside = shoulder.in_stroke(&rotation);
        let clearance = match (inside, bodies) {
            (true, Some(b)) => b.clearance_unchecked(&rotation).clearance_mm,
            _ => f64::NAN,
        };
        // The tilt is read only for samples inside 𝒟 (about a quarter): its atan2 and hypot
        // were a quarter of the sweep's instructions.
        let tilt = if inside { tilt_unchecked(&rotation) } else { 0.0 };
        Sample { inside, tilt, clearance, rotation }
    });
    let collision_free = if bodies.is_some() {
        (0..k)
            .map(|j| CollisionFree {
                clearance_mm: thresholds[j],
                fraction: acc.free[j].fraction(),
                standard_error: acc.free[j].standard_error(),
                max_tilt: acc.free_tilt[j],
            })
            .collect()
    } else {
        Vec::new()
    };
    Ok(DexterityReport {
        samples: params.samples,
        fraction: acc.coverage.fraction(),
        standard_error: acc.coverage.standard_error(),
        max_tilt: acc.tilt.value().unwrap_or(0.0),
        max_tilt_rotation: acc.tilt.sample().copied(),
        collision_free,
    })
}

/// Resolution of the planar and section scans.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanResolution {
    /// Tilt steps over (-π, π] (planar range) or over [0, π] (sections).
    pub tilt_steps: usize,
    /// Twist values tried per direction, over [-π, π).
    pub twist_steps: usize,
}

/// Largest tilt and twist step counts of a scan (a section costs up to `azimuths × tilt_steps ×
/// twist_steps` reachability tests).
pub const MAX_SCAN_STEPS: usize = 4096;

/// Most azimuths of one [`section`] call.
pub const MAX_AZIMUTHS: usize = 4096;

impl ScanResolution {
    /// Checks the counts: each in `[1, MAX_SCAN_STEPS]`, and their product at most 2^20.
    pub fn check(&self) -> Result<()> {
        input::count("tilt steps", self.tilt_steps, 1, MAX_SCAN_STEPS)?;
        input::count("twist steps", self.twist_steps, 1, MAX_SCAN_STEPS)?;
        input::count("tilt steps x twist steps", self.tilt_steps * self.twist_steps, 1, 1 << 20)?;
        Ok(())
    }
}

/// The arm directions covered in one plane through the shoulder's z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarRange {
    /// The plane's azimuth (rad): it holds z and `(cos az, sin az, 0)`.
    pub azimuth: f64,
    /// Total signed-tilt measure (rad) reachable with some twist.
    pub any_twist: f64,
    /// The contiguous signed-tilt interval around 0 reachable with some twist (rad).
    pub any_twist_interval: [f64; 2],
    /// Total measure reachable without twist (pure swing).
    pub no_twist: f64,
    /// The contiguous interval around 0 reachable without twist.
    pub no_twist_interval: [f64; 2],
}

/// A predicate on rotations: in 𝒟, optionally collision-free with a clearance.
#[derive(Debug, Clone, Copy)]
pub struct Reachable<'a> {
    /// The shoulder (strokes).
    pub shoulder: &'a Shoulder,
    /// Bodies and required clearance (mm), if collisions count.
    pub bodies: Option<(&'a ShoulderBodies, f64)>,
}

impl Reachable<'_> {
    /// Whether `r` is in stroke (and, when bodies are given, its clearance at least the required
    /// one, decided by a threshold query that gives the answer of the exact clearance without
    /// computing it).
    #[inline]
    pub fn contains(&self, r: &Rotation3<f64>) -> bool {
        self.shoulder.in_stroke(r) && self.bodies.is_none_or(|(b, c)| b.clears(r, [c]) == [true])
    }

    fn any_twist(&self, azimuth: f64, tilt: f64, twist_steps: usize) -> bool {
        self.reaching_twist(azimuth, tilt, twist_steps, 0).is_some()
    }

    /// The index `k` of a twist `-π + 2π k / twist_steps` that reaches (azimuth, tilt), trying
    /// `first` first and then the others in turn; `None` if none does. Whether some twist
    /// reaches a direction does not depend on the order, so a march along a ray that starts
    /// each tilt from the twist that reached the previous one gives the same answers for about
    /// one evaluation per tilt instead of up to `twist_steps`.
    fn reaching_twist(&self, azimuth: f64, tilt: f64, twist_steps: usize, first: usize) -> Option<usize> {
        (first..twist_steps).chain(0..first.min(twist_steps)).find(|&k| {
            let tw = -PI + 2.0 * PI * k as f64 / twist_steps as f64;
            self.contains(&swing_twist_unchecked(azimuth, tilt, tw))
        })
    }
}

/// Measure (rad) of the true flags and the contiguous run through index `zero`.
fn runs(flags: &[bool], tilts: &[f64], step: f64, zero: usize) -> (f64, [f64; 2]) {
    let total = flags.iter().filter(|&&f| f).count() as f64 * step;
    if !flags.get(zero).copied().unwrap_or(false) {
        return (total, [0.0, 0.0]);
    }
    let mut lo = zero;
    while lo > 0 && flags[lo - 1] {
        lo -= 1;
    }
    let mut hi = zero;
    while hi + 1 < flags.len() && flags[hi + 1] {
        hi += 1;
    }
    (total, [tilts[lo], tilts[hi]])
}

/// The range covered in the plane at `azimuth` (rad), on a grid of signed tilts.
///
/// Errors: a non-finite azimuth, or a resolution outside [`ScanResolution::check`]'s counts.
pub fn planar_range(reach: &Reachable, azimuth: f64, res: ScanResolution) -> Result<PlanarRange> {
    input::in_range("azimuth (rad)", azimuth, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
    res.check()?;
    let n = res.tilt_steps.max(2);
    let step = 2.0 * PI / n as f64;
    let tilts: Vec<f64> = (0..n).map(|i| -PI + step * (i as f64 + 0.5)).collect();
    let flags: Vec<(bool, bool)> = tilts
        .par_iter()
        .map(|&t| {
            (
                reach.any_twist(azimuth, t, res.twist_steps.max(1)),
                reach.contains(&swing_twist_unchecked(azimuth, t, 0.0)),
            )
        })
        .collect();
    let zero = n / 2;
    let (any, any_iv) = runs(&flags.iter().map(|f| f.0).collect::<Vec<_>>(), &tilts, step, zero);
    let (none, none_iv) = runs(&flags.iter().map(|f| f.1).collect::<Vec<_>>(), &tilts, step, zero);
    Ok(PlanarRange {
        azimuth,
        any_twist: any,
        any_twist_interval: any_iv,
        no_twist: none,
        no_twist_interval: none_iv,
    })
}

/// One ray of a section: the largest tilt reached continuously from the axis at a fixed azimuth
/// (and fixed or free twist).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionRay {
    /// Azimuth (rad).
    pub azimuth: f64,
    /// Tilt (rad) where the ray first leaves the set (refined by bisection for a fixed twist, to
    /// the scan step for a free twist); 0 if the axis itself is outside.
    pub boundary_tilt: f64,
}

/// The boundary of the set along rays of constant azimuth (Fig. 3's sections): march out from
/// the axis in `res.tilt_steps` steps over [0, π] and stop at the first exit. With
/// `twist = Some(τ)` the arm is twisted by τ and the exit is bisected; with `None` a direction
/// counts as reached when some twist of `res.twist_steps` reaches it.
pub fn section(
    reach: &Reachable,
    twist: Option<f64>,
    azimuths: &[f64],
    res: ScanResolution,
) -> Result<Vec<SectionRay>> {
    res.check()?;
    input::count("azimuths", azimuths.len(), 0, MAX_AZIMUTHS)?;
    input::bounded_all("azimuths (rad)", azimuths, MAX_ANGLE_RAD)?;
    if let Some(tw) = twist {
        input::in_range("twist (rad)", tw, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
    }
    let n = res.tilt_steps.max(2);
    let step = PI / n as f64;
    Ok(azimuths
        .par_iter()
        .map(|&az| {
            // The twist that reached the last tilt is tried first at the next (see
            // `reaching_twist`: the same answers, far fewer evaluations).
            let mut warm = 0;
            let mut inside = |t: f64| match twist {
                Some(tw) => reach.contains(&swing_twist_unchecked(az, t, tw)),
                None => match reach.reaching_twist(az, t, res.twist_steps.max(1), warm) {
                    Some(k) => {
                        warm = k;
                        true
                    }
                    None => false,
                },
            };
            if !inside(0.0) {
                return SectionRay { azimuth: az, boundary_tilt: 0.0 };
            }
            let mut last = 0.0;
            for i in 1..=n {
                let t = step * i as f64;
                if !inside(t) {
                    let (mut lo, mut hi) = (last, t);
                    if twist.is_some() {
                        for _ in 0..40 {
                            let mid = 0.5 * (lo + hi);
                            if inside(mid) { lo = mid } else { hi = mid }
                        }
                    }
                    return SectionRay { azimuth: az, boundary_tilt: lo };
                }
                last = t;
            }
            SectionRay { azimuth: az, boundary_tilt: PI }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use kin_core::so3::So3Grid;

    fn shoulder() -> Shoulder {
        Shoulder::new(&Design::default().shoulder).unwrap()
    }

    #[test]
    fn tilt_and_swing_twist_agree() {
        for &(az, t, tw) in &[(0.3, 0.7, -1.0), (2.0, 2.5, 0.4), (-1.0, 0.0, 3.0)] {
            let r = swing_twist_unchecked(az, t, tw);
            assert!((tilt_unchecked(&r) - t).abs() < 1e-12);
            let a = r * Vector3::z();
            if t > 0.0 {
                assert!((a.y.atan2(a.x) - az).abs() < 1e-12);
            }
        }
    }

    /// The Monte Carlo fraction agrees with the equal-measure grid estimate within 4 standard
    /// errors plus the grid's boundary error (about 1%).
    #[test]
    fn monte_carlo_agrees_with_the_haar_grid() {
        let s = shoulder();
        let rep =
            dexterity(&s, &DexterityParams { samples: 100_000, seed: 3, bodies: None, clearances_mm: &[] })
                .unwrap();
        let g = So3Grid::with_about(100_000).unwrap();
        let inside: f64 =
            (0..g.len()).map(|i| g.sample(i)).filter(|w| s.in_stroke(&w.rotation)).map(|w| w.weight).sum();
        assert!(
            (rep.fraction - inside).abs() < 4.0 * rep.standard_error + 0.01,
            "{} vs {inside}",
            rep.fraction
        );
    }

    /// The result does not depend on the thread count (fixed chunking).
    #[test]
    fn dexterity_is_deterministic() {
        let s = shoulder();
        let p = DexterityParams { samples: 30_000, seed: 9, bodies: None, clearances_mm: &[] };
        let a = dexterity(&s, &p).unwrap();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let b = pool.install(|| dexterity(&s, &p)).unwrap();
        assert_eq!(a, b);
    }
}
