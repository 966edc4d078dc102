//! The metrics `cargo xtask explore` searches designs by, each a function of a [`Design`] at a
//! stated resolution, computed with this crate's own machinery:
//!
//! | group | metrics | machinery | resolution (test / default / full) |
//! |---|---|---|---|
//! | `dexterity` | `dexterity_fraction` (Algorithm 1's Haar fraction of SO(3) with every shoulder length in stroke); `collision_free_fraction`, `collision_free_fraction_5mm` (and clearance >= 0 or 5 mm); `shoulder_stroke_used` (largest share of a shoulder actuator's stroke used over the collision-free set) | [`Shoulder::in_stroke`], [`Shoulder::lengths`], the clearance of [`ShoulderBodies::clearance`] (classified against 0 and 5 mm) on the super-Fibonacci set of `kin_core::so3` | 2 000 / [`DEFAULT_ROTATIONS`] / 1 000 000 rotations |
//! | `cone` | `cone_half_angle`, `cone_half_angle_free`: the tilt reached in every direction with some twist (strokes only; collision-free) | [`section`], as `suh_fig3_sections` | 24 azimuths x (60 tilts, 16 twists) / [`default_scan`] / 120 x (360, 72) |
//! | `joints` | `elbow_range_lo`, `elbow_range_hi`, `elbow_range` (the mechanical range cut by L1 and L2's strokes); `wrist_range_lo`, `wrist_range_hi`, `wrist_range` (by L3's) | [`crate::elbow::Elbow::allowed_hull`], [`crate::wrist::Wrist::allowed_hull`] (closed form) | exact |
//!
//! The Haar fractions use the super-Fibonacci spiral (a deterministic low-discrepancy set of
//! equal weights) rather than Algorithm 1's random stream: the same test per rotation, with an
//! error that falls like 1/n instead of 1/√n, which is what makes a 1% default affordable
//! (test `default_resolution_is_within_one_percent`). Angles in radians, lengths in mm.

use core::f64::consts::PI;

use kin_core::so3::super_fibonacci;
use workspace_sweep::explore::metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};
use workspace_sweep::sweep::{Coverage, Reduce, Stats, reduce};

use crate::arm::Arm;
use crate::bodies::ShoulderBodies;
use crate::design::Design;
use crate::dexterity::{Reachable, ScanResolution, section};
use crate::shoulder::Shoulder;

/// Rotations of the default `dexterity` metrics.
pub const DEFAULT_ROTATIONS: usize = 20_000;
/// The clearance (mm) of `collision_free_fraction_5mm`.
pub const CLEARANCE_MM: f64 = 5.0;

/// The azimuths and scan of the default `cone` metrics.
pub fn default_scan() -> (usize, ScanResolution) {
    (24, ScanResolution { tilt_steps: 360, twist_steps: 24 })
}

use Better::{Either, Higher, Lower};

/// Per rotation: in stroke, clearance >= 0, clearance >= 5 mm, lengths, weight.
struct Acc {
    stroke: Coverage,
    free: Coverage,
    free5: Coverage,
    lengths: [Stats; 3],
}

type Item = (bool, bool, bool, [f64; 3], f64);

impl Reduce<Item> for Acc {
    fn add(&mut self, _index: usize, &(inside, free, free5, l, w): &Item) {
        self.stroke.add_sample(inside, w);
        self.free.add_sample(free, w);
        self.free5.add_sample(free5, w);
        if free {
            for (s, x) in self.lengths.iter_mut().zip(l) {
                s.add_value(x);
            }
        }
    }
    fn merge(&mut self, later: Self) {
        for (a, b) in
            [(&mut self.stroke, later.stroke), (&mut self.free, later.free), (&mut self.free5, later.free5)]
        {
            Reduce::<(bool, f64)>::merge(a, b);
        }
        for (a, b) in self.lengths.iter_mut().zip(&later.lengths) {
            a.merge_from(b);
        }
    }
}

/// The `dexterity` group.
pub fn dexterity(d: &Design, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let shoulder = Shoulder::new(&d.shoulder)?;
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies)?;
    let n = res.pick(2_000, DEFAULT_ROTATIONS, 1_000_000);
    let make = || Acc {
        stroke: Coverage::default(),
        free: Coverage::default(),
        free5: Coverage::default(),
        lengths: [Stats::default(); 3],
    };
    let acc = reduce(n, make, |i| {
        let s = super_fibonacci(i, n);
        let inside = shoulder.in_stroke(&s.rotation);
        // Only the classification is needed (clearance >= 0, >= 5 mm), not the clearance itself:
        // the threshold query stops at the first pair that decides it. The rotations are unit
        // quaternions' matrices, so the unchecked query is safe.
        let [free, free5] =
            if inside { bodies.clears(&s.rotation, [0.0, CLEARANCE_MM]) } else { [false, false] };
        // The lengths are read only for collision-free samples (`Acc::add`).
        let lengths = if free { shoulder.lengths(&s.rotation) } else { [f64::NAN; 3] };
        (inside, free, free5, lengths, s.weight)
    });
    let stroke = d.shoulder.stroke.max_mm - d.shoulder.stroke.min_mm;
    let used = acc
        .lengths
        .iter()
        .map(|s| if s.count > 0 { (s.max - s.min) / stroke } else { 0.0 })
        .fold(0.0, f64::max);
    Ok(vec![acc.stroke.fraction(), acc.free.fraction(), acc.free5.fraction(), used])
}

/// The `cone` group: the smallest boundary tilt over the azimuths, any twist.
pub fn cone(d: &Design, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let shoulder = Shoulder::new(&d.shoulder)?;
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies)?;
    let (n_az, scan) = res.pick(
        (24, ScanResolution { tilt_steps: 60, twist_steps: 16 }),
        default_scan(),
        (120, ScanResolution { tilt_steps: 360, twist_steps: 72 }),
    );
    let az: Vec<f64> = (0..=n_az).map(|i| 2.0 * PI * i as f64 / n_az as f64).collect();
    let cone = |reach: &Reachable| -> Result<f64, DesignError> {
        Ok(section(reach, None, &az, scan)?.iter().map(|r| r.boundary_tilt).fold(PI, f64::min))
    };
    Ok(vec![
        cone(&Reachable { shoulder: &shoulder, bodies: None })?,
        cone(&Reachable { shoulder: &shoulder, bodies: Some((&bodies, 0.0)) })?,
    ])
}

/// The `joints` group (closed form: no resolution).
pub fn joints(d: &Design, _res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let arm = Arm::new(d)?;
    let [e0, e1] = arm.elbow().allowed_hull();
    let [w0, w1] = arm.wrist().allowed_hull();
    Ok(vec![e0, e1, e1 - e0, w0, w1, w1 - w0])
}

/// The metric groups of this crate's registration ([`crate::registration::ActuatedArm`]), on
/// a validated [`Design`].
pub const GROUPS: &[MetricGroup<Design>] = &[
    MetricGroup {
        name: "dexterity",
        resolution: "2 000 / 20 000 / 1 000 000 super-Fibonacci rotations",
        metrics: &[
            MetricSpec::new(
                "dexterity_fraction",
                "1",
                Higher,
                "Haar fraction of SO(3) with every shoulder actuator in stroke (Algorithm 1)",
            ),
            MetricSpec::new(
                "collision_free_fraction",
                "1",
                Higher,
                "Haar fraction in stroke and free of collisions (clearance >= 0)",
            ),
            MetricSpec::new(
                "collision_free_fraction_5mm",
                "1",
                Higher,
                "Haar fraction in stroke with clearance >= 5 mm",
            ),
            MetricSpec::new(
                "shoulder_stroke_used",
                "1",
                Either,
                "largest share of a shoulder actuator's stroke used over the collision-free set",
            ),
        ],
        eval: dexterity,
    },
    MetricGroup {
        name: "cone",
        resolution: "24 x (60, 16) / 24 x (360, 24) / 120 x (360, 72) azimuths x (tilts, twists)",
        metrics: &[
            MetricSpec::new(
                "cone_half_angle",
                "rad",
                Higher,
                "tilt reached in every direction with some twist, strokes only",
            ),
            MetricSpec::new(
                "cone_half_angle_free",
                "rad",
                Higher,
                "tilt reached in every direction with some twist, collision-free",
            ),
        ],
        eval: cone,
    },
    MetricGroup {
        name: "joints",
        resolution: "exact (closed-form stroke roots)",
        metrics: &[
            MetricSpec::new(
                "elbow_range_lo",
                "rad",
                Lower,
                "lower end of the elbow's allowed range (L1, L2 in stroke)",
            ),
            MetricSpec::new("elbow_range_hi", "rad", Higher, "upper end of the elbow's allowed range"),
            MetricSpec::new("elbow_range", "rad", Higher, "width of the elbow's allowed range"),
            MetricSpec::new(
                "wrist_range_lo",
                "rad",
                Lower,
                "lower end of the wrist's allowed range (L3 in stroke)",
            ),
            MetricSpec::new("wrist_range_hi", "rad", Higher, "upper end of the wrist's allowed range"),
            MetricSpec::new("wrist_range", "rad", Higher, "width of the wrist's allowed range"),
        ],
        eval: joints,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    fn all(res: MetricResolution) -> Vec<(&'static str, f64)> {
        let m = crate::registration::MECHANISM;
        m.evaluate_all(&m.paper_design(), res).unwrap()
    }

    #[test]
    fn paper_design_metrics_agree_with_the_paper_and_algorithm_1() {
        let m = all(MetricResolution::Test);
        let get = |n: &str| m.iter().find(|(k, _)| *k == n).unwrap().1;
        // Sec. III-C: the elbow's allowed range ends at -50.34 deg (L1 = 197 mm); the paper's
        // printed attachment points give -50.29 deg (the suh_fig5 headline), within 0.1 deg.
        assert!((get("elbow_range_hi").to_degrees() - -50.34).abs() < 0.1);
        assert_eq!(get("elbow_range_lo"), -PI);
        // Algorithm 1 (random rotations, 20 000) finds about 26% of SO(3); the spiral agrees
        // within three of its standard errors.
        let s = Shoulder::new(&Design::default().shoulder).unwrap();
        let rep = crate::dexterity::dexterity(
            &s,
            &crate::dexterity::DexterityParams { samples: 20_000, seed: 1, bodies: None, clearances_mm: &[] },
        )
        .unwrap();
        assert!((get("dexterity_fraction") - rep.fraction).abs() < 3.0 * rep.standard_error + 0.01);
        assert!(get("collision_free_fraction") <= get("dexterity_fraction"));
        assert!(get("collision_free_fraction_5mm") <= get("collision_free_fraction"));
    }

    #[test]
    #[ignore = "full resolution: cargo test -p actuated-arm --lib metrics -- --ignored --nocapture (minutes)"]
    fn default_resolution_is_within_one_percent() {
        let full = all(MetricResolution::Full);
        let default = all(MetricResolution::Default);
        for ((name, f), (_, d)) in full.iter().zip(&default) {
            println!("| {name} | {d:.6} | {f:.6} | {:+.3}% |", 100.0 * (d - f) / f.abs().max(1e-300));
        }
        for ((name, f), (_, d)) in full.iter().zip(&default) {
            assert!((d - f).abs() <= 0.01 * f.abs(), "{name}: default {d} vs full {f}");
        }
    }
}
