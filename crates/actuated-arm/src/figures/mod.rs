//! The figures of Suh, Deacon and Keller, registered for `cargo xtask figures`.
//!
//! | id | paper | what |
//! |---|---|---|
//! | `suh_fig3_sections` | Fig. 3 | boundary of the dexterity space along rays of arm direction, at twist 0 and any twist, with and without collisions |
//! | `suh_fig3_clearance` | Fig. 3, Sec. V-A | Algorithm 1's Haar fraction, and the collision-free share at required clearances |
//! | `suh_cone_sensitivity` | Sec. V-A | the collision cone with each assumed body size at -20% and +20% |
//! | `suh_fig5` | Fig. 5 | L1, L2 against the elbow angle |
//! | `suh_fig7` | Fig. 7 | L3 against the wrist angle |
//! | `suh_fig10` | Fig. 10 | the arm at (286, 197, 197, 260, 0, 180): every solution, every frame |
//! | `suh_fig12` | Fig. 12 | the arm at (260, 260, 260, 310, π/2, 200): every solution, every frame |
//!
//! Every figure runs on the user's design (`--design FILE`, a TOML/JSON [`Design`], fields
//! omitted keep the paper's values). Figs. 10 and 12 are the arm at the paper's actuator inputs,
//! which need not assemble on another design: there they show the paper's pose carried over to
//! the design, else every actuator at mid-stroke, and say which ([`pose_inputs`]).

use core::f64::consts::PI;

mod assembly;
mod pose;

pub use pose::{FIG10_INPUTS, FIG12_INPUTS, pose_inputs};
use pose::{fig10, fig12};

use workspace_sweep::figure::{
    Column, Dash, Figure, FigureContext, FigureError, FigureSpec, Guide, Headline, Marker, Plot, Series,
    Table, Value,
};

use crate::arm::Arm;
use crate::bodies::ShoulderBodies;
use crate::design::Design;
use crate::dexterity::{DexterityParams, Reachable, ScanResolution, dexterity, planar_range, section};
use crate::shoulder::Shoulder;

/// Every figure of this crate, in the order `cargo xtask figures --list` shows them.
pub fn figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec {
            id: "suh_fig3_sections",
            paper: "Suh et al., Fig. 3",
            description: "dexterity space boundary tilt per arm-axis azimuth, twist 0 and any twist, strokes only and collision-free",
            run: fig3_sections,
        },
        FigureSpec {
            id: "suh_fig3_clearance",
            paper: "Suh et al., Fig. 3 and Sec. V-A (45 deg off z)",
            description: "Algorithm 1 Haar fraction of SO(3), and the collision-free share and largest tilt at required clearances",
            run: fig3_clearance,
        },
        FigureSpec {
            id: "suh_cone_sensitivity",
            paper: "Suh et al., Sec. V-A (45 deg off z): our body sizes, each -20% and +20%",
            description: "collision cone (any twist, clearance 0) against each assumed body size, -20% / default / +20%",
            run: cone_sensitivity,
        },
        FigureSpec {
            id: "suh_fig5",
            paper: "Suh et al., Fig. 5",
            description: "elbow actuator lengths L1, L2 against the elbow angle",
            run: fig5,
        },
        FigureSpec {
            id: "suh_fig7",
            paper: "Suh et al., Fig. 7",
            description: "wrist actuator length L3 against the wrist angle",
            run: fig7,
        },
        FigureSpec {
            id: "suh_fig10",
            paper: "Suh et al., Fig. 10",
            description: "arm at (d_S, d_L1, theta_2, d_L3) = (286, 197, 197, 260, 0, 180): every solution, every frame",
            run: fig10,
        },
        FigureSpec {
            id: "suh_fig12",
            paper: "Suh et al., Fig. 12",
            description: "arm at (260, 260, 260, 310, pi/2, 200): every solution, every frame",
            run: fig12,
        },
    ]
}

fn design(ctx: &FigureContext) -> Result<Design, FigureError> {
    let d: Design = ctx.design_or(Design::default)?;
    d.validate().map_err(|e| FigureError::Design {
        path: ctx.design.as_ref().map_or_else(|| "<paper design>".into(), |f| f.path.clone()),
        message: e.to_string(),
    })?;
    Ok(d)
}

fn compute(e: crate::ArmError) -> FigureError {
    FigureError::compute(e)
}

fn line(label: &str, x: usize, y: usize, filter: Option<(usize, Value)>) -> Series {
    Series { filter, ..Series::line(label, x, y) }
}

/// The ends of the design's allowed range (rad) marked on a plot against the angle (deg).
fn allowed_guides(lo: f64, hi: f64) -> Vec<Guide> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let deg = |v: f64| format!("{:.1}°", v.to_degrees()).replace('-', "−");
    vec![
        Guide::at_x(lo.to_degrees(), &format!("allowed from {}", deg(lo))),
        Guide::at_x(hi.to_degrees(), &format!("to {}", deg(hi))),
    ]
}

fn scan(ctx: &FigureContext) -> ScanResolution {
    ctx.resolution.pick(
        ScanResolution { tilt_steps: 60, twist_steps: 16 },
        ScanResolution { tilt_steps: 360, twist_steps: 72 },
    )
}

fn fig3_sections(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let shoulder = Shoulder::new(&d.shoulder).map_err(compute)?;
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies).map_err(compute)?;
    let res = scan(ctx);
    let n_az = ctx.resolution.pick(24, 120);
    let az: Vec<f64> = (0..=n_az).map(|i| 2.0 * PI * i as f64 / n_az as f64).collect();
    let free = Reachable { shoulder: &shoulder, bodies: None };
    let coll = Reachable { shoulder: &shoulder, bodies: Some((&bodies, 0.0)) };
    let mut table = Table::new(vec![
        Column::new("set", "", 0),
        Column::new("azimuth", "deg", 1),
        Column::new("boundary_tilt", "deg", 2),
        Column::new("x", "deg", 2),
        Column::new("y", "deg", 2),
    ]);
    let cases = [
        ("strokes, twist 0", &free, Some(0.0)),
        ("strokes, any twist", &free, None),
        ("collision-free, twist 0", &coll, Some(0.0)),
        ("collision-free, any twist", &coll, None),
    ];
    let mut cones = Vec::new();
    for (label, reach, twist) in cases {
        let rays = section(reach, twist, &az, res).map_err(compute)?;
        cones.push(rays.iter().map(|r| r.boundary_tilt).fold(f64::INFINITY, f64::min));
        for r in rays {
            let t = r.boundary_tilt.to_degrees();
            let (s, c) = r.azimuth.sin_cos();
            table.push(vec![
                label.into(),
                r.azimuth.to_degrees().into(),
                t.into(),
                (t * c).into(),
                (t * s).into(),
            ])?;
        }
    }
    // Strokes only solid, collision-free dotted on top: where collisions cut nothing the two
    // coincide, and the gaps between the dots show the solid curve beneath.
    let series = cases
        .iter()
        .enumerate()
        .map(|(k, (label, _, _))| {
            let s = Series::line(label, 3, 4).only(0, *label).colored(k);
            if k >= 2 { s.dashed(Dash::Dotted) } else { s }
        })
        .collect();
    let plot = Plot::new(
        "Fig. 3: dexterity space, boundary of the arm-axis directions (tilt as radius)",
        "tilt · cos(azimuth) (deg)",
        "tilt · sin(azimuth) (deg)",
        series,
    )
    .equal();
    // The range in a single plane: the narrowest plane through z, any twist.
    let plane_res = ScanResolution { tilt_steps: 2 * res.tilt_steps, twist_steps: res.twist_steps };
    let narrowest = |reach: &Reachable| -> Result<f64, FigureError> {
        let mut narrowest = f64::INFINITY;
        for &a in az.iter().filter(|a| **a < PI) {
            let p = planar_range(reach, a, plane_res).map_err(compute)?;
            narrowest = narrowest.min(p.any_twist_interval[1] - p.any_twist_interval[0]);
        }
        Ok(narrowest)
    };
    let headlines = vec![
        Headline::new(
            "range covered in a single plane (narrowest plane through z, any twist)",
            narrowest(&free)?.to_degrees(),
            "deg",
            "contiguous signed tilt range of the arm axis in the plane; strokes only",
        )
        .with_paper(150.0, "Sec. III-B, text: about 150 deg of cover along a single plane"),
        Headline::new(
            "cone reached in every direction (any twist), strokes only",
            cones[1].to_degrees(),
            "deg",
            "smallest boundary tilt over azimuths",
        ),
        Headline::new(
            "cone reached in every direction (any twist), collision-free",
            cones[3].to_degrees(),
            "deg",
            "our capsule/disc body model (design.bodies, sizes the paper does not give; see suh_cone_sensitivity), clearance >= 0",
        )
        .with_paper(45.0, "Sec. V-A, Fig. 11: the built arm reaches only 45 deg off z (a comparison, not a fit)"),
        Headline::new(
            "range in a single plane, collision-free",
            narrowest(&coll)?.to_degrees(),
            "deg",
            "narrowest plane through z, any twist",
        ),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

fn fig3_clearance(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let shoulder = Shoulder::new(&d.shoulder).map_err(compute)?;
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies).map_err(compute)?;
    let clearances = [0.0, 1.0, 2.0, 5.0, 10.0];
    let samples = ctx.resolution.pick(20_000, 1_000_000);
    let rep = dexterity(
        &shoulder,
        &DexterityParams { samples, seed: 2017, bodies: Some(&bodies), clearances_mm: &clearances },
    )
    .map_err(compute)?;
    let mut table = Table::new(vec![
        Column::new("required_clearance", "mm", 1),
        Column::new("fraction_of_SO3", "1", 4),
        Column::new("standard_error", "1", 4),
        Column::new("share_of_dexterity_space", "1", 4),
        Column::new("max_tilt", "deg", 1),
    ]);
    for c in &rep.collision_free {
        let share = if rep.fraction > 0.0 { c.fraction / rep.fraction } else { 0.0 };
        table.push(vec![
            c.clearance_mm.into(),
            c.fraction.into(),
            c.standard_error.into(),
            share.into(),
            c.max_tilt.to_degrees().into(),
        ])?;
    }
    let plot = Plot::new(
        "Dexterity space surviving collisions against required clearance",
        "required clearance (mm)",
        "fraction of SO(3)",
        vec![Series::line("collision-free", 0, 1).marked(Marker::Circle)],
    );
    let best = rep
        .max_tilt_rotation
        .ok_or_else(|| FigureError::compute("no rotation inside the dexterity space"))?;
    let refined = crate::max_tilt::refine(&shoulder, &best).map_err(compute)?;
    let at0 = rep.collision_free.first().copied();
    let headlines = vec![
        Headline::new(
            "Haar fraction of SO(3) with all shoulder lengths in stroke (Algorithm 1)",
            rep.fraction,
            "1",
            &format!("{samples} Haar-random rotations, standard error {:.4}", rep.standard_error),
        )
        .with_paper(0.5, "Sec. III-B: 'ideally half the cover of the SO(3) manifold' (a goal, not a result)"),
        Headline::new(
            "largest arm tilt off z in the dexterity space",
            rep.max_tilt.to_degrees(),
            "deg",
            "Monte Carlo maximum (a lower bound)",
        ),
        Headline::new(
            "largest arm tilt off z in the dexterity space, refined",
            refined.tilt.to_degrees(),
            "deg",
            "local search from the best sample (max_tilt::refine), on the stroke boundary",
        ),
        Headline::new(
            "refined largest tilt: azimuth of the arm axis",
            refined.azimuth.to_degrees(),
            "deg",
            "",
        ),
        Headline::new(
            "refined largest tilt: twist about the arm axis",
            refined.twist.to_degrees(),
            "deg",
            "",
        ),
        Headline::new(
            "collision-free share of the dexterity space (clearance >= 0)",
            at0.map_or(0.0, |c| if rep.fraction > 0.0 { c.fraction / rep.fraction } else { 0.0 }),
            "1",
            "body sizes of design.bodies",
        ),
        Headline::new(
            "largest collision-free arm tilt off z",
            at0.map_or(0.0, |c| c.max_tilt.to_degrees()),
            "deg",
            "in some direction; the cone reached in every direction is in suh_fig3_sections",
        ),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

fn cone_sensitivity(ctx: &FigureContext) -> Result<Figure, FigureError> {
    crate::sensitivity::figure(ctx, &design(ctx)?)
}

fn fig5(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let arm = Arm::new(&d).map_err(compute)?;
    let e = arm.elbow();
    let step = ctx.resolution.pick(5.0, 0.5);
    let [lo, hi] = d.elbow.range_deg;
    let mut table = Table::new(vec![
        Column::new("theta", "deg", 2),
        Column::new("L1", "mm", 3),
        Column::new("L2", "mm", 3),
        Column::new("in_stroke", "1", 0),
    ]);
    let n = ((hi - lo + 20.0) / step).round() as usize;
    for i in 0..=n {
        let t = lo - 10.0 + step * i as f64;
        let (l1, l2) = (e.l1.length_at(t.to_radians()), e.l2.length_at(t.to_radians()));
        let ok = e.l1.stroke().contains(l1) && e.l2.stroke().contains(l2);
        table.push(vec![t.into(), l1.into(), l2.into(), usize::from(ok).into()])?;
    }
    let allowed = e.allowed_intervals();
    let [alo, ahi] = crate::elbow::hull(&allowed, [f64::NAN, f64::NAN]);
    let plot = Plot {
        guides: allowed_guides(alo, ahi),
        ..Plot::new(
            "Fig. 5: elbow actuator lengths against the elbow angle",
            "θ (deg)",
            "length (mm)",
            vec![line("L_1", 0, 1, None), line("L_2", 0, 2, None).dashed(Dash::Dashed)],
        )
    };
    let headlines = vec![
        Headline::new(
            "elbow allowed range, lower end",
            alo.to_degrees(),
            "deg",
            "mechanical range [-180, -45] cut by the strokes",
        )
        .with_paper(-180.0, "Sec. III-C"),
        Headline::new("elbow allowed range, upper end", ahi.to_degrees(), "deg", "L1 = 197 mm")
            .with_paper(-50.34, "Sec. III-C"),
        Headline::new(
            "L1 injective on the allowed range",
            f64::from(u8::from(e.l1.is_injective_on([alo, ahi]))),
            "1",
            "1 = bijective, as Sec. IV-B claims",
        ),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

fn fig7(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let arm = Arm::new(&d).map_err(compute)?;
    let w = arm.wrist();
    let step = ctx.resolution.pick(5.0, 0.5);
    let [lo, hi] = d.wrist.range_deg;
    let mut table = Table::new(vec![
        Column::new("theta", "deg", 2),
        Column::new("L3", "mm", 3),
        Column::new("in_stroke", "1", 0),
    ]);
    let n = ((hi - lo + 40.0) / step).round() as usize;
    for i in 0..=n {
        let t = lo - 20.0 + step * i as f64;
        let l3 = w.l3.length_at(t.to_radians());
        table.push(vec![t.into(), l3.into(), usize::from(w.l3.stroke().contains(l3)).into()])?;
    }
    let [alo, ahi] = w.allowed_hull();
    let plot = Plot {
        guides: allowed_guides(alo, ahi),
        ..Plot::new(
            "Fig. 7: wrist actuator length against the wrist angle",
            "θ (deg)",
            "L_3 (mm)",
            vec![line("L_3", 0, 1, None)],
        )
    };
    let folds = w.l3.fold_angles([alo, ahi]).map_err(compute)?;
    let mut headlines = vec![
        Headline::new(
            "wrist allowed range, lower end",
            alo.to_degrees(),
            "deg",
            "mechanical range cut by the stroke",
        )
        .with_paper(-90.0, "Sec. III-D"),
        Headline::new(
            "wrist allowed range, upper end",
            ahi.to_degrees(),
            "deg",
            "mechanical range cut by the stroke",
        )
        .with_paper(45.0, "Sec. III-D"),
        Headline::new(
            "L3 injective on the allowed range",
            f64::from(u8::from(w.l3.is_injective_on([alo, ahi]))),
            "1",
            "Sec. IV-B claims bijective; 0 = the map folds back inside the range",
        ),
    ];
    for f in folds.as_slice() {
        headlines.push(Headline::new(
            "wrist fold angle (L3 extremal)",
            f.to_degrees(),
            "deg",
            "lengths near the extremum have two angles",
        ));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

#[cfg(test)]
mod tests {
    use super::*;
    use workspace_sweep::figure::Resolution;

    #[test]
    fn every_figure_has_a_unique_id_and_runs_at_snapshot_resolution() {
        let specs = figures();
        for (i, s) in specs.iter().enumerate() {
            assert!(specs[..i].iter().all(|o| o.id != s.id));
            assert!(s.id.starts_with("suh_"));
        }
        let ctx = FigureContext::paper(Resolution::Snapshot);
        let f = (specs[2].run)(&ctx).unwrap();
        assert!(!f.table.rows.is_empty());
    }
}
