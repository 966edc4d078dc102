//! One pass over the workspace for one design: the numbers Figs. 6-8 plot for one φ_R0.
//!
//! For every pose of a [`WorkspaceGrid`]: the sensitivity norms (Eqs. 20-22) in both Jacobian
//! forms, the four leg lengths (Eqs. 12-13) and the nine leg distances (Eqs. 25-29). The sweep is
//! [`workspace_sweep::sweep::reduce`]: parallel, allocation-free per sample, and bit-identical for
//! any thread count.

use workspace_sweep::sweep::{Extremum, Stats, reduce};

use crate::design::Mechanism;
use crate::inverse::PlatformAngles;
use crate::jacobian::{CentralLeg, Conditioning};
use crate::sensitivity::SensitivityNorms;
use crate::workspace::{WorkspaceGrid, WorkspaceSamples};

/// Quantities per sample: 3 norms (fixed l0), 3 norms (total), l0..l3, 9 distances.
const K: usize = 19;

/// The extremes over the workspace of one design (the data of Figs. 6-8 at one φ_R0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceSurvey {
    /// Minimum over the workspace of δ_F, δ_A, δ_R (Eqs. 20-22) with l0 fixed, as printed (h/rad).
    pub min_norms: SensitivityNorms,
    /// The same with the total derivative through l0(φ) (h/rad).
    pub min_norms_total: SensitivityNorms,
    /// Minimum of l0, l1, l2, l3 over the workspace.
    pub leg_min: [f64; 4],
    /// Maximum of l0, l1, l2, l3 over the workspace.
    pub leg_max: [f64; 4],
    /// Minimum over the workspace of L_12, L_13, L_23, then L_i0 to the lower central part,
    /// then L_i0 to the upper central part (the order of [`crate::interference::LegDistances::to_array`]).
    pub min_distances: [f64; 9],
    /// Number of poses swept ([`WorkspaceSamples::len`]).
    pub samples: usize,
}

impl WorkspaceSurvey {
    /// The overlap o_i = 2 l_imin - l_imax of Eq. (23), for i = 0..3.
    pub fn overlap(&self) -> [f64; 4] {
        [0, 1, 2, 3].map(|i| 2.0 * self.leg_min[i] - self.leg_max[i])
    }
}

fn evaluate(m: &Mechanism, p: &PlatformAngles) -> [f64; K] {
    let legs = m.inverse_unchecked(p);
    let j = m.jacobian_of(p, &legs, CentralLeg::Fixed);
    let fixed = SensitivityNorms::of_unchecked(&j).to_array();
    let total = SensitivityNorms::of_unchecked(&m.add_central_term(j, p, &legs)).to_array();
    let d = m.leg_distances(&legs).to_array();
    let mut out = [0.0; K];
    out[..3].copy_from_slice(&fixed);
    out[3..6].copy_from_slice(&total);
    out[6..10].copy_from_slice(&legs.actuators());
    out[10..].copy_from_slice(&d);
    out
}

impl Mechanism {
    /// Sweeps the workspace grid (with the φ_R = 0 layer of [`WorkspaceSamples`] where the
    /// workspace holds φ_R = 0) and returns the extremes of Figs. 6-8.
    ///
    /// ```
    /// use parallel_shoulder::{design::Design, workspace::WorkspaceGrid};
    /// let m = Design::default().build()?;
    /// let s = m.survey(&WorkspaceGrid::new(5, 12, 5)?);
    /// assert!(s.min_norms.delta_r > 0.0); // φ_R0 = -π/3 keeps away from the singularity
    /// # Ok::<(), parallel_shoulder::ShoulderError>(())
    /// ```
    pub fn survey(&self, grid: &WorkspaceGrid) -> WorkspaceSurvey {
        let samples = WorkspaceSamples::new(self, grid);
        let stats: [Stats; K] =
            reduce(samples.len(), || [Stats::default(); K], |i| evaluate(self, &samples.sample_unchecked(i)));
        let min = |k: usize| stats[k].min;
        let norms = |k: usize| SensitivityNorms { delta_f: min(k), delta_a: min(k + 1), delta_r: min(k + 2) };
        WorkspaceSurvey {
            min_norms: norms(0),
            min_norms_total: norms(3),
            leg_min: [6, 7, 8, 9].map(min),
            leg_max: [6, 7, 8, 9].map(|k| stats[k].max),
            min_distances: core::array::from_fn(|k| min(10 + k)),
            samples: samples.len(),
        }
    }
}

/// The smallest singular value of J over the workspace and where it is: the number behind
/// "doesn't suffer from singularities ... inside the imposed workspace" (Sec. 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMargin {
    /// The smallest σ_min(J) over the samples (h/rad).
    pub sigma_min: f64,
    /// The pose where it is attained (the first such sample in sweep order).
    pub at: PlatformAngles,
    /// Number of poses swept.
    pub samples: usize,
}

/// What reading Eqs. (28)-(29) literally (each line parameter clamped on its own,
/// [`crate::interference::naive_clamped_distance`]) would do to Fig. 8, over one workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaiveClampSurvey {
    /// Minimum over the workspace of each of the nine distances, naive reading (the order of
    /// [`crate::interference::LegDistances::to_array`]).
    pub min_naive: [f64; 9],
    /// The same with the segment distance (Fig. 8 as plotted).
    pub min_exact: [f64; 9],
    /// Largest `naive - exact` over the workspace, per distance (never negative).
    pub max_error: [f64; 9],
}

impl Mechanism {
    /// The smallest σ_min(J) over the workspace samples of `grid` ([`WorkspaceSamples`]), in the
    /// chosen form of J, with its pose. Errors: no sample gave a singular value (cannot happen
    /// for a built mechanism; kept so that `Ok` is always finite).
    pub fn singularity_margin(
        &self,
        grid: &WorkspaceGrid,
        form: CentralLeg,
    ) -> crate::Result<SingularityMargin> {
        let samples = WorkspaceSamples::new(self, grid);
        let best: Extremum<PlatformAngles> = reduce(samples.len(), Extremum::min, |i| {
            let p = samples.sample_unchecked(i);
            let legs = self.inverse_unchecked(&p);
            let c = Conditioning::of(&self.jacobian_of(&p, &legs, form)).ok()?;
            Some((c.sigma_min, p))
        });
        match (best.value(), best.sample()) {
            (Some(sigma_min), Some(at)) if sigma_min.is_finite() => {
                Ok(SingularityMargin { sigma_min, at: *at, samples: samples.len() })
            }
            _ => Err(crate::ShoulderError::NoSingularValues { samples: samples.len() }),
        }
    }

    /// Fig. 8's nine minimum distances over the workspace samples of `grid`, by the segment
    /// distance and by the naive reading of Eqs. (28)-(29), with the largest difference.
    pub fn naive_clamp_survey(&self, grid: &WorkspaceGrid) -> NaiveClampSurvey {
        let samples = WorkspaceSamples::new(self, grid);
        let stats: [Stats; 27] = reduce(
            samples.len(),
            || [Stats::default(); 27],
            |i| {
                let legs = self.inverse_unchecked(&samples.sample_unchecked(i));
                let exact = self.leg_distances(&legs).to_array();
                let naive = self.naive_leg_distances(&legs).to_array();
                let mut out = [0.0; 27];
                for k in 0..9 {
                    (out[k], out[9 + k], out[18 + k]) = (naive[k], exact[k], naive[k] - exact[k]);
                }
                out
            },
        );
        NaiveClampSurvey {
            min_naive: core::array::from_fn(|k| stats[k].min),
            min_exact: core::array::from_fn(|k| stats[9 + k].min),
            max_error: core::array::from_fn(|k| stats[18 + k].max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::inverse::PlatformAngles;
    use kin_core::tol;

    #[test]
    fn central_leg_range_is_eqs_5_and_6() {
        let m = Design::default().build().unwrap();
        let s = m.survey(&WorkspaceGrid::new(4, 6, 3).unwrap());
        // The grid contains φ = 0 and φ = φ_max exactly, so l0 spans [l0min, l0max] (Sec. 5).
        assert!((s.leg_min[0] - m.l0_min()).abs() < tol::EXACT);
        assert!((s.leg_max[0] - m.l0_max()).abs() < tol::EXACT);
        assert!((s.overlap()[0] - (2.0 * m.l0_min() - m.l0_max())).abs() < tol::EXACT);
        assert_eq!(s.samples, 72);
    }

    #[test]
    fn euler_phi_r_makes_the_leg_ranges_differ() {
        // Sec. 5: "the minimum value l_imin and the maximum value l_imax are identical for all
        // legs". Leg 2 is leg 1 turned by 120° about z: l_2(R) = l_1(Rz(-120°) R Rz(120°)) exactly,
        // but that conjugation changes the Euler φ_R of a tilted pose, so the workspace (a box in
        // Euler φ_R) is not symmetric and the ranges differ.
        let m = Design::default().build().unwrap();
        let s = m.survey(&WorkspaceGrid::new(9, 24, 9).unwrap());
        let spread = |v: [f64; 4]| {
            v[1..].iter().fold(0.0f64, |a, &x| a.max(x)) - v[1..].iter().fold(f64::INFINITY, |a, &x| a.min(x))
        };
        assert!(spread(s.leg_min) > 5e-3, "{:?}", s.leg_min);
        let turn = kin_core::rotation::rot_z(2.0 * core::f64::consts::PI / 3.0);
        let p = PlatformAngles::new(0.3, -0.2, m.phi_r0());
        let r = p.rotation();
        let conj = turn.inverse() * r * turn;
        let l = m.outer_lengths(&r, m.central_length(p.inclination()).unwrap()).unwrap();
        let l_conj = m.outer_lengths(&conj, m.central_length(p.inclination()).unwrap()).unwrap();
        assert!((l[1] - l_conj[0]).abs() < tol::EXACT, "the symmetry holds pose by pose");
        let phi_r_conj = PlatformAngles::from_rotation(&conj).phi_r;
        assert!((kin_core::wrap_to_pi(phi_r_conj - p.phi_r)).abs() > 0.01, "but moves Euler φ_R");
    }

    #[test]
    fn bit_identical_for_any_thread_count() {
        let m = Design::default().build().unwrap();
        let g = WorkspaceGrid::new(7, 32, 40).unwrap(); // 8960 poses: three sweep chunks
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| m.survey(&g))
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(3));
    }

    #[test]
    fn survey_is_the_extreme_of_its_samples() {
        let m = Design::default().build().unwrap();
        let g = WorkspaceGrid::new(3, 5, 3).unwrap();
        let s = m.survey(&g);
        let mut min_dr = f64::INFINITY;
        let mut max_l2: f64 = 0.0;
        for i in 0..g.len() {
            let v = evaluate(&m, &g.sample(&m, i).unwrap());
            min_dr = min_dr.min(v[2]);
            max_l2 = max_l2.max(v[8]);
        }
        assert_eq!(s.min_norms.delta_r, min_dr);
        assert_eq!(s.leg_max[2], max_l2);
    }
}
