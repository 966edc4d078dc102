//! The pipeline's own figure: the SO(3) grid's coverage against the exact Haar fraction.
//!
//! The fraction of rotations within angle α of the identity is exactly `(α - sin α) / π`
//! (the Haar density of the rotation angle is `(1 - cos α) / π`). The figure shows the
//! equal-measure grid of `kin_core::so3` and the seeded random stream converging to it, which is
//! what makes the dexterity fractions of Suh et al.'s Algorithm 1 trustworthy.

use kin_core::rotation::{rotation_angle, within_angle};
use kin_core::so3::{So3Grid, fraction_within_angle, random_rotation, super_fibonacci};

use crate::figure::{
    Column, Dash, Figure, FigureContext, FigureError, FigureSpec, Headline, Marker, Plot, Series, Table,
    Value,
};
use crate::sweep::{Coverage, reduce};

/// The registered figures of this crate.
pub fn figures() -> Vec<FigureSpec> {
    vec![FigureSpec {
        id: "so3_coverage",
        paper: "pipeline check (Haar measure; used by Suh et al., Algorithm 1)",
        description: "SO(3) grid and random coverage of rotations within angle alpha vs the exact (alpha - sin alpha)/pi",
        run: so3_coverage,
    }]
}

const ALPHAS_DEG: [f64; 5] = [30.0, 60.0, 90.0, 120.0, 150.0];

/// The three samplers of `kin_core::so3`.
#[derive(Clone, Copy)]
enum Sampler {
    Grid,
    Fibonacci,
    Random,
}

impl Sampler {
    fn name(self) -> &'static str {
        match self {
            Sampler::Grid => "euler_grid",
            Sampler::Fibonacci => "super_fibonacci",
            Sampler::Random => "random",
        }
    }
}

/// Coverage within each α of [`ALPHAS_DEG`] by about `n` samples of `sampler`.
fn coverage(n: usize, sampler: Sampler) -> Result<(usize, [f64; 5]), FigureError> {
    let grid = So3Grid::with_about(n).map_err(FigureError::compute)?;
    let len = match sampler {
        Sampler::Grid => grid.len(),
        _ => n,
    };
    let alphas = ALPHAS_DEG.map(f64::to_radians);
    let sin_cos_alphas = alphas.map(f64::sin_cos);
    // The grid's elementary rotations, once (a few hundred matrices; unused by the streams).
    let table = grid.table().map_err(FigureError::compute)?;
    let cov: [Coverage; 5] = reduce(
        len,
        || [Coverage::default(); 5],
        |i| {
            // The grid's samples can lie exactly on an angle α (the cells are symmetric), so it
            // compares the angle itself; the other two samplers compare a sign (`within_angle`).
            match sampler {
                Sampler::Grid => {
                    let s = table.sample(i);
                    let angle = rotation_angle(&s.rotation);
                    alphas.map(|a| (angle <= a, s.weight))
                }
                Sampler::Fibonacci => {
                    let s = super_fibonacci(i, len);
                    sin_cos_alphas.map(|a| (within_angle(&s.rotation, a), s.weight))
                }
                Sampler::Random => {
                    let r = random_rotation(2026, i as u64).to_rotation_matrix();
                    sin_cos_alphas.map(|a| (within_angle(&r, a), 1.0 / len as f64))
                }
            }
        },
    );
    Ok((len, cov.map(|c| c.fraction())))
}

fn so3_coverage(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let sizes: &[usize] =
        ctx.resolution.pick(&[1_000, 8_000, 64_000], &[1_000, 8_000, 64_000, 512_000, 4_096_000]);
    let mut table = Table::new(vec![
        Column::new("sampler", "", 0),
        Column::new("samples", "1", 0),
        Column::new("log10_samples", "1", 3),
        Column::new("alpha", "deg", 0),
        Column::new("measured_fraction", "1", 6),
        Column::new("exact_fraction", "1", 6),
        Column::new("relative_error", "1", 6),
        Column::new("curve", "", 0),
    ]);
    let mut finest_grid_err: f64 = 0.0;
    for sampler in [Sampler::Grid, Sampler::Fibonacci, Sampler::Random] {
        for &n in sizes {
            let (len, frac) = coverage(n, sampler)?;
            for (k, &a) in ALPHAS_DEG.iter().enumerate() {
                let exact = fraction_within_angle(a.to_radians());
                let rel = frac[k] / exact - 1.0;
                if matches!(sampler, Sampler::Grid) && n == *sizes.last().unwrap_or(&n) {
                    finest_grid_err = finest_grid_err.max(rel.abs());
                }
                let sampler = sampler.name();
                table.push(vec![
                    sampler.into(),
                    len.into(),
                    (len as f64).log10().into(),
                    a.into(),
                    frac[k].into(),
                    exact.into(),
                    rel.into(),
                    Value::Text(format!("{sampler} alpha={a:.0}deg")),
                ])?;
            }
        }
    }
    let curve = table.column("curve").unwrap_or(7);
    // Colour and marker by sampler, dash by angle.
    let markers = [Marker::Circle, Marker::Square, Marker::TriangleUp];
    let dashes = [Dash::Solid, Dash::Dashed, Dash::Dotted];
    let series = [Sampler::Grid, Sampler::Fibonacci, Sampler::Random]
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            [30.0, 90.0, 150.0].iter().enumerate().map(move |(j, a): (usize, &f64)| {
                let curve = format!("{} alpha={a:.0}deg", s.name());
                (k, j, format!("{}, α = {a:.0}°", s.name().replace('_', " ")), curve)
            })
        })
        .map(|(k, j, label, curve_name)| {
            Series::line(&label, 2, 6)
                .only(curve, Value::Text(curve_name))
                .colored(k)
                .marked(markers[k])
                .dashed(dashes[j])
        })
        .collect();
    Ok(Figure {
        table,
        plot: Some(Plot::new(
            "SO(3) coverage of the rotations within α of the identity",
            "log_{10} samples",
            "measured / exact − 1",
            series,
        )),
        headlines: vec![Headline::new(
            "largest relative coverage error of the finest Euler grid (alpha 30..150 deg)",
            finest_grid_err,
            "1",
            "exact fraction (alpha - sin alpha)/pi; kin-core's test asserts < 1% at 131072 samples for alpha >= 60 deg",
        )],
    })
}
