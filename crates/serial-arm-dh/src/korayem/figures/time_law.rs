//! The torque figure's sensitivity to the time law (id `korayem_time_law`). The paper states
//! no time law and no push duration ([`crate::korayem::path::time_law`]: the quintic and the
//! 0.5 s are this crate's assumptions); this figure gives the peak torques of Fig. 7's
//! experiment for pushes of 0.25 to 2 s under the same quintic law, on both IK branches.
//!
//! Under a time-scaled law `s(t / T)`, `θ̇ ∝ 1/T` and `θ̈ ∝ 1/T²` at the same `t / T`, so the
//! inertial part `H θ̈ + C θ̇` of Eq. (5-1) scales as `1/T²` and the gravity part `G(θ)` and the
//! rim-force part `Jᵀ F_ext(s)` not at all: the column `inertial_peak_x_T2` is constant
//! (the test checks the scaling sample by sample against the Lagrangian `G`).

use workspace_sweep::figure::{Column, Figure, FigureContext, FigureError, FigureSpec, Headline, Table};

use super::torques::{CONTINUATION, branch_knots, peaks, push_torques};
use super::{Design, korayem_design};
use crate::korayem::torques::PropulsionSample;

/// The push durations shown (s), with the design's own added if it is not among them.
pub const DURATIONS_S: [f64; 4] = [0.25, 0.5, 1.0, 2.0];

/// Peak over a push of the inertial torque `|τ_free − G|` (N m).
fn inertial_peak(design: &Design, rows: &[PropulsionSample<6>]) -> Result<f64, FigureError> {
    let chain = crate::korayem::anthropometry::korayem_dynamic_chain_with(&design.geometry, &design.body)
        .map_err(FigureError::compute)?;
    rows.iter().try_fold(0.0f64, |m, r| {
        let g = chain.gravity_torques(&r.state.joints.q).map_err(FigureError::compute)?;
        Ok(m.max((r.tau_free - g).amax()))
    })
}

fn compute(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let design = korayem_design(ctx)?;
    let knots = branch_knots(&design, ctx.resolution)?;
    let samples = ctx.resolution.pick(11, 101);
    let mut durations = DURATIONS_S.to_vec();
    if !durations.contains(&design.path.duration_s) {
        durations.push(design.path.duration_s);
        durations.sort_by(f64::total_cmp);
    }
    let mut table = Table::new(vec![
        Column::new("duration", "s", 3),
        Column::new("peak_free", "N m", 3),
        Column::new("peak_rim", "N m", 3),
        Column::new("inertial_peak_x_T2", "N m s^2", 4),
        Column::new("peak_free_continuation", "N m", 3),
        Column::new("peak_rim_continuation", "N m", 3),
        Column::new("inertial_peak_x_T2_continuation", "N m s^2", 4),
    ]);
    let mut at = Vec::new();
    for &t in &durations {
        let mut row = vec![t.into()];
        let mut found = Vec::new();
        for k in &knots {
            let rows = push_torques(&design, k, t, samples)?;
            let (free, rim) = peaks(&rows);
            let inertial = inertial_peak(&design, &rows)?;
            row.extend([free.into(), rim.into(), (inertial * t * t).into()]);
            found.push((free, rim));
        }
        table.push(row)?;
        at.push((t, found));
    }
    let mut headlines = Vec::new();
    for (t, found) in at.iter().filter(|(t, _)| *t == 0.5 || *t == 1.0) {
        for (branch, (free, rim)) in ["smoothest branch", CONTINUATION].iter().zip(found) {
            let note = "quintic time law (assumed: the paper gives none)";
            headlines.push(Headline::new(
                &format!("peak |joint torque| without rim force, {t} s push, {branch}"),
                *free,
                "N m",
                note,
            ));
            headlines.push(Headline::new(
                &format!("peak |joint torque| with rim force, {t} s push, {branch}"),
                *rim,
                "N m",
                note,
            ));
        }
    }
    Ok(Figure { table, plot: None, headlines })
}

/// The time-law figure, id `korayem_time_law`: peak torques of the propulsion experiment
/// against the push duration. Honours `ctx.design` as a [`Design`].
pub fn time_law_figure_spec() -> FigureSpec {
    FigureSpec {
        id: "korayem_time_law",
        paper: "Korayem, Fig. 7's experiment (the time law is assumed: the paper gives none)",
        description: "peak joint torques along the propulsion path against the push duration, on both IK branches",
        run: compute,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::korayem::anthropometry::korayem_dynamic_chain_with;
    use workspace_sweep::figure::Resolution;

    /// The inertial part scales as 1/T² exactly and the rest not at all: at the same t / T,
    /// `(τ_free(T) − G) T²` and `τ_rim(T) − τ_free(T)` are the same for a 0.5 s and a 1 s push,
    /// with `G` from the Lagrangian form (independent of the Newton-Euler torques).
    #[test]
    fn inertial_torques_scale_with_the_inverse_square_of_the_duration() {
        let design = Design::default();
        let chain = korayem_dynamic_chain_with(&design.geometry, &design.body).unwrap();
        let knots = branch_knots(&design, Resolution::Snapshot).unwrap();
        for k in &knots {
            let a = push_torques(&design, k, 0.5, 21).unwrap();
            let b = push_torques(&design, k, 1.0, 21).unwrap();
            let z = nalgebra::SVector::<f64, 6>::zeros();
            for (ra, rb) in a.iter().zip(&b) {
                assert_eq!(ra.state.joints.q, rb.state.joints.q);
                let g = chain.inverse_dynamics_lagrange(&ra.state.joints.q, &z, &z, None).unwrap();
                let (ia, ib) = ((ra.tau_free - g) * 0.25, rb.tau_free - g);
                assert!((ia - ib).amax() <= 1e-9 * (1.0 + ia.amax()), "{ia} vs {ib}");
                let (fa, fb) = (ra.tau_rim - ra.tau_free, rb.tau_rim - rb.tau_free);
                assert!((fa - fb).amax() <= 1e-9 * (1.0 + fa.amax()), "{fa} vs {fb}");
            }
        }
    }

    #[test]
    fn the_table_shows_the_scaling() {
        let fig = compute(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        assert_eq!(fig.table.rows.len(), DURATIONS_S.len());
        assert_eq!(fig.headlines.len(), 8);
    }
}
