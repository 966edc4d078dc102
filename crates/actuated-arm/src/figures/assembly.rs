//! The assemblies of Figs. 10 and 12 as the paper draws them: links, joints, actuators, plates.

use core::f64::consts::PI;

use nalgebra::Vector3;
use workspace_sweep::figure::{Dash, Marker, Panel, Plot, Series, Shape};

use crate::arm::ArmPose;
use crate::design::Design;

/// The looks of the solutions: colour, marker and dash each their own cycle, so that up to 24
/// solutions differ.
const SOLUTION_MARKERS: [Marker; 6] =
    [Marker::Circle, Marker::Square, Marker::TriangleUp, Marker::Diamond, Marker::TriangleDown, Marker::Plus];
const SOLUTION_DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::DashDot];

/// A circle of radius `r` about `c` in the plane normal to `n`, as 33 points.
fn circle(c: Vector3<f64>, n: Vector3<f64>, r: f64) -> Vec<Vector3<f64>> {
    let n = n.try_normalize(1e-12).unwrap_or_else(Vector3::z);
    let u = n.cross(&if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
    let v = n.cross(&u);
    (0..=32).map(|k| (k as f64 / 32.0) * 2.0 * PI).map(|t| c + r * (t.cos() * u + t.sin() * v)).collect()
}

/// The centre and normal of the plane through three points.
fn plane(p: &[Vector3<f64>; 3]) -> (Vector3<f64>, Vector3<f64>) {
    ((p[0] + p[1] + p[2]) / 3.0, (p[1] - p[0]).cross(&(p[2] - p[0])))
}

/// Figs. 10 and 12 as the paper draws them: every solution's links through the frame origins
/// (joints marked), its three shoulder actuators and its platform plate, and the base plate, in
/// a front (x-z) and a top (x-y) view; the plates at the planes of their joint centres.
pub(super) fn assembly_plot(d: &Design, poses: &[ArmPose], title: &str) -> Plot {
    let views = [(4usize, "front view (x–z)", "z (mm)"), (3, "top view (x–y)", "y (mm)")];
    let project = |q: &Vector3<f64>, view: usize| if view == 0 { (q.x, q.z) } else { (q.x, q.y) };
    let mut series = Vec::new();
    let mut shapes = Vec::new();
    let (base_c, base_n) = plane(&d.shoulder.base_mm);
    let (plat_c, plat_n) = plane(&d.shoulder.platform_mm);
    for (view, (ycol, _, _)) in views.iter().enumerate() {
        let base: Vec<(f64, f64)> =
            circle(base_c, base_n, d.bodies.base_radius_mm).iter().map(|q| project(q, view)).collect();
        shapes.push(Shape { panel: view, ..Shape::polygon("base plate", base) });
        for (k, p) in poses.iter().enumerate() {
            let (m, dash) = (SOLUTION_MARKERS[k % 6], SOLUTION_DASHES[k % 4]);
            let r = p.joints.shoulder;
            for (b, q) in d.shoulder.base_mm.iter().zip(&d.shoulder.platform_mm) {
                let leg = vec![project(b, view), project(&(r * q), view)];
                shapes.push(Shape {
                    color: Some(k),
                    dash,
                    width: 1.0,
                    panel: view,
                    ..Shape::polyline("", leg)
                });
            }
            let plate = circle(r * plat_c, r * plat_n, d.bodies.platform_radius_mm);
            let plate: Vec<(f64, f64)> = plate.iter().map(|q| project(q, view)).collect();
            shapes.push(Shape { color: Some(k), dash, width: 1.0, panel: view, ..Shape::polygon("", plate) });
            let label = format!("solution {}", k + 1);
            let s = Series::line(&label, 2, *ycol).only(0, k + 1).colored(k).marked(m).dashed(dash);
            series.push(s.in_panel(view));
        }
    }
    Plot {
        shapes,
        panels: views
            .iter()
            .map(|(_, t, y)| Panel { title: (*t).into(), x_label: "x (mm)".into(), y_label: (*y).into() })
            .collect(),
        ..Plot::new(
            &format!("{title}: every solution's links, shoulder actuators and plates"),
            "x (mm)",
            "z (mm)",
            series,
        )
        .equal()
    }
}
