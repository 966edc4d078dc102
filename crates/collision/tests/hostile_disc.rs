//! Hostile inputs for the public entry points of `collision::disc`: no panic, no non-finite
//! `Ok`, no call over a second.

use collision::disc::{Disc, segment_disc_lower_bound, try_point_disc, try_segment_disc};
use nalgebra::Vector3;
use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    array::<3, _>(hostile_in(-2.0, 2.0)).prop_map(Vector3::from)
}

fn disc() -> impl Strategy<Value = Disc> {
    (array::<3, _>(hostile_in(-1.0, 1.0)), array::<3, _>(hostile_in(-1.0, 1.0)), hostile_in(0.0, 2.0))
        .prop_filter_map("a valid disc", |(c, n, r)| Disc::new(Vector3::from(c), Vector3::from(n), r).ok())
}

#[test]
fn disc_distances() {
    check("Disc::new", (v3(), v3(), hostile_f64()), |(c, n, r)| {
        Outcome::of(Disc::new(c, n, r).map(|d| (d.centre(), d.normal(), d.radius())))
    });
    check("try_point_disc", (v3(), disc()), |(p, d)| Outcome::of(try_point_disc(&p, &d)));
    check("try_segment_disc", (v3(), v3(), disc()), |(a, b, d)| Outcome::of(try_segment_disc(&a, &b, &d)));
    // Unchecked like `segment_disc`: total for finite input (a non-finite input is refused).
    check("segment_disc_lower_bound", (v3(), v3(), disc()), |(a, b, d)| {
        if a.iter().chain(b.iter()).all(|v| v.is_finite()) {
            Outcome::ok(segment_disc_lower_bound(&a, &b, &d))
        } else {
            Outcome::Err
        }
    });
}
