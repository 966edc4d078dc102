//! The space-filling sample: an Owen-scrambled Sobol sequence (the `sobol_burley` crate), one
//! dimension per parameter, scaled to each parameter's range. Design `i` is a function of `i`
//! and the seed alone, so any shard computes any design without the others.

use super::ExploreError;
use super::space::{MAX_DESIGNS, MAX_PARAMETERS, Space};

/// The unit-cube point of design `index` (each coordinate in [0, 1)), for `index` below
/// [`MAX_DESIGNS`] and at most [`MAX_PARAMETERS`] dimensions (the caps of a space file).
///
/// ```
/// use workspace_sweep::explore::sample::unit_point;
/// let a = unit_point(5, 3, 7).unwrap();
/// assert_eq!(a, unit_point(5, 3, 7).unwrap());
/// assert!(a.iter().all(|u| (0.0..1.0).contains(u)));
/// assert!(unit_point(1 << 40, 3, 7).is_err() && unit_point(5, 1 << 40, 7).is_err());
/// ```
pub fn unit_point(index: usize, dims: usize, seed: u32) -> Result<Vec<f64>, ExploreError> {
    kin_core::input::count("design index", index, 0, MAX_DESIGNS - 1)?;
    kin_core::input::count("dimensions", dims, 0, MAX_PARAMETERS)?;
    Ok(unit_point_unchecked(index, dims, seed))
}

/// [`unit_point`] for arguments within its caps (a checked space's designs and parameters).
fn unit_point_unchecked(index: usize, dims: usize, seed: u32) -> Vec<f64> {
    let i = (index % MAX_DESIGNS) as u32;
    (0..dims.min(MAX_PARAMETERS) as u32).map(|d| f64::from(sobol_burley::sample(i, d, seed))).collect()
}

/// Maps a unit-cube point to parameter values.
pub fn scale(space: &Space, unit: &[f64]) -> Vec<f64> {
    space.parameters.iter().zip(unit).map(|(p, &u)| p.min + (p.max - p.min) * u).collect()
}

/// Maps parameter values back to the unit cube.
pub fn unscale(space: &Space, x: &[f64]) -> Vec<f64> {
    space.parameters.iter().zip(x).map(|(p, &v)| (v - p.min) / (p.max - p.min)).collect()
}

/// The parameter values of design `index` of the space.
pub fn design_parameters(space: &Space, index: usize) -> Vec<f64> {
    scale(space, &unit_point_unchecked(index, space.parameters.len(), space.file.seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sobol_fills_the_square_evenly() {
        // 256 points of a (0, 2)-sequence: every cell of a 16 x 16 grid holds exactly one.
        let mut cells = [0u32; 256];
        for i in 0..256 {
            let p = unit_point(i, 2, 11).unwrap();
            cells[(p[0] * 16.0) as usize * 16 + (p[1] * 16.0) as usize] += 1;
        }
        assert!(cells.iter().all(|&c| c == 1), "{cells:?}");
        assert_ne!(unit_point(3, 2, 1).unwrap(), unit_point(3, 2, 2).unwrap());
    }
}
