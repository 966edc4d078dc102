//! Cross-crate tests: parallel-shoulder against the paper's stated results, through kin-core's
//! spherical-wrist solver, the collision crate and the workspace-sweep figure pipeline.

use core::f64::consts::PI;
use parallel_shoulder::design::Design;
use parallel_shoulder::figures::phi_r0_sweep;
use parallel_shoulder::inverse::PlatformAngles;
use parallel_shoulder::workspace::{WorkspaceGrid, random_pose};
use workspace_sweep::figure::{FigureContext, Resolution};

/// A coarse grid (5 inclinations x 16 azimuths x 9 rotations, ends included) over 46 values of
/// φ_R0: enough to see the trends of Figs. 6-8 in a second of test time.
fn coarse_sweep() -> Vec<(f64, parallel_shoulder::survey::WorkspaceSurvey)> {
    phi_r0_sweep(&Design::default(), &WorkspaceGrid::new(5, 16, 9).unwrap(), 46).unwrap()
}

#[test]
fn fig6_trends_as_stated_and_the_delta_r_maximum_where_we_find_it() {
    let rows = coarse_sweep();
    // Sec. 4: "norms δ_F and δ_A decrease by decreasing angle φ_R0" (rows run from -π/2 to 0).
    for w in rows.windows(2) {
        assert!(w[0].1.min_norms.delta_f < w[1].1.min_norms.delta_f, "{:?}", w[0].0);
        assert!(w[0].1.min_norms.delta_a < w[1].1.min_norms.delta_a, "{:?}", w[0].0);
    }
    // "while norm δ_R increases": from zero wherever the workspace contains the singular pose
    // φ_F = φ_A = φ_R = 0 (φ_R0 in [-π/30, π/10]; the survey then adds the φ_R = 0 layer).
    for (phi_r0, s) in &rows {
        if *phi_r0 >= -PI / 30.0 {
            assert!(s.min_norms.delta_r < 1e-15, "{phi_r0}: {}", s.min_norms.delta_r);
        } else {
            assert!(s.min_norms.delta_r > 1e-4, "{phi_r0}: {}", s.min_norms.delta_r);
        }
    }
    // "(the maximum is at about φ_R0 = -π/8)": we find it far lower, near -80°, with the
    // workspace of our reading (docs/errata.md). At -π/8 δ_R is still rising.
    let (arg, _) = rows
        .iter()
        .map(|(p, s)| (*p, s.min_norms.delta_r))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(arg < -PI / 3.0 && arg > -PI / 2.0, "delta_R maximum at {arg} rad");
    let near = |x: f64| {
        rows.iter().min_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs())).unwrap().1.min_norms.delta_r
    };
    assert!(near(-PI / 8.0) < near(-PI / 4.0) && near(-PI / 4.0) < near(-PI / 3.0));
}

#[test]
fn no_singularity_or_collision_inside_the_workspace_at_the_chosen_phi_r0() {
    // Sec. 6: "doesn't suffer from singularities or leg collisions inside the imposed workspace".
    let m = Design::default().build().unwrap();
    let s = m.survey(&WorkspaceGrid::new(9, 32, 9).unwrap());
    assert!(s.min_norms.delta_r > 0.1 && s.min_norms.delta_f > 0.2 && s.min_norms.delta_a > 0.2, "{s:?}");
    assert!(s.min_distances.iter().all(|&d| d > 0.1), "{:?}", s.min_distances);
    // Central leg limits are Eqs. (5)-(6) and its overlap is positive (Eq. 23).
    assert!((s.leg_min[0] - m.l0_min()).abs() < 1e-12 && (s.leg_max[0] - m.l0_max()).abs() < 1e-12);
    assert!(s.overlap().iter().all(|&o| o > 0.0), "{:?}", s.overlap());
}

#[test]
fn one_assembly_in_the_workspace_at_minus_pi_over_3() {
    // Sec. 5: "within the imposed orientation limits and for the selected starting angle
    // φ_R0 = -π/3, we can find only one solution"; and at most eight assemblies.
    let m = Design::default().build().unwrap();
    let t = parallel_shoulder::direct::tally_workspace(&m, 500, 11).unwrap();
    assert_eq!(t.errors, 0);
    assert_eq!(t.found, 500, "every pose is among the solutions of its own lengths");
    for (real, c) in t.by_real.iter().enumerate() {
        assert_eq!(c.none + c.several, 0, "{real} real assemblies: {c:?}");
    }
}

#[test]
fn physical_model_in_metres_is_the_scaled_paper_design() {
    // h = 17 cm (Sec. 5): every length scales, every angle and every count stays.
    let (unit, metres) = (Design::default().build().unwrap(), Design::physical_model().build().unwrap());
    for i in 0..20 {
        let p = random_pose(&unit, 5, i);
        let (a, b) = (unit.inverse(&p).unwrap(), metres.inverse(&p).unwrap());
        for k in 0..4 {
            assert!((b.actuators()[k] - 0.17 * a.actuators()[k]).abs() < 1e-14);
        }
        let dk = metres.direct(b.actuators()).unwrap();
        let s = dk.unique_in_workspace().unwrap();
        assert!(kin_core::rotation::rotation_distance(&s.rotation, &p.rotation()) < 1e-8);
    }
}

#[test]
fn leg_distances_agree_with_brute_force() {
    // The collision crate's segment distance against a dense search along both legs.
    let m = Design::default().build().unwrap();
    let legs = m.inverse(&PlatformAngles::new(0.3, -0.2, m.phi_r0() - 0.2)).unwrap();
    let seg = m.leg_segments(&legs);
    let d = m.leg_distances(&legs);
    let brute = |a: [nalgebra::Vector3<f64>; 2], b: [nalgebra::Vector3<f64>; 2]| {
        let mut best = f64::INFINITY;
        for i in 0..=400 {
            for j in 0..=400 {
                let p = a[0] + (a[1] - a[0]) * (i as f64 / 400.0);
                let q = b[0] + (b[1] - b[0]) * (j as f64 / 400.0);
                best = best.min((p - q).norm());
            }
        }
        best
    };
    // The grid step is 1/400 of a leg (< 3e-3 h); the brute force can only be larger.
    let b = brute(seg.outer[0], seg.outer[1]);
    assert!(b >= d.outer[0] - 1e-12 && b - d.outer[0] < 3e-3, "{b} vs {}", d.outer[0]);
    let b = brute(seg.outer[2], seg.central_upper);
    assert!(b >= d.central_upper[2] - 1e-12 && b - d.central_upper[2] < 3e-3);
}

#[test]
fn figures_are_registered_and_run_through_the_pipeline() {
    let ids: Vec<&str> = parallel_shoulder::figures::figures().iter().map(|f| f.id).collect();
    assert_eq!(ids, ["lenarcic_fig6", "lenarcic_fig7", "lenarcic_fig8", "lenarcic_dk_counts"]);
    for spec in parallel_shoulder::figures::figures() {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        assert!(!fig.table.rows.is_empty() && !fig.headlines.is_empty(), "{}", spec.id);
        assert!(fig.headlines.iter().all(|h| h.value.is_finite()), "{}", spec.id);
    }
}

#[test]
fn smallest_singular_value_over_the_workspace() {
    // Sec. 6: "doesn't suffer from singularities ... inside the imposed workspace". With J as
    // printed (l0 fixed) σ_min stays well above zero; the reported pose is checked independently.
    use parallel_shoulder::figures::full_grid;
    use parallel_shoulder::jacobian::{CentralLeg, Conditioning};
    let m = Design::default().build().unwrap();
    let fixed = m.singularity_margin(&full_grid(), CentralLeg::Fixed).unwrap();
    assert!(fixed.sigma_min > 0.05, "{fixed:?}");
    let (_, j) = m.jacobian(&fixed.at, CentralLeg::Fixed).unwrap();
    assert_eq!(Conditioning::of(&j).unwrap().sigma_min, fixed.sigma_min);
    assert!(m.in_workspace(&fixed.at, 1e-12));
    // Random workspace poses (an independent sample) do not go below the grid's minimum, which
    // lies on the boundary (full inclination, a rotation limit) that the grid samples exactly.
    for i in 0..5000 {
        let p = random_pose(&m, 99, i);
        let (_, j) = m.jacobian(&p, CentralLeg::Fixed).unwrap();
        assert!(Conditioning::of(&j).unwrap().sigma_min >= fixed.sigma_min - 1e-9, "{p:?}");
    }
    // The total derivative (C moving by the control law) is another matter: det J changes sign
    // inside the workspace, so the total-form J is singular on a surface crossing it
    // (docs/errata.md), and its grid minimum of σ_min is near zero.
    let total = m.singularity_margin(&full_grid(), CentralLeg::ControlLaw).unwrap();
    assert!(total.sigma_min < 1e-3, "{total:?}");
    let dets: Vec<f64> = (0..5000)
        .map(|i| m.jacobian(&random_pose(&m, 98, i), CentralLeg::ControlLaw).unwrap().1.determinant())
        .collect();
    assert!(dets.iter().any(|&d| d > 0.0) && dets.iter().any(|&d| d < 0.0));
}

#[test]
fn naive_segment_clamp_on_the_mechanism_legs() {
    // docs/errata.md, Eqs. (28)-(29): read literally (each parameter clamped on its own) the
    // distance between legs is never below the segment distance, is close for the outer pairs
    // and is far too large for the pairs with the central leg, whose minima over the workspace
    // are attained at the shared end C.
    use parallel_shoulder::figures::full_grid;
    let m = Design::default().build().unwrap();
    let n = m.naive_clamp_survey(&full_grid());
    let exact = m.survey(&full_grid()).min_distances;
    assert_eq!(n.min_exact, exact, "the exact column is Fig. 8's");
    for k in 0..9 {
        assert!(n.min_naive[k] >= n.min_exact[k] - 1e-12 && n.max_error[k] >= 0.0, "{k}: {n:?}");
    }
    for k in 0..3 {
        assert!(n.min_naive[k] - n.min_exact[k] < 1e-3, "outer pair {k}: {n:?}");
        assert!(n.max_error[k] > 0.01 && n.max_error[k] < 0.05, "outer pair {k}: {n:?}");
    }
    for k in 3..6 {
        // Lower central part: the naive minima are 0.02-0.05 h too large.
        let raise = n.min_naive[k] - n.min_exact[k];
        assert!(raise > 0.02 && raise < 0.05, "lower central pair {k}: {raise}");
        assert!(n.max_error[k] > 0.2 && n.max_error[k] < 0.5, "{k}: {n:?}");
    }
    for k in 6..9 {
        let raise = n.min_naive[k] - n.min_exact[k];
        assert!(raise > 1e-3 && raise < 0.01, "upper central pair {k}: {raise}");
        assert!(n.max_error[k] > 0.3 && n.max_error[k] < 0.5, "{k}: {n:?}");
    }
}

#[test]
fn direct_kinematics_uniqueness_needs_the_rotation_window_and_phi_r0() {
    // docs/errata.md, Sec. 5: "only one solution" holds at φ_R0 = -π/3, but not just below
    // -π/30 (where the workspace nearly reaches the singular pose), nor with the inclination cone
    // alone (any φ_R).
    use parallel_shoulder::direct::tally_workspace;
    use parallel_shoulder::workspace::WorkspaceLimits;
    let several = |d: Design| {
        let t = tally_workspace(&d.build().unwrap(), 4000, 2026).unwrap();
        assert_eq!((t.found, t.errors), (4000, 0));
        t.by_real.iter().map(|c| c.several).sum::<usize>() as f64 / 4000.0
    };
    assert_eq!(several(Design::default()), 0.0);
    let near = several(Design::default().with_phi_r0(-PI / 30.0 - 0.01));
    assert!(near > 0.02 && near < 0.07, "{near}");
    let cone =
        WorkspaceLimits { rotation_min_rad: -PI, rotation_max_rad: PI - 1e-9, inclination_max_rad: None };
    let cone = several(Design { workspace: cone, ..Design::default() });
    assert!(cone > 0.85 && cone < 0.97, "{cone}");
}
