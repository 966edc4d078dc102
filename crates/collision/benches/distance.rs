//! Nanoseconds per query: the closed-form segment distance (Lenarčič et al. Eqs. 25-29) and, for
//! comparison, parry3d's segment-segment and capsule-capsule distances.

use std::hint::black_box;

use collision::{Shape, point_segment, segment_segment};
use criterion::{Criterion, criterion_group, criterion_main};
use kin_core::so3::SplitMix64;
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Segment};

/// 1024 seeded random segment pairs in the unit cube, cycled through so no branch is predicted
/// from a single repeated input.
fn pairs() -> Vec<[Vector3<f64>; 4]> {
    let mut g = SplitMix64::new(11);
    let mut v = || Vector3::new(g.next_f64(), g.next_f64(), g.next_f64());
    (0..1024).map(|_| [v(), v(), v(), v()]).collect()
}

fn bench(c: &mut Criterion) {
    let pairs = pairs();
    let mut i = 0usize;
    // What the loop itself costs (fetching a pair through black_box), to subtract from the others.
    c.bench_function("baseline: fetch a pair", |b| {
        b.iter(|| {
            let p = &pairs[i & 1023];
            i += 1;
            black_box(black_box(p)[3])
        })
    });
    c.bench_function("segment_segment closed form", |b| {
        b.iter(|| {
            let [a0, a1, b0, b1] = &pairs[i & 1023];
            i += 1;
            black_box(segment_segment(black_box(a0), black_box(a1), black_box(b0), black_box(b1)))
        })
    });
    c.bench_function("point_segment closed form", |b| {
        b.iter(|| {
            let [a0, _, b0, b1] = &pairs[i & 1023];
            i += 1;
            black_box(point_segment(black_box(a0), black_box(b0), black_box(b1)))
        })
    });
    let id = Isometry3::identity();
    c.bench_function("segment_segment parry3d", |b| {
        b.iter(|| {
            let [a0, a1, b0, b1] = &pairs[i & 1023];
            i += 1;
            let sa = Segment::new(Point3::from(*a0), Point3::from(*a1));
            let sb = Segment::new(Point3::from(*b0), Point3::from(*b1));
            black_box(query::distance(&id, black_box(&sa), &id, black_box(&sb)).unwrap_or(f64::NAN))
        })
    });
    c.bench_function("capsule_capsule parry3d", |b| {
        b.iter(|| {
            let [a0, a1, b0, b1] = &pairs[i & 1023];
            i += 1;
            let ca = Capsule::new(Point3::from(*a0), Point3::from(*a1), 0.02);
            let cb = Capsule::new(Point3::from(*b0), Point3::from(*b1), 0.02);
            black_box(query::distance(&id, black_box(&ca), &id, black_box(&cb)).unwrap_or(f64::NAN))
        })
    });
    let caps: Vec<[Shape; 2]> = pairs
        .iter()
        .filter_map(|[a0, a1, b0, b1]| {
            Some([Shape::capsule(*a0, *a1, 0.02).ok()?, Shape::capsule(*b0, *b1, 0.02).ok()?])
        })
        .collect();
    c.bench_function("capsule_capsule collision::query::distance (closed form)", |b| {
        b.iter(|| {
            let [ca, cb] = &caps[i % caps.len()];
            i += 1;
            black_box(collision::query::distance(&id, black_box(ca), &id, black_box(cb)).unwrap_or(f64::NAN))
        })
    });
    let torso = Shape::elliptic_cylinder(0.15, 0.10, 0.30).expect("valid torso dimensions");
    c.bench_function("capsule_elliptic_cylinder collision::query::distance (exact)", |b| {
        b.iter(|| {
            let [ca, _] = &caps[i % caps.len()];
            i += 1;
            black_box(
                collision::query::distance(&id, black_box(ca), &id, black_box(&torso)).unwrap_or(f64::NAN),
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
