//! Dynamics benchmarks for the 6-DOF Korayem arm (goals of issue 5: recursive Newton-Euler
//! under 400 ns, mass matrix under 250 ns; Pinocchio takes about 850 ns and 460 ns).

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;

fn arm() -> serial_arm_dh::dynamics::DynamicChain<6> {
    serial_arm_dh::korayem::anthropometry::korayem_dynamic_chain(
        &serial_arm_dh::korayem::anthropometry::BodyParams::default(),
    )
    .unwrap_or_else(|e| panic!("Korayem arm: {e}"))
}

fn bench(c: &mut Criterion) {
    let arm = arm();
    let q = SVector::<f64, 6>::from_column_slice(&[0.1, -0.2, -0.5, -1.4, 1.7, 0.9]);
    let qd = SVector::<f64, 6>::from_column_slice(&[0.5, -0.3, 0.8, 1.1, -0.7, 1.3]);
    let qdd = SVector::<f64, 6>::from_column_slice(&[2.0, 1.0, -3.0, 0.5, 4.0, -1.0]);
    let tau = arm.inverse_dynamics(&q, &qd, &qdd, None).unwrap_or_else(|e| panic!("{e}"));
    // Calibration of the machine's load: six libm sine/cosine pairs (issue 5 quotes ~97 ns).
    c.bench_function("libm_six_sin_cos", |b| {
        b.iter(|| {
            let x = black_box(&q);
            let mut acc = 0.0;
            for i in 0..6 {
                let (s, co) = x[i].sin_cos();
                acc += s * co;
            }
            acc
        })
    });
    c.bench_function("rnea_korayem", |b| {
        b.iter(|| arm.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd), None))
    });
    c.bench_function("crba_mass_matrix_korayem", |b| b.iter(|| arm.mass_matrix(black_box(&q))));
    c.bench_function("forward_dynamics_korayem", |b| {
        b.iter(|| arm.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau), None))
    });
    c.bench_function("lagrange_terms_korayem", |b| b.iter(|| arm.lagrange_terms(black_box(&q))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
