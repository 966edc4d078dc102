//! The general workspace sweep on Korayem's arm and torso.

use crate::korayem;
use crate::workspace::*;
use collision::Shape;
use collision::query::distance;
use nalgebra::{Isometry3, Vector3};
use workspace_sweep::voxel::OccupancyGrid;

#[test]
fn exact_segment_test_agrees_with_the_collision_crate() {
    let torso = korayem::torso();
    let (pose, shape) = torso.collision_shape().unwrap();
    let mut checked = 0;
    for i in 0..400u64 {
        let r = |k: u64| {
            crate::sampling::radical_inverse(i * 7 + k + 1, [2, 3, 5, 7, 11, 13][k as usize]).unwrap()
        };
        let a = Vector3::new(0.8 * r(0) - 0.4, 0.6 * r(1) - 0.45, 0.9 * r(2) - 0.2);
        let b = Vector3::new(0.8 * r(3) - 0.4, 0.6 * r(4) - 0.45, 0.9 * r(5) - 0.2);
        let seg = Shape::capsule(a, b, 0.0).unwrap();
        let d = distance(&pose, &shape, &Isometry3::identity(), &seg).unwrap();
        // Away from grazing contact (where GJK's tolerance decides) the two must agree.
        if d > 1e-6 {
            assert!(!torso.segment_passes_through(&a, &b), "{a:?} {b:?} d = {d}");
            checked += 1;
        } else if d == 0.0 {
            let mid_inside = torso.contains(&((a + b) * 0.5));
            if mid_inside {
                assert!(torso.segment_passes_through(&a, &b));
                checked += 1;
            }
        }
    }
    assert!(checked > 200, "{checked}");
}

#[test]
fn the_default_torso_is_cleared_by_the_shoulder_link_over_the_inner_shoulder_box() {
    let arm = korayem::arm();
    let torso = korayem::torso();
    for i in 0..=20 {
        for j in 0..=20 {
            let q = korayem::Joints::from([
                (-20.0 + 2.0 * i as f64).to_radians(),
                (-20.0 + 2.0 * j as f64).to_radians(),
                0.0,
                -std::f64::consts::FRAC_PI_2,
                std::f64::consts::FRAC_PI_2,
                0.0,
            ]);
            let f = arm.forward(&q).unwrap();
            assert!(!torso.segment_passes_through(&Vector3::zeros(), &f.frame(2).translation));
        }
    }
}

fn small_spec() -> WorkspaceSpec {
    WorkspaceSpec {
        samples: 60_000,
        coarsest_voxel_m: 0.08,
        levels: 2,
        torso: korayem::torso(),
        section_z_m: 0.0,
    }
}

#[test]
fn sweep_is_identical_for_any_thread_count() {
    let arm = korayem::arm();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sweep(&arm, &small_spec()).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn sweep_stays_within_reach_and_the_torso_only_removes() {
    let arm = korayem::arm();
    let w = sweep(&arm, &small_spec()).unwrap();
    let reach = 0.11 + 0.27 + 0.23;
    assert!(w.bbox_free.min.amin() >= -reach && w.bbox_free.max.amax() <= reach);
    // The shoulder centre moves on a sphere of radius 0.11 about the origin and the wrist is
    // within 0.5 m of it: |x| = 0.61 is reached along +x only (θ1 = θ2 = 0 is allowed).
    assert!(w.bbox_free.max.x > 0.60);
    assert!(w.clear > 0 && w.clear < w.samples);
    for (f, t) in w.free.iter().zip(&w.with_torso) {
        assert!(t.len() <= f.len() && f.volume() < 4.0 / 3.0 * std::f64::consts::PI * reach.powi(3));
        assert!(t.centres().iter().all(|c| f.contains(c)));
    }
}

#[test]
fn monte_carlo_volume_lies_below_the_coarse_voxel_volume() {
    let arm = korayem::arm();
    let w = sweep(&arm, &small_spec()).unwrap();
    let (v, se) = monte_carlo_volume(&arm, &w.bbox_free, 300, 1e-9).unwrap();
    // Voxels of 0.08 m overestimate by a boundary layer; the membership estimate does not.
    let voxel = w.free[0].volume();
    assert!(v > 0.3 && v < voxel && se < 0.05, "MC {v} ± {se}, voxel {voxel}");
    assert!(monte_carlo_volume(&arm, &w.bbox_free, 0, 1e-9).is_err());
}

/// Doubling the starts per point from 16 to 32 moves the Monte-Carlo volume, without and with
/// the torso, by less than its standard error; and 16 starts miss under 1% of the points 32
/// find. 4000 points (the figure takes 32 000): the share of points a start count misses does
/// not depend on the number of points, and at 4000 the standard error is about 1.6% of the
/// volume, so a miss share of 1.6% at 16 starts would fail the first test and one of 1% the
/// second; the figure's own doubling headline checks it at full resolution.
#[test]
fn doubling_the_starts_moves_the_volume_by_less_than_its_standard_error() {
    let arm = korayem::arm();
    let w = sweep(&arm, &small_spec()).unwrap();
    let s = membership_survey(&arm, &w.bbox_free, 4000, 32, 1e-9, Some(&korayem::torso())).unwrap();
    let ((v, se), torso) = s.volume(32);
    let ((h, _), half_torso) = s.volume(16);
    let ((vt, set), (ht, _)) = (torso.unwrap(), half_torso.unwrap());
    assert!((v - h).abs() < se && (vt - ht).abs() < set, "{h} -> {v} ± {se}; torso {ht} -> {vt} ± {set}");
    let (missed, missed_t) = s.missed_fraction(16);
    assert!(missed < 0.01 && missed_t.unwrap() < 0.01, "{missed} {missed_t:?}");
    // A point counts with the torso only if it counts without it, and one start misses more.
    assert!(vt < v && s.found(1).0 < s.found(32).0);
}

#[test]
fn the_membership_survey_is_identical_for_any_thread_count() {
    let arm = korayem::arm();
    let w = sweep(&arm, &small_spec()).unwrap();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            membership_survey(&arm, &w.bbox_free, 9000, 8, 1e-9, Some(&korayem::torso())).unwrap()
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn converged_volume_takes_the_finest_size_under_tolerance() {
    let row = |n, h, v| ConvergenceRow { samples: n, voxel_m: h, volume_free_m3: v, volume_torso_m3: v };
    let rows = [row(1, 0.04, 1.0), row(1, 0.02, 0.8), row(2, 0.04, 1.005), row(2, 0.02, 0.9)];
    let (h, v, ..) = converged_volume(&rows, 0.01).unwrap();
    assert_eq!((h, v), (0.04, 1.005));
    assert!(converged_volume(&rows, 0.001).is_none());
}

#[test]
fn bad_specs_are_errors() {
    let arm = korayem::arm();
    for spec in [
        WorkspaceSpec { samples: 0, ..small_spec() },
        WorkspaceSpec { coarsest_voxel_m: -1.0, ..small_spec() },
        WorkspaceSpec { torso: Torso { semi_axis_x_m: 0.0, ..korayem::torso() }, ..small_spec() },
        WorkspaceSpec { torso: Torso { z_min_m: 1.0, ..korayem::torso() }, ..small_spec() },
        WorkspaceSpec { section_z_m: f64::NAN, ..small_spec() },
    ] {
        assert!(sweep(&arm, &spec).is_err(), "{spec:?}");
    }
}

/// An independent solver and start set (kin-core's projected LM from the base position and 32
/// Halton samples of the joint box, `inverse::nearest_reachable`) finds no point of the box that
/// the survey (32 starts) misses; the survey finds at least as many.
#[test]
fn an_independent_multistart_finds_no_point_the_survey_misses() {
    use crate::inverse::{IkParams, nearest_reachable};
    let arm = korayem::arm();
    let b = sweep(&arm, &small_spec()).unwrap().bbox_free;
    let params = IkParams { tol_m: 1e-9, restarts: 32, ..IkParams::default() };
    let (mut survey_only, mut both) = (0, 0);
    for i in 0..120u64 {
        let r = |base| crate::sampling::radical_inverse(7 * i + 3, base).unwrap();
        let x = b.min + b.extent().component_mul(&Vector3::new(r(2), r(3), r(5)));
        let point = BoundingBox::new(x, x).unwrap();
        let inside = membership_survey(&arm, &point, 1, 32, 1e-9, None).unwrap().found(32).0 == 1;
        let (_, _, d) = nearest_reachable(&arm, &x, &korayem::base_position(), &params).unwrap();
        assert!(inside || !(d <= 1e-9), "the survey misses {x:?}, which the LM reaches");
        survey_only += usize::from(inside && !(d <= 1e-9));
        both += usize::from(inside && d <= 1e-9);
    }
    assert!(both > 30, "{both} {survey_only}");
}

fn closure_spec(samples: usize, voxel: f64) -> WorkspaceSpec {
    WorkspaceSpec { samples, coarsest_voxel_m: voxel, levels: 1, torso: korayem::torso(), section_z_m: 0.0 }
}

/// The closure of a small sweep holds all but a few of the voxels of a sweep fifty times
/// larger (which it never saw), and more voxels than that sweep: the samples alone miss
/// boundary voxels that the closure finds. Every voxel it adds is certified, so the larger
/// sweep's samples land in most of them (not all: some are slivers too thin for 200 000
/// samples).
#[test]
fn the_closure_of_few_samples_covers_many_samples() {
    let arm = korayem::arm();
    let t = korayem::torso();
    let small = sweep(&arm, &closure_spec(4_000, 0.1)).unwrap();
    let big = sweep(&arm, &closure_spec(200_000, 0.1)).unwrap();
    let c = close(&arm, &small, 0, &t, 16).unwrap();
    let missing = |closed: &OccupancyGrid, sampled: &OccupancyGrid| {
        sampled.occupied_cells().into_iter().filter(|&k| !closed.is_occupied(k)).count()
    };
    for (closed, s, b) in
        [(&c.free, &small.free[0], &big.free[0]), (&c.with_torso, &small.with_torso[0], &big.with_torso[0])]
    {
        assert!(s.len() < b.len() && b.len() < closed.len(), "{} < {} < {}", s.len(), b.len(), closed.len());
        assert!(missing(closed, b) * 100 <= b.len(), "{} of {} missing", missing(closed, b), b.len());
        let added: Vec<u32> = closed.occupied_cells().into_iter().filter(|&k| !s.is_occupied(k)).collect();
        let unsampled = added.iter().filter(|&&k| !b.is_occupied(k)).count();
        assert!(unsampled * 3 <= added.len(), "{unsampled} of {} added voxels not sampled", added.len());
    }
    assert!(c.with_torso.occupied_cells().iter().all(|&k| c.free.is_occupied(k)));
    assert_eq!(c.free_tested_added.1, c.free.len() - small.free[0].len());
    assert_eq!(c.torso_tested_added.1, c.with_torso.len() - small.with_torso[0].len());
}
