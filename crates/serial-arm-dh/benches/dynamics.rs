//! Dynamics benchmarks for the 6-DOF Korayem arm (goals of issue 5: recursive Newton-Euler
//! under 400 ns, mass matrix under 250 ns; Pinocchio takes about 850 ns and 460 ns; the
//! composite-rigid-body mass matrix at most 0.8x the recursive Newton-Euler in the same run).
//!
//! Inputs vary across iterations: every benchmark cycles through the same table of 256 states
//! (positions from Halton samples of the joint ranges, rates and accelerations from a
//! fixed-seed SplitMix64), behind `black_box`, and returns its result to criterion (which
//! `black_box`es it); the in-place mass matrix `black_box`es its output matrix by reference.
//! `calibration/libm_six_sin_cos` (`test_support::bench`) lets a reader
//! rescale for the machine's load.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use serial_arm_dh::korayem;
use serial_arm_dh::sampling::halton_joints_towards_limits;
use std::hint::black_box;

type V6 = SVector<f64, 6>;

fn arm() -> serial_arm_dh::dynamics::DynamicChain<6> {
    korayem::anthropometry::korayem_dynamic_chain(&korayem::anthropometry::BodyParams::default())
        .unwrap_or_else(|e| panic!("Korayem arm: {e}"))
}

/// One benchmark input: a state, an acceleration and the torques that produce it.
struct State {
    q: V6,
    qd: V6,
    qdd: V6,
    tau: V6,
}

/// SplitMix64 (Steele, Lea and Flood 2014): a deterministic stream of uniform numbers in
/// `[-scale, scale)`.
fn uniform(seed: &mut u64, scale: f64) -> f64 {
    *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    scale * ((z >> 11) as f64 / (1u64 << 52) as f64 - 1.0)
}

/// 256 states, cycled through by the benchmarks.
fn table(arm: &serial_arm_dh::dynamics::DynamicChain<6>) -> Vec<State> {
    let limits = korayem::limits();
    let mut seed = 0x5eed_u64;
    (0..256u64)
        .map(|i| {
            let q = halton_joints_towards_limits(&limits, i * 37 + 11).unwrap_or_else(|e| panic!("{e}"));
            let qd = V6::from_fn(|_, _| uniform(&mut seed, 2.0));
            let qdd = V6::from_fn(|_, _| uniform(&mut seed, 5.0));
            let tau = arm.inverse_dynamics(&q, &qd, &qdd, None).unwrap_or_else(|e| panic!("{e}"));
            State { q, qd, qdd, tau }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let arm = arm();
    let states = table(&arm);
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) & 255;
        black_box(&states[k])
    };
    test_support::bench::calibration(c);
    c.bench_function("rnea_korayem", |b| {
        b.iter(|| {
            let s = next();
            arm.inverse_dynamics(&s.q, &s.qd, &s.qdd, None)
        })
    });
    c.bench_function("crba_mass_matrix_korayem", |b| b.iter(|| arm.mass_matrix(&next().q)));
    // In place, as Pinocchio's `crba` fills `data.M`: the 288-byte result is not moved to
    // criterion's `black_box` each iteration (the matrix is, by reference).
    let mut h = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    c.bench_function("crba_mass_matrix_into_korayem", |b| {
        b.iter(|| {
            let ok = arm.mass_matrix_into(&next().q, black_box(&mut h));
            black_box(&h);
            ok
        })
    });
    c.bench_function("forward_dynamics_korayem", |b| {
        b.iter(|| {
            let s = next();
            arm.forward_dynamics(&s.q, &s.qd, &s.tau, None)
        })
    });
    c.bench_function("lagrange_terms_korayem", |b| b.iter(|| arm.lagrange_terms(&next().q)));
}

criterion_group!(benches, bench);
criterion_main!(benches);
