//! How the collision cone depends on the body sizes we assumed (the paper gives none).
//!
//! The collision cone is the smallest boundary tilt over azimuths of the collision-free
//! dexterity space, any twist ([`crate::dexterity::section`] with bodies at clearance 0): the
//! number Sec. V-A's "only able to achieve a 45° offset from the z-axis" speaks of. It is a
//! consequence of [`crate::design::BodyDesign`], so [`cone_sensitivity`] recomputes it with each
//! size 20% smaller and 20% larger, the others at their defaults.

use core::f64::consts::PI;

use workspace_sweep::figure::{Column, Figure, FigureContext, FigureError, Headline, Table};

use crate::bodies::ShoulderBodies;
use crate::design::{BodyDesign, Design};
use crate::dexterity::{Reachable, ScanResolution, section};
use crate::error::Result;
use crate::shoulder::Shoulder;

/// The collision cone (rad) of a shoulder with bodies, on `azimuths` equally spaced azimuths.
pub fn collision_cone(
    shoulder: &Shoulder,
    bodies: &ShoulderBodies,
    azimuths: usize,
    res: ScanResolution,
) -> Result<f64> {
    kin_core::input::count("azimuths", azimuths, 1, crate::dexterity::MAX_AZIMUTHS)?;
    let az: Vec<f64> = (0..azimuths).map(|i| 2.0 * PI * i as f64 / azimuths as f64).collect();
    let reach = Reachable { shoulder, bodies: Some((bodies, 0.0)) };
    Ok(section(&reach, None, &az, res)?.iter().map(|r| r.boundary_tilt).fold(f64::INFINITY, f64::min))
}

/// One row of the sensitivity table: a body size, its default, and the cone (rad) at -20%,
/// the default and +20%.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeSensitivity {
    /// The size's field name in `[bodies]`.
    pub size: &'static str,
    /// Its default (mm).
    pub default_mm: f64,
    /// The cone with the size 20% smaller, at the default, 20% larger (rad).
    pub cone: [f64; 3],
}

/// A body size's field, for scaling it.
type SizeField = fn(&mut BodyDesign) -> &mut f64;

/// The sizes of [`BodyDesign`] and a way to scale each.
fn sizes() -> [(&'static str, SizeField); 10] {
    [
        ("actuator_diameter_mm", |b| &mut b.actuator_diameter_mm),
        ("rod_end_mm", |b| &mut b.rod_end_mm),
        ("ball_diameter_mm", |b| &mut b.ball_diameter_mm),
        ("post_diameter_mm", |b| &mut b.post_diameter_mm),
        ("upper_arm_diameter_mm", |b| &mut b.upper_arm_diameter_mm),
        ("upper_arm_length_mm", |b| &mut b.upper_arm_length_mm),
        ("platform_radius_mm", |b| &mut b.platform_radius_mm),
        ("base_radius_mm", |b| &mut b.base_radius_mm),
        ("plate_standoff_mm", |b| &mut b.plate_standoff_mm),
        ("plate_thickness_mm", |b| &mut b.plate_thickness_mm),
    ]
}

/// The cone's sensitivity to every body size of `design` (see the module docs).
pub fn cone_sensitivity(
    design: &Design,
    azimuths: usize,
    res: ScanResolution,
) -> Result<Vec<SizeSensitivity>> {
    let shoulder = Shoulder::new(&design.shoulder)?;
    let cone =
        |b: &BodyDesign| collision_cone(&shoulder, &ShoulderBodies::new(&design.shoulder, b)?, azimuths, res);
    let nominal = cone(&design.bodies)?;
    let mut out = Vec::new();
    for (size, field) in sizes() {
        let at = |factor: f64| {
            let mut b = design.bodies;
            *field(&mut b) *= factor;
            cone(&b)
        };
        let (lo, hi) = (at(0.8)?, at(1.2)?);
        let mut b = design.bodies;
        out.push(SizeSensitivity { size, default_mm: *field(&mut b), cone: [lo, nominal, hi] });
    }
    Ok(out)
}

/// The figure `suh_cone_sensitivity`.
pub(crate) fn figure(ctx: &FigureContext, design: &Design) -> core::result::Result<Figure, FigureError> {
    let (azimuths, res) = ctx.resolution.pick(
        (12, ScanResolution { tilt_steps: 60, twist_steps: 8 }),
        (48, ScanResolution { tilt_steps: 180, twist_steps: 36 }),
    );
    let rows = cone_sensitivity(design, azimuths, res).map_err(FigureError::compute)?;
    let mut table = Table::new(vec![
        Column::new("size", "", 0),
        Column::new("default", "mm", 1),
        Column::new("cone_minus_20pct", "deg", 2),
        Column::new("cone_default", "deg", 2),
        Column::new("cone_plus_20pct", "deg", 2),
    ]);
    let mut widest = (0.0f64, "");
    for r in &rows {
        let [lo, mid, hi] = r.cone.map(f64::to_degrees);
        table.push(vec![r.size.into(), r.default_mm.into(), lo.into(), mid.into(), hi.into()])?;
        let spread = (hi - mid).abs().max((lo - mid).abs());
        if spread > widest.0 {
            widest = (spread, r.size);
        }
    }
    let nominal = rows.first().map_or(0.0, |r| r.cone[1].to_degrees());
    let headlines = vec![
        Headline::new(
            "collision cone with the assumed body sizes (this scan's resolution)",
            nominal,
            "deg",
            "a consequence of design.bodies, which the paper does not give; not a reproduction of Sec. V-A's 45 deg",
        ),
        Headline::new(
            "largest change of the cone for a 20% change of one size",
            widest.0,
            "deg",
            &format!("size: {}", widest.1),
        ),
    ];
    Ok(Figure { table, plot: None, headlines })
}
