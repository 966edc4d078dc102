//! The membership survey of the volume figures: Monte-Carlo points of the workspace's box, each
//! tried through the IK from its nearest joint samples, which checks the voxel volume
//! independently (`korayem_fig4_membership`, and the Monte-Carlo headlines of
//! `korayem_fig4_volume`).

use workspace_sweep::figure::{
    Column, Dash, Figure, FigureContext, FigureError, Headline, Marker, Plot, Resolution, Series, Table,
};

use super::workspace::workspace_spec;
use super::{compute_err, design};
use crate::chain::SerialChain;
use crate::workspace::{self, BoundingBox, MembershipSurvey, Torso, WorkspaceSpec};

/// The bounding box of the Monte-Carlo points: the sampled box of all wrist points (`samples`
/// joint samples towards the limits) grown by [`BOX_MARGIN_M`] on every side. A sampled box
/// approaches the true one from inside (for Korayem's arm 4 * 10^6 samples reach 1.5 mm further
/// in y than 10^6); the margin keeps the workspace inside, and its points, mostly outside the
/// workspace, count as outside.
fn survey_box<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    samples: usize,
) -> Result<BoundingBox, FigureError> {
    let b = workspace::sweep(chain, &WorkspaceSpec { samples, levels: 1, ..*spec })
        .map_err(compute_err)?
        .bbox_free;
    BoundingBox::new(b.min.add_scalar(-BOX_MARGIN_M), b.max.add_scalar(BOX_MARGIN_M)).map_err(compute_err)
}

/// The margin of the Monte-Carlo box (m).
const BOX_MARGIN_M: f64 = 0.01;

/// The membership survey of the volume figures: `(points, starts)` by resolution, with the
/// torso. Both `korayem_fig4_volume` and `korayem_fig4_membership` report it; it is computed once
/// per process for a chain, torso and resolution ([`SURVEYS`]), so that running both figures
/// costs one survey.
pub(super) fn survey<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    resolution: Resolution,
) -> Result<MembershipSurvey, FigureError> {
    let key = (chain.to_spec(), spec.torso, resolution);
    let cached = |surveys: &[SurveyEntry]| surveys.iter().find(|(k, _)| *k == key).map(|(_, s)| s.clone());
    if let Some(s) = cached(&SURVEYS.lock().unwrap_or_else(std::sync::PoisonError::into_inner)) {
        return Ok(s);
    }
    let (box_samples, points) = resolution.pick((50_000, MC_POINTS.0), (200_000, MC_POINTS.1));
    let bbox = survey_box(chain, spec, box_samples)?;
    let s = workspace::membership_survey(chain, &bbox, points, MC_STARTS, MC_TOL_M, Some(&spec.torso))
        .map_err(compute_err)?;
    let mut surveys = SURVEYS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if surveys.len() >= 4 {
        surveys.remove(0);
    }
    surveys.push((key, s.clone()));
    Ok(s)
}

/// A survey with what it was computed for.
type SurveyEntry = ((crate::chain::ChainSpec, Torso, Resolution), MembershipSurvey);

/// The surveys computed in this process (the last four): a survey is a pure function of its key,
/// so a cached one is the one that would be computed.
static SURVEYS: std::sync::Mutex<Vec<SurveyEntry>> = std::sync::Mutex::new(Vec::new());

/// Monte-Carlo points (snapshot, full).
const MC_POINTS: (usize, usize) = (400, 32_000);

/// Starts per point of the survey; the figure shows every power of two up to it.
const MC_STARTS: usize = 32;

/// Membership tolerance on the wrist point (m).
const MC_TOL_M: f64 = 1e-9;

/// The Monte-Carlo volumes without and with the torso at the survey's largest start count.
pub(super) fn monte_carlo_headlines(mc: &MembershipSurvey) -> Vec<Headline> {
    let k = mc.starts();
    let ((vf, sf), vt) = mc.volume(k);
    let ((hf, _), ht) = mc.volume(k / 2);
    let note = |se: f64, half: f64, v: f64| {
        format!(
            "{} Halton points of the bounding box, standard error {se:.4} m^3; each point tried from its \
             {k} nearest joint samples (inside the joint box and on its faces) by a bounded search that \
             rests joints on their limits; {} starts gave {half:.4} m^3 (doubling them moved it by {:+.2} \
             standard errors); errs low only by the points all starts miss (korayem_fig4_membership)",
            mc.points(),
            k / 2,
            (v - half) / se.max(1e-300),
        )
    };
    let mut out = vec![Headline::new(
        "workspace volume without torso, Monte-Carlo through the IK",
        vf,
        "m^3",
        &note(sf, hf, vf),
    )];
    if let (Some((vt, st)), Some((htv, _))) = (vt, ht) {
        out.push(Headline::new(
            "workspace volume with torso, Monte-Carlo through the IK",
            vt,
            "m^3",
            &note(st, htv, vt),
        ));
    }
    out
}

pub(super) fn run_membership(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    with_chain!(d, |chain| membership_figure(&chain, &workspace_spec(d.torso, 1, 0.04, 1), ctx.resolution))
}

/// The miss rate of the Monte-Carlo membership against the number of starts per point.
fn membership_figure<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    resolution: Resolution,
) -> Result<Figure, FigureError> {
    let mc = survey(chain, spec, resolution)?;
    let mut table = Table::new(vec![
        Column::new("starts", "1", 0),
        Column::new("found_free", "1", 0),
        Column::new("missed_free", "1", 4),
        Column::new("volume_free", "m^3", 4),
        Column::new("se_free", "m^3", 4),
        Column::new("found_torso", "1", 0),
        Column::new("missed_torso", "1", 4),
        Column::new("volume_torso", "m^3", 4),
        Column::new("se_torso", "m^3", 4),
    ]);
    let ks: Vec<usize> = (0..).map(|e| 1usize << e).take_while(|&k| k <= mc.starts()).collect();
    for &k in &ks {
        let (found, found_t) = mc.found(k);
        let (missed, missed_t) = mc.missed_fraction(k);
        let ((v, se), vt) = mc.volume(k);
        let (vt, st) = vt.unwrap_or((0.0, 0.0));
        table.push(vec![
            k.into(),
            found.into(),
            missed.into(),
            v.into(),
            se.into(),
            found_t.unwrap_or(0).into(),
            missed_t.unwrap_or(0.0).into(),
            vt.into(),
            st.into(),
        ])?;
    }
    let plot = Plot::new(
        "Monte-Carlo workspace volume against IK starts per point",
        "IK starts per point",
        "volume (m^3)",
        vec![
            Series::line("without torso", 0, 3).marked(Marker::Circle).colored(0),
            Series::line("with torso", 0, 7).marked(Marker::Square).colored(1).dashed(Dash::Dashed),
        ],
    )
    .log_x();
    let k = mc.starts();
    let ((vf, sf), vt) = mc.volume(k);
    let ((hf, _), ht) = mc.volume(k / 2);
    let (mf, mt) = mc.missed_fraction(k / 2);
    let doubling = |v: f64, h: f64, se: f64, missed: f64| {
        format!(
            "{} -> {k} starts per point, {} points; standard error {se:.4} m^3 ({:.2} of it); {:.3}% of the \
             points found by {k} starts were missed by {}",
            k / 2,
            mc.points(),
            (v - h).abs() / se.max(1e-300),
            100.0 * missed,
            k / 2
        )
    };
    let mut headlines = vec![Headline::new(
        "change of the Monte-Carlo volume without torso when the starts double",
        vf - hf,
        "m^3",
        &doubling(vf, hf, sf, mf),
    )];
    if let (Some((vt, st)), Some((htv, _)), Some(mt)) = (vt, ht, mt) {
        headlines.push(Headline::new(
            "change of the Monte-Carlo volume with torso when the starts double",
            vt - htv,
            "m^3",
            &doubling(vt, htv, st, mt),
        ));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::korayem::figures::workspace::run_volume;
    use workspace_sweep::figure::Value;

    /// The two volume figures report one survey: the Monte-Carlo headline of the volume figure
    /// is the last row of the membership table.
    #[test]
    fn the_volume_figures_agree_on_the_survey() {
        let ctx = FigureContext::paper(Resolution::Snapshot);
        let (volume, membership) = (run_volume(&ctx).unwrap(), run_membership(&ctx).unwrap());
        let mc = |name: &str| volume.headlines.iter().find(|h| h.name == name).unwrap().value;
        let last = membership.table.rows.last().unwrap();
        let num = |v: &Value| match v {
            Value::Num(x) => *x,
            _ => f64::NAN,
        };
        assert_eq!(mc("workspace volume without torso, Monte-Carlo through the IK"), num(&last[3]));
        assert_eq!(mc("workspace volume with torso, Monte-Carlo through the IK"), num(&last[7]));
    }

    /// The survey's boxes (50 000 and 200 000 samples, grown by the margin) hold the box of
    /// 2 * 10^6 samples.
    #[test]
    fn the_survey_box_holds_the_box_of_ten_times_the_samples() {
        let arm = crate::korayem::arm();
        let spec = workspace_spec(crate::korayem::torso(), 1, 0.04, 1);
        let big = workspace::sweep(&arm, &WorkspaceSpec { samples: 2_000_000, ..spec }).unwrap().bbox_free;
        for n in [50_000, 200_000] {
            let b = survey_box(&arm, &spec, n).unwrap();
            assert!((0..3).all(|a| b.min[a] < big.min[a] && b.max[a] > big.max[a]), "{n}: {b:?} {big:?}");
        }
    }
}
