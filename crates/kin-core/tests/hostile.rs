//! Hostile inputs against every public entry point of kin-core: no panic, no hang, and `Ok`
//! (or a returned value, for the total functions) always finite. Functions that return a plain
//! value are total for finite input (NaN in gives NaN out, documented): their checks feed
//! finite values and count a non-finite input as a refused case.

use kin_core::dh::{DhConvention, DhParams};
use kin_core::lm::{self, Bounds, LeastSquares, LmParams};
use kin_core::rotation::{self, EulerXyz, EulerZyx};
use kin_core::so3::{self, So3Grid};
use kin_core::spherical::{ThreeLegSpherical, TrackParams};
use kin_core::{angle, poly};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};

/// Finite and at most 1e6 in magnitude: the domain of the total functions.
fn ordinary(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite() && v.abs() <= 1e6)
}

fn total<T: test_support::Numbers>(inputs: &[f64], f: impl FnOnce() -> T) -> Outcome {
    if ordinary(inputs) { Outcome::ok(f()) } else { Outcome::Err }
}

#[test]
fn angles() {
    check("wrap_to_pi", hostile_in(-1e6, 1e6), |x| total(&[x], || angle::wrap_to_pi(x)));
    check("angle_distance", array::<2, _>(hostile_in(-1e6, 1e6)), |[a, b]| {
        total(&[a, b], || angle::angle_distance(a, b))
    });
    check("deg_to_rad", hostile_in(-1e6, 1e6), |x| total(&[x], || angle::deg_to_rad(x)));
}

#[test]
fn rotations() {
    check("lenarcic_platform", array::<3, _>(hostile_in(-10.0, 10.0)), |[a, b, c]| {
        total(&[a, b, c], || rotation::lenarcic_platform(a, b, c))
    });
    check("zyx", array::<3, _>(hostile_in(-10.0, 10.0)), |[a, b, c]| {
        total(&[a, b, c], || rotation::zyx(a, b, c))
    });
    check("EulerXyz::from_rotation", array::<3, _>(hostile_in(-10.0, 10.0)), |[a, b, c]| {
        total(&[a, b, c], || {
            let e = EulerXyz::from_rotation(&rotation::lenarcic_platform(a, b, c));
            [e.x, e.y, e.z]
        })
    });
    check("EulerZyx::from_rotation", array::<3, _>(hostile_in(-10.0, 10.0)), |[a, b, c]| {
        total(&[a, b, c], || {
            let e = EulerZyx::from_rotation(&rotation::zyx(a, b, c));
            [e.z, e.y, e.x]
        })
    });
    check("rotation_angle", array::<3, _>(hostile_in(-10.0, 10.0)), |[a, b, c]| {
        total(&[a, b, c], || rotation::rotation_angle(&rotation::zyx(a, b, c)))
    });
    check("within_angle", array::<4, _>(hostile_in(-10.0, 10.0)), |[a, b, c, al]| {
        total(&[a, b, c, al], || {
            f64::from(u8::from(rotation::within_angle(&rotation::zyx(a, b, c), al.sin_cos())))
        })
    });
    check("trig::acos", hostile_in(-1.0, 1.0), |x| {
        if x.abs() <= 1.0 { Outcome::ok(kin_core::trig::acos(x)) } else { Outcome::Err }
    });
    check("rotation_distance", array::<6, _>(hostile_in(-10.0, 10.0)), |v| {
        total(&v, || {
            rotation::rotation_distance(&rotation::zyx(v[0], v[1], v[2]), &rotation::zyx(v[3], v[4], v[5]))
        })
    });
}

#[test]
fn dh_links() {
    check("DhParams::transform", array::<4, _>(hostile_in(-100.0, 100.0)), |[a, al, d, th]| {
        total(&[a, al, d, th], || {
            let p = DhParams::new(a, al, d, th);
            (p.transform(DhConvention::Standard), p.transform(DhConvention::Modified))
        })
    });
}

#[test]
fn so3_sampling() {
    let counts = (0usize..70, 0usize..70, 0usize..70);
    check("So3Grid::new", counts, |(a, b, c)| Outcome::of(So3Grid::new(a, b, c).map(|g| g.len())));
    check("So3Grid::new (huge)", (any::<usize>(), any::<usize>(), any::<usize>()), |(a, b, c)| {
        Outcome::of(So3Grid::new(a, b, c).map(|g| g.len()))
    });
    check("So3Grid::with_about", any::<usize>(), |n| Outcome::of(So3Grid::with_about(n).map(|g| g.len())));
    let g = So3Grid::new(6, 3, 6).unwrap();
    check("So3Grid::sample", any::<usize>(), |i| Outcome::ok((g.sample(i).rotation, g.sample(i).weight)));
    check("So3Grid::table", (any::<usize>(), any::<usize>(), any::<usize>()), |(a, b, c)| {
        Outcome::of(
            So3Grid::new(a % 5000 + 1, b % 5000 + 1, c % 5000 + 1)
                .and_then(|g| g.table())
                .map(|t| t.grid().len()),
        )
    });
    let t = g.table().unwrap();
    check("So3GridTable::sample", any::<usize>(), |i| {
        Outcome::ok((t.sample(i).rotation, t.sample(i).weight))
    });
    check("random_rotation", (any::<u64>(), any::<u64>()), |(s, i)| Outcome::ok(so3::random_rotation(s, i)));
    check("super_fibonacci", (any::<usize>(), any::<usize>()), |(i, n)| {
        let w = so3::super_fibonacci(i, n);
        Outcome::ok((w.rotation, w.weight))
    });
    check("fraction_within_angle", hostile_in(-10.0, 10.0), |a| {
        total(&[a], || so3::fraction_within_angle(a))
    });
}

#[test]
fn polynomial_roots() {
    let coeffs = proptest::collection::vec(hostile_in(-10.0, 10.0), 0..12);
    check("poly::roots", coeffs, |c| {
        Outcome::of(
            poly::roots(&c).map(|r| r.as_slice().iter().flat_map(|z| [z.re, z.im]).collect::<Vec<_>>()),
        )
    });
}

struct Shifted(SVector<f64, 2>);

impl LeastSquares<2, 2> for Shifted {
    fn residual(&self, x: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(x[0] - self.0[0], (x[1] - self.0[1]) * (1.0 + x[0] * x[0]))
    }
}

#[test]
fn levenberg_marquardt() {
    check("Bounds::new", array::<4, _>(hostile_f64()), |[a, b, c, d]| {
        Outcome::of(Bounds::new(SVector::<f64, 2>::new(a, b), SVector::<f64, 2>::new(c, d)).map(|_| ()))
    });
    check("lm::solve", array::<4, _>(hostile_in(-5.0, 5.0)), |[t0, t1, x0, x1]| {
        let b = Bounds::new(SVector::<f64, 2>::repeat(-10.0), SVector::<f64, 2>::repeat(10.0)).unwrap();
        let r = lm::solve(
            &Shifted(SVector::<f64, 2>::new(t0, t1)),
            &SVector::<f64, 2>::new(x0, x1),
            &b,
            &LmParams::default(),
        );
        Outcome::of(r.map(|rep| rep.x))
    });
}

fn wrist() -> ThreeLegSpherical {
    ThreeLegSpherical::new(
        [Vector3::new(1.0, 0.0, -1.0), Vector3::new(-0.5, 0.9, -1.1), Vector3::new(-0.6, -0.8, -0.9)],
        [Vector3::new(0.5, 0.1, 0.3), Vector3::new(-0.3, 0.4, 0.35), Vector3::new(-0.2, -0.5, 0.25)],
    )
    .unwrap()
}

#[test]
fn spherical_wrist() {
    check("ThreeLegSpherical::new", array::<18, _>(hostile_in(-2.0, 2.0)), |v| {
        let p = |k: usize| Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
        Outcome::of(
            ThreeLegSpherical::new([p(0), p(1), p(2)], [p(3), p(4), p(5)])
                .map(|w| w.lengths(&nalgebra::Rotation3::identity())),
        )
    });
    let w = wrist();
    check("ThreeLegSpherical::solve_all", array::<3, _>(hostile_in(0.0, 3.0)), |l| {
        Outcome::of(w.solve_all(l).map(|a| {
            let mut v: Vec<f64> = a
                .as_slice()
                .iter()
                .flat_map(|s| s.rotation.matrix().iter().copied().collect::<Vec<_>>())
                .collect();
            v.extend(a.univariate);
            v
        }))
    });
    check(
        "ThreeLegSpherical::track",
        (array::<3, _>(hostile_in(0.5, 2.5)), array::<3, _>(hostile_in(-3.0, 3.0)), hostile_in(0.0, 1e-6)),
        |(l, a, tol)| {
            let prev = if ordinary(&a) {
                rotation::zyx(a[0], a[1], a[2])
            } else {
                nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::repeat(a[0]))
            };
            let params = TrackParams { tol, ..TrackParams::default() };
            Outcome::of(
                w.track(l, &prev, &params).map(|s| (s.rotation, s.residual, (s.step_angle, s.conditioning))),
            )
        },
    );
}
