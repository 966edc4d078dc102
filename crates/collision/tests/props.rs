//! Property tests: the closed form's invariants on arbitrary segments, and "bad input never
//! panics" for every checked entry point (segments, shapes, poses, descriptions).

use collision::{Shape, point_segment, query, segment_segment, try_point_segment, try_segment_segment};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f64> {
    -2.0..2.0f64
}

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Any f64 at all, NaN and infinities included, with ordinary values often enough.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e-300),
        1 => any::<f64>(),
    ]
}

fn wild_point() -> impl Strategy<Value = Vector3<f64>> {
    (wild(), wild(), wild()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Segments that are often degenerate: a second end equal to the first, or parallel to the other.
fn segment_pair() -> impl Strategy<Value = [Vector3<f64>; 4]> {
    (point(), point(), point(), point(), 0..4u8, -1.5..1.5f64).prop_map(
        |(a0, a1, b0, b1, kind, k)| match kind {
            0 => [a0, a1, b0, b1],
            1 => [a0, a0, b0, b1],
            2 => [a0, a1, b0, b0 + (a1 - a0) * k],
            _ => [a0, a1, a0 + (a1 - a0) * k, b1],
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn closest_points_are_on_the_segments_and_optimal(p in segment_pair()) {
        let [a0, a1, b0, b1] = p;
        let d = segment_segment(&a0, &a1, &b0, &b1);
        prop_assert!((0.0..=1.0).contains(&d.s) && (0.0..=1.0).contains(&d.t));
        prop_assert!((d.point_on_a - (a0 + (a1 - a0) * d.s)).norm() == 0.0);
        prop_assert!((d.point_on_b - (b0 + (b1 - b0) * d.t)).norm() == 0.0);
        // no endpoint-to-segment distance beats it (they are feasible pairs)
        for (p, s0, s1) in [(&a0, &b0, &b1), (&a1, &b0, &b1), (&b0, &a0, &a1), (&b1, &a0, &a1)] {
            prop_assert!(d.distance <= point_segment(p, s0, s1).distance + 1e-14);
        }
        // symmetric in the two segments and in each segment's direction
        prop_assert!((d.distance - segment_segment(&b0, &b1, &a0, &a1).distance).abs() < 1e-14);
        prop_assert!((d.distance - segment_segment(&a1, &a0, &b1, &b0).distance).abs() < 1e-14);
        // invariant under a rigid motion
        let m = Isometry3::from_parts(Translation3::new(0.3, -1.0, 2.0), UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1));
        let t = |v: &Vector3<f64>| m.transform_point(&(*v).into()).coords;
        let moved = segment_segment(&t(&a0), &t(&a1), &t(&b0), &t(&b1));
        prop_assert!((d.distance - moved.distance).abs() < 1e-13);
    }

    #[test]
    fn point_segment_foot_is_orthogonal_or_an_end(p in point(), b0 in point(), b1 in point()) {
        let d = point_segment(&p, &b0, &b1);
        prop_assert!((0.0..=1.0).contains(&d.t));
        let db = b1 - b0;
        if d.t > 0.0 && d.t < 1.0 {
            prop_assert!((p - d.closest).dot(&db).abs() < 1e-12 * (1.0 + db.norm_squared()));
        }
        prop_assert!(d.distance <= (p - b0).norm() + 1e-15 && d.distance <= (p - b1).norm() + 1e-15);
    }

    #[test]
    fn unchecked_closed_forms_never_panic(a0 in wild_point(), a1 in wild_point(), b0 in wild_point(), b1 in wild_point()) {
        let d = segment_segment(&a0, &a1, &b0, &b1);
        let finite = [a0, a1, b0, b1].iter().all(|v| v.iter().all(|x| x.is_finite()));
        if !finite {
            prop_assert!(try_segment_segment(&a0, &a1, &b0, &b1).is_err());
        }
        let _ = (d, point_segment(&a0, &b0, &b1), try_point_segment(&a0, &b0, &b1));
    }

    #[test]
    fn shape_queries_never_panic(
        r in wild(), h in wild(), t in wild_point(), q in (wild(), wild(), wild(), wild()),
    ) {
        let shapes = [
            Shape::ball(r), Shape::cylinder(h, r), Shape::elliptic_cylinder(r, 0.1, h),
            Shape::capsule(Vector3::zeros(), t, r), Shape::cuboid(Vector3::new(r, h, 0.1)),
            Shape::convex_hull(&[t, Vector3::zeros(), Vector3::x()]),
        ];
        let rot = UnitQuaternion::new_unchecked(Quaternion::new(q.0, q.1, q.2, q.3));
        let pose = Isometry3::from_parts(Translation3::from(t), rot);
        let torso = Shape::elliptic_cylinder(0.15, 0.1, 0.3).unwrap();
        for s in shapes.iter().flatten() {
            let d = query::distance(&Isometry3::identity(), &torso, &pose, s);
            if let Ok(d) = d {
                prop_assert!(d.is_finite() && d >= 0.0);
            }
            let _ = query::proximity(&pose, s, &Isometry3::identity(), &torso);
        }
    }
}
