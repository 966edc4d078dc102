//! Hostile inputs against every public entry point of collision (those of this crate's
//! segment, shape and query modules; `BodyModel` has its own): no panic, no hang, and `Ok` (or
//! the returned value, for the total closed forms) always finite. The closed forms
//! (`segment_segment`, `PreparedSegment`, `point_segment`, `line_line_parameters`, the
//! `EllipticCylinder` foot points) are total for coordinates within `MAX_COORDINATE` (NaN in
//! gives NaN out): their checks feed such coordinates and count others as refused.

use collision::{
    EllipticCylinder, MAX_COORDINATE, PreparedSegment, Shape, line_line_parameters, point_segment, query,
    segment_segment, try_point_segment, try_segment_segment,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use test_support::{Outcome, array, check, hostile_in};

fn v(a: &[f64]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn in_domain(x: &[f64]) -> bool {
    x.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE)
}

fn coords<const N: usize>() -> impl proptest::strategy::Strategy<Value = [f64; N]> {
    array::<N, _>(hostile_in(-3.0, 3.0))
}

#[test]
fn segments() {
    check("try_segment_segment", coords::<12>(), |c| {
        Outcome::of(
            try_segment_segment(&v(&c[0..]), &v(&c[3..]), &v(&c[6..]), &v(&c[9..]))
                .map(|d| [d.distance, d.s, d.t]),
        )
    });
    check("try_point_segment", coords::<9>(), |c| {
        Outcome::of(try_point_segment(&v(&c[0..]), &v(&c[3..]), &v(&c[6..])).map(|d| [d.distance, d.t]))
    });
    check("segment_segment", coords::<12>(), |c| {
        if !in_domain(&c) {
            return Outcome::Err;
        }
        let d = segment_segment(&v(&c[0..]), &v(&c[3..]), &v(&c[6..]), &v(&c[9..]));
        Outcome::ok([d.distance, d.s, d.t])
    });
    check("PreparedSegment::try_new + distance_to", coords::<12>(), |c| {
        Outcome::of(PreparedSegment::try_new(&v(&c[0..]), &v(&c[3..])).and_then(|a| {
            let d = a.distance_to(&PreparedSegment::try_new(&v(&c[6..]), &v(&c[9..]))?);
            Ok([d.distance, d.s, d.t])
        }))
    });
    check("PreparedSegment::new + distance_to", coords::<12>(), |c| {
        if !in_domain(&c) {
            return Outcome::Err;
        }
        let a = PreparedSegment::new(&v(&c[0..]), &v(&c[3..]));
        let d = a.distance_to(&PreparedSegment::new(&v(&c[6..]), &v(&c[9..])));
        Outcome::ok([d.distance, d.s, d.t])
    });
    check("point_segment", coords::<9>(), |c| {
        if !in_domain(&c) {
            return Outcome::Err;
        }
        let d = point_segment(&v(&c[0..]), &v(&c[3..]), &v(&c[6..]));
        Outcome::ok([d.distance, d.t])
    });
    check("line_line_parameters", coords::<12>(), |c| {
        if !in_domain(&c) {
            return Outcome::Err;
        }
        Outcome::ok(line_line_parameters(&v(&c[0..]), &v(&c[3..]), &v(&c[6..]), &v(&c[9..])))
    });
}

#[test]
fn shapes() {
    check("Shape::ball", hostile_in(0.0, 2.0), |r| Outcome::of(Shape::ball(r).map(|_| ())));
    check("Shape::capsule", coords::<7>(), |c| {
        Outcome::of(Shape::capsule(v(&c[0..]), v(&c[3..]), c[6]).map(|_| ()))
    });
    check("Shape::cylinder", coords::<2>(), |[h, r]| Outcome::of(Shape::cylinder(h, r).map(|_| ())));
    check("Shape::cuboid", coords::<3>(), |c| Outcome::of(Shape::cuboid(v(&c)).map(|_| ())));
    check("Shape::convex_hull", coords::<12>(), |c| {
        let pts: Vec<_> = c.chunks(3).map(v).collect();
        Outcome::of(Shape::convex_hull(&pts).map(|_| ()))
    });
    check("EllipticCylinder::new", coords::<3>(), |[a, b, h]| {
        Outcome::of(
            EllipticCylinder::new(a, b, h).map(|e| [e.semi_axis_x(), e.semi_axis_y(), e.half_height()]),
        )
    });
    check("Shape::elliptic_cylinder", coords::<3>(), |[a, b, h]| {
        Outcome::of(Shape::elliptic_cylinder(a, b, h).map(|_| ()))
    });
}

#[test]
fn elliptic_cylinder_feet() {
    check("EllipticCylinder::closest_point", coords::<6>(), |c| {
        let Ok(e) = EllipticCylinder::new(c[0], c[1], c[2]) else { return Outcome::Err };
        if !in_domain(&c) {
            return Outcome::Err;
        }
        Outcome::ok((e.closest_point(&v(&c[3..])), e.distance_to_point(&v(&c[3..]))))
    });
    check("EllipticCylinder::closest_to_segment", coords::<9>(), |c| {
        let Ok(e) = EllipticCylinder::new(c[0], c[1], c[2]) else { return Outcome::Err };
        if !in_domain(&c) {
            return Outcome::Err;
        }
        Outcome::ok(e.closest_to_segment(&v(&c[3..]), &v(&c[6..])))
    });
}

fn pose(c: &[f64]) -> Isometry3<f64> {
    let q = UnitQuaternion::new_unchecked(Quaternion::new(c[3], c[4], c[5], c[6]));
    let q = if (q.norm() - 1.0).abs() < 1e-3 || !q.norm().is_finite() {
        q
    } else {
        UnitQuaternion::new_normalize(*q.quaternion())
    };
    Isometry3::from_parts(Translation3::new(c[0], c[1], c[2]), q)
}

#[test]
fn queries() {
    let shapes = [
        Shape::ball(0.1).unwrap(),
        Shape::capsule(Vector3::zeros(), Vector3::x(), 0.05).unwrap(),
        Shape::cuboid(Vector3::new(0.1, 0.2, 0.3)).unwrap(),
        Shape::elliptic_cylinder(0.15, 0.1, 0.3).unwrap(),
        Shape::cylinder(0.2, 0.1).unwrap(),
    ];
    let k = shapes.len();
    let strategy = || (coords::<14>(), 0..k, 0..k);
    check("query::distance", strategy(), |(c, i, j)| {
        Outcome::of(query::distance(&pose(&c[..7]), &shapes[i], &pose(&c[7..]), &shapes[j]))
    });
    check("query::in_contact", strategy(), |(c, i, j)| {
        Outcome::of(query::in_contact(&pose(&c[..7]), &shapes[i], &pose(&c[7..]), &shapes[j]))
    });
    check("query::proximity", strategy(), |(c, i, j)| {
        Outcome::of(
            query::proximity(&pose(&c[..7]), &shapes[i], &pose(&c[7..]), &shapes[j])
                .map(|p| (p.distance, p.closest_points.map(|(a, b)| [a, b]))),
        )
    });
    check("query::swept_segment_signed_distance", strategy(), |(c, i, j)| {
        match query::swept_segment_signed_distance(&pose(&c[..7]), &shapes[i], &pose(&c[7..]), &shapes[j]) {
            Some(d) => Outcome::ok(d),
            None => Outcome::Err,
        }
    });
}
