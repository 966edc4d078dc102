//! The largest tilt of the arm axis inside the dexterity space, refined by a local search from
//! the best Monte Carlo sample (Algorithm 1 gives only a lower bound).
//!
//! The tilt depends only on the arm axis `R e_z`, so a rotation is written as the swing-twist
//! `R = Rot(n(az), t) Rz(τ)` ([`crate::dexterity::swing_twist`]). For an azimuth `az` and a
//! twist `τ`, its boundary tilt is the largest `t` reached *continuously* from the current tilt (march
//! out in steps of 0.005 rad, then 60 bisections: the exit to 1e-15 rad); a compass search on
//! `(az, τ)` maximises it, halving its step from 0.05 rad to 1e-10 rad. The result is a local
//! maximum of the tilt over 𝒟 next to the best sample (to 1e-4 rad, checked by perturbation in
//! the tests: the maximum sits on a narrow ridge), at least the sample's tilt; its pose is
//! returned with it (a stroke end is active there). Where two stroke limits meet the maximum lies on a ridge, so a
//! random-direction polish in a shrinking ball ends the search.

use core::f64::consts::PI;

use nalgebra::Rotation3;

use crate::dexterity::{swing_twist_unchecked, tilt_unchecked};
use crate::error::{Result, check_rotation};
use crate::shoulder::Shoulder;

/// A refined largest tilt and the pose attaining it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxTilt {
    /// The tilt (rad).
    pub tilt: f64,
    /// Azimuth of the arm axis (rad).
    pub azimuth: f64,
    /// Twist about the arm's own axis (rad).
    pub twist: f64,
    /// The rotation `R_e^s` (in stroke).
    pub rotation: Rotation3<f64>,
}

/// The largest tilt reached continuously from `from` at fixed azimuth and twist, or `None`
/// when the pose at `from` is outside 𝒟.
fn boundary(shoulder: &Shoulder, az: f64, tw: f64, from: f64) -> Option<f64> {
    let inside = |t: f64| shoulder.in_stroke(&swing_twist_unchecked(az, t, tw));
    if !inside(from) {
        return None;
    }
    let (mut lo, mut hi) = (from, from);
    while hi < PI {
        hi = (hi + 0.005).min(PI);
        if !inside(hi) {
            break;
        }
        lo = hi;
    }
    if lo >= PI {
        return Some(PI);
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if inside(mid) { lo = mid } else { hi = mid }
    }
    Some(lo)
}

/// Refines the largest tilt from a rotation inside 𝒟 (the best sample of
/// [`crate::dexterity::dexterity`]).
///
/// Errors: `start` not a rotation, or not inside 𝒟 ([`crate::error::ArmError::OutOfStroke`]).
pub fn refine(shoulder: &Shoulder, start: &Rotation3<f64>) -> Result<MaxTilt> {
    check_rotation("start rotation matrix entries", start)?;
    shoulder.lengths_checked(start)?;
    let m = start.matrix();
    let t0 = tilt_unchecked(start);
    let az0 = m[(1, 2)].atan2(m[(0, 2)]);
    let swing = swing_twist_unchecked(az0, t0, 0.0);
    let tw_m = swing.matrix().transpose() * m;
    let tw0 = tw_m[(1, 0)].atan2(tw_m[(0, 0)]);
    // The swing-twist of `start` reproduces it up to rounding; step back a little so that the
    // march starts inside.
    let from = |t: f64| (t - 1e-9).max(0.0);
    let (mut az, mut tw) = (az0, tw0);
    let mut best = boundary(shoulder, az, tw, from(t0)).unwrap_or(t0).max(t0);
    let mut h = 0.05;
    while h > 1e-10 {
        let mut moved = false;
        for (da, dt) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
            if let Some(t) = boundary(shoulder, az + da, tw + dt, from(best))
                && t > best
            {
                (az, tw, best, moved) = (az + da, tw + dt, t, true);
                break;
            }
        }
        if !moved {
            h *= 0.5;
        }
    }
    let rotation = polish(shoulder, swing_twist_unchecked(az, best, tw));
    let m = rotation.matrix();
    let azimuth = m[(1, 2)].atan2(m[(0, 2)]);
    let tilt = tilt_unchecked(&rotation);
    let tw_m = swing_twist_unchecked(azimuth, tilt, 0.0).matrix().transpose() * m;
    let twist = tw_m[(1, 0)].atan2(tw_m[(0, 0)]);
    Ok(MaxTilt { tilt, azimuth, twist, rotation })
}

/// Where two stroke limits meet, the tilt's maximum sits on a ridge that axis-aligned compass
/// moves cannot climb: random rotations `R Rzyx(δ)` in a ball shrinking from 1e-2 to 1e-10 rad
/// (4000 tries per radius, a fixed seed), accepting any in-stroke pose that tilts further.
fn polish(shoulder: &Shoulder, mut r: Rotation3<f64>) -> Rotation3<f64> {
    let mut rng = kin_core::so3::SplitMix64::new(0x5eed);
    let mut best = tilt_unchecked(&r);
    let mut radius = 1e-2;
    while radius > 1e-10 {
        let mut improved = false;
        for _ in 0..4000 {
            let mut e = [0.0; 3];
            for x in &mut e {
                *x = (2.0 * rng.next_f64() - 1.0) * radius;
            }
            let q = r * kin_core::rotation::zyx(e[0], e[1], e[2]);
            let t = tilt_unchecked(&q);
            if t > best && shoulder.in_stroke(&q) {
                (r, best, improved) = (q, t, true);
            }
        }
        if !improved {
            radius *= 0.5;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::dexterity::{DexterityParams, dexterity};

    /// The refined maximum is at least the Monte Carlo one, in stroke, on the stroke boundary
    /// (some length at an end of the stroke to 1e-6 mm), and no random perturbation of its pose
    /// inside 𝒟 tilts further (a local maximum, checked independently of the search).
    #[test]
    fn refined_tilt_is_a_local_maximum_on_the_boundary() {
        let s = Shoulder::new(&Design::default().shoulder).unwrap();
        let p = DexterityParams { samples: 50_000, seed: 3, bodies: None, clearances_mm: &[] };
        let rep = dexterity(&s, &p).unwrap();
        let best = rep.max_tilt_rotation.unwrap();
        let r = refine(&s, &best).unwrap();
        assert!(r.tilt >= rep.max_tilt, "{} < {}", r.tilt, rep.max_tilt);
        let l = s.lengths_checked(&r.rotation).unwrap();
        let stroke = s.stroke();
        let gap = l
            .iter()
            .map(|x| (x - stroke.min_mm).abs().min((x - stroke.max_mm).abs()))
            .fold(f64::MAX, f64::min);
        assert!(gap < 1e-6, "{l:?}");
        let mut rng = kin_core::so3::SplitMix64::new(11);
        for _ in 0..20_000 {
            let e = [rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5];
            let d = kin_core::rotation::zyx(e[0] * 2e-3, e[1] * 2e-3, e[2] * 2e-3);
            let q = r.rotation * d;
            if s.in_stroke(&q) {
                assert!(tilt_unchecked(&q) <= r.tilt + 1e-4, "{} > {}", tilt_unchecked(&q), r.tilt);
            }
        }
    }
}
