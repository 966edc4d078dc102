//! Hostile inputs for the public entry points of `collision::disc`, `collision::body` and
//! `collision::description`: no panic, no non-finite `Ok`, no call over a second.

use collision::disc::{Disc, try_point_disc, try_segment_disc};
use collision::{BodyModel, BodyModelSpec, BodySpec, FramePointSpec, OffsetSpec, ShapeSpec};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    array::<3, _>(hostile_in(-2.0, 2.0)).prop_map(Vector3::from)
}

fn disc() -> impl Strategy<Value = Disc> {
    (array::<3, _>(hostile_in(-1.0, 1.0)), array::<3, _>(hostile_in(-1.0, 1.0)), hostile_in(0.0, 2.0))
        .prop_filter_map("a valid disc", |(c, n, r)| Disc::new(Vector3::from(c), Vector3::from(n), r).ok())
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    (array::<3, _>(hostile_in(-1.0, 1.0)), array::<4, _>(hostile_in(-1.0, 1.0)), any::<bool>()).prop_map(
        |(t, q, unit)| {
            let q = Quaternion::new(q[0], q[1], q[2], q[3]);
            let r = if unit { UnitQuaternion::from_quaternion(q) } else { UnitQuaternion::new_unchecked(q) };
            Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), r)
        },
    )
}

/// A two-frame model: a strut of hostile radius and end, a rigid shape of hostile size.
fn spec() -> impl Strategy<Value = BodyModelSpec> {
    (
        hostile_in(0.0, 0.1),
        array::<3, _>(hostile_in(-1.0, 1.0)),
        0usize..6,
        array::<3, _>(hostile_in(0.0, 0.5)),
        hostile_in(0.0, 0.1),
    )
        .prop_map(|(radius, end, kind, size, clearance)| {
            let shape = match kind {
                0 => ShapeSpec::Ball { radius: size[0] },
                1 => ShapeSpec::Capsule { a: [0.0; 3], b: size, radius: size[1] },
                2 => ShapeSpec::Cylinder { half_height: size[0], radius: size[1] },
                3 => ShapeSpec::Cuboid { half_extents: size },
                4 => ShapeSpec::ConvexHull {
                    points: vec![[0.0; 3], size, [size[1], 0.0, size[2]], [0.0, size[0], 0.1]],
                },
                _ => ShapeSpec::EllipticCylinder {
                    semi_axis_x: size[0],
                    semi_axis_y: size[1],
                    half_height: size[2],
                },
            };
            BodyModelSpec {
                frames: vec!["base".into(), "arm".into()],
                clearance,
                bodies: vec![
                    BodySpec::Strut {
                        name: "upper".into(),
                        radius,
                        from: FramePointSpec { frame: "base".into(), point: [0.0; 3] },
                        to: FramePointSpec { frame: "arm".into(), point: end },
                    },
                    BodySpec::Rigid {
                        name: "torso".into(),
                        frame: "base".into(),
                        offset: OffsetSpec {
                            translation: [0.0, -0.3, 0.0],
                            rotation_scaled_axis_rad: [0.0; 3],
                        },
                        shape,
                    },
                ],
                ignore: vec![],
                clearances: vec![],
            }
        })
}

#[test]
fn disc_distances() {
    check("Disc::new", (v3(), v3(), hostile_f64()), |(c, n, r)| {
        Outcome::of(Disc::new(c, n, r).map(|d| (d.centre(), d.normal(), d.radius())))
    });
    check("try_point_disc", (v3(), disc()), |(p, d)| Outcome::of(try_point_disc(&p, &d)));
    check("try_segment_disc", (v3(), v3(), disc()), |(a, b, d)| Outcome::of(try_segment_disc(&a, &b, &d)));
}

fn queries() -> impl Strategy<Value = (BodyModelSpec, Isometry3<f64>, Isometry3<f64>, f64)> {
    (spec(), pose(), pose(), hostile_in(0.0, 0.1))
}

#[test]
fn body_model() {
    check("BodyModel::from_spec", spec(), |s| Outcome::of(BodyModel::from_spec(&s).map(|m| m.pairs().len())));
    check(
        "OffsetSpec::isometry",
        (array::<3, _>(hostile_f64()), array::<3, _>(hostile_in(-4.0, 4.0))),
        |(t, r)| Outcome::of(OffsetSpec { translation: t, rotation_scaled_axis_rad: r }.isometry("b")),
    );
    check("ShapeSpec::build", array::<3, _>(hostile_in(-0.5, 0.5)), |s| {
        Outcome::of(
            ShapeSpec::EllipticCylinder { semi_axis_x: s[0], semi_axis_y: s[1], half_height: s[2] }
                .build("b")
                .map(|_| ()),
        )
    });
    check("BodyModel::min_distance", queries(), |(s, p, q, _)| match BodyModel::from_spec(&s) {
        Ok(m) => Outcome::of(m.min_distance(&[p, q]).map(|d| d.map(|d| d.distance))),
        Err(_) => Outcome::Err,
    });
    check("BodyModel::pair_distances", queries(), |(s, p, q, _)| match BodyModel::from_spec(&s) {
        Ok(m) => {
            Outcome::of(m.pair_distances(&[p, q]).map(|v| v.iter().map(|d| d.distance).collect::<Vec<_>>()))
        }
        Err(_) => Outcome::Err,
    });
    check("BodyModel::is_collision_free", queries(), |(s, p, q, c)| match BodyModel::from_spec(&s) {
        Ok(m) => Outcome::of(m.is_collision_free(&[p, q], c)),
        Err(_) => Outcome::Err,
    });
    check("BodyModel::meets_clearances", queries(), |(s, p, q, _)| match BodyModel::from_spec(&s) {
        Ok(m) => Outcome::of(m.meets_clearances(&[p, q])),
        Err(_) => Outcome::Err,
    });
    check("BodyModel::proximity", (queries(), 0usize..3), |((s, p, q, _), b)| {
        match BodyModel::from_spec(&s) {
            Ok(m) => Outcome::of(m.proximity(&[p, q], 0, b).map(|x| {
                let mut v = vec![x.distance];
                if let Some((a, b)) = x.closest_points {
                    v.extend(a.iter().chain(b.iter()));
                }
                v
            })),
            Err(_) => Outcome::Err,
        }
    });
}
