//! Speed of parallel-shoulder's kernels, with two references in the same run (issue 12):
//!
//! * `calibration/libm_six_sin_cos`: six libm sine/cosine pairs, to rescale to another machine,
//!   and `calibration/parallel_ceiling`: this machine's 2-core speed-up on perfectly parallel
//!   work, the bound of the survey's (`test_support::bench`);
//! * `ik_vs_fk/korayem_fk_end_pose`: serial-arm-dh's `SerialChain::end_pose` on Korayem's arm, the
//!   peer of the goal "parallel-shoulder IK (four lengths) <= 1.0x the Korayem FK".
//!
//! Every kernel sees a different input per iteration (256 poses in turn) and `black_box` on its
//! input and output. The survey of Figs. 6-8 is timed on 1 and on 2 threads (goal: a speed-up
//! of at least 1.8, results bit-identical, which
//! `survey::tests::bit_identical_for_any_thread_count` asserts).

use criterion::{Criterion, criterion_group, criterion_main};
use kin_core::spherical::TrackParams;
use parallel_shoulder::{
    design::Design, figures::full_grid, inverse::PlatformAngles, jacobian::CentralLeg, workspace::random_pose,
};
use serial_arm_dh::korayem::{self, Joints};
use std::hint::black_box;

/// Cycles through `items`, one per call.
fn cycle<T: Copy>(items: &[T]) -> impl FnMut() -> T + '_ {
    let mut k = 0usize;
    move || {
        k = (k + 1) % items.len();
        items[k]
    }
}

fn calibration_and_peer(c: &mut Criterion, poses: &[PlatformAngles]) {
    let m = Design::default().build().unwrap();
    test_support::bench::calibration(c);
    let arm = korayem::arm();
    let (lo, hi) = (arm.lower(), arm.upper());
    let qs: Vec<Joints> = (0..256)
        .map(|i| Joints::from_fn(|j, _| lo[j] + (hi[j] - lo[j]) * (((i * 7 + j * 13) % 256) as f64 / 255.0)))
        .collect();
    let mut g = c.benchmark_group("ik_vs_fk");
    let mut next_q = cycle(&qs);
    g.bench_function("korayem_fk_end_pose", |b| b.iter(|| black_box(arm.end_pose(&black_box(next_q())))));
    let mut next = cycle(poses);
    g.bench_function("parallel_shoulder_ik_four_lengths", |b| {
        b.iter(|| black_box(m.actuator_lengths(&black_box(next()))))
    });
    g.finish();
}

fn kernels(c: &mut Criterion, poses: &[PlatformAngles]) {
    let m = Design::default().build().unwrap();
    let mut next = cycle(poses);
    c.bench_function("inverse + jacobian (fixed l0)", |b| {
        b.iter(|| black_box(m.jacobian(&black_box(next()), CentralLeg::Fixed)))
    });
    c.bench_function("inverse + jacobian (total)", |b| {
        b.iter(|| black_box(m.jacobian(&black_box(next()), CentralLeg::ControlLaw)))
    });
    let lengths: Vec<[f64; 4]> = poses.iter().map(|p| m.inverse(p).unwrap().actuators()).collect();
    let mut next_l = cycle(&lengths);
    c.bench_function("direct kinematics (all assemblies)", |b| {
        b.iter(|| black_box(m.direct(black_box(next_l())).map(|d| d.len())))
    });
    // A path of small steps, as a controller would see it.
    let path: Vec<[f64; 4]> = (0..1000)
        .map(|i| {
            let t = i as f64 / 1000.0;
            let p = PlatformAngles::new(
                0.3 * (6.0 * t).sin(),
                0.25 * (4.0 * t).cos(),
                m.phi_r0() + 0.05 * (5.0 * t).sin(),
            );
            m.inverse(&p).unwrap().actuators()
        })
        .collect();
    let start = PlatformAngles::new(0.0, 0.25, m.phi_r0()).rotation();
    c.bench_function("tracker step", |b| {
        let mut r = start;
        let mut i = 0usize;
        let params = TrackParams::default();
        b.iter(|| {
            i = (i + 1) % 1000;
            if i == 0 {
                r = start;
            }
            r = m.track(black_box(path[i]), &r, &params).map_or(start, |t| t.step.rotation);
            black_box(&r);
        })
    });
}

fn survey(c: &mut Criterion) {
    let designs: Vec<_> =
        (0..8).map(|k| Design::default().with_phi_r0(-0.2 * k as f64).build().unwrap()).collect();
    let mut g = c.benchmark_group("survey_full_grid_102400_poses");
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut next = cycle(&designs);
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| pool.install(|| black_box(black_box(next()).survey(&full_grid()))))
        });
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    let m = Design::default().build().unwrap();
    let poses: Vec<PlatformAngles> = (0..256).map(|i| random_pose(&m, 7, i)).collect();
    calibration_and_peer(c, &poses);
    test_support::bench::parallel_ceiling(c);
    kernels(c, &poses);
    survey(c);
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
