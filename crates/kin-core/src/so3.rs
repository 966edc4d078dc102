//! Sampling SO(3): seeded uniform random rotations and a deterministic Haar-weighted grid.
//!
//! Both give every sample by its index alone, so a parallel sweep sees the same samples in the
//! same order whatever the thread count. Coverage fractions are sums of sample weights; the
//! weights of either sampler sum to one, so a fraction of SO(3) is estimated without bias
//! with respect to the Haar (uniform) measure.

use core::f64::consts::{PI, TAU};
use nalgebra::{Quaternion, Rotation3, UnitQuaternion};

use crate::error::Result;
use crate::input::InputError;

/// The largest number of cells an [`So3Grid`] may have (2^40), per angle and in all.
pub const MAX_GRID_CELLS: usize = 1 << 40;
use crate::rotation::{rot_y, rot_z};

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny, well-mixed 64-bit generator, used here to
/// derive independent streams from a seed and an index.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// A generator for sample `index` of stream `seed`, independent of every other index.
    pub fn for_index(seed: u64, index: u64) -> Self {
        let mut g = Self::new(seed ^ 0x9E37_79B9_7F4A_7C15);
        let k = g.next_u64() ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03);
        Self::new(k)
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform double in [0, 1) with 53 random bits.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Rotation `index` of the seeded uniform (Haar) random stream `seed` (Shoemake 1992, "Uniform
/// random rotations", Graphics Gems III).
///
/// ```
/// let a = kin_core::so3::random_rotation(7, 42);
/// let b = kin_core::so3::random_rotation(7, 42);
/// assert_eq!(a, b); // reproducible
/// ```
pub fn random_rotation(seed: u64, index: u64) -> UnitQuaternion<f64> {
    let mut g = SplitMix64::for_index(seed, index);
    let (u1, u2, u3) = (g.next_f64(), g.next_f64(), g.next_f64());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (s, c) = crate::trig::sin_cos_array(&[TAU * u2, TAU * u3]);
    let ((s2, c2), (s3, c3)) = ((s[0], c[0]), (s[1], c[1]));
    UnitQuaternion::new_unchecked(Quaternion::new(b * c3, a * s2, a * c2, b * s3))
}

/// Sample `index` of the `n`-point super-Fibonacci spiral on SO(3) (Alexa 2022, "Super-Fibonacci
/// spirals: fast, low-discrepancy sampling of SO(3)", CVPR), weight `1 / n`.
///
/// `index` is taken modulo `n` (and `n = 0` as 1), so every call names a point of the set.
///
/// A deterministic, equal-weight, low-discrepancy set: much more even than an Euler grid near
/// the identity, so small neighbourhoods are covered well at modest `n`.
pub fn super_fibonacci(index: usize, n: usize) -> WeightedRotation {
    // φ = √2 and ψ, the real root of ψ⁴ = ψ + 4 (Alexa 2022, Eq. 9).
    const PHI: f64 = core::f64::consts::SQRT_2;
    const PSI: f64 = 1.533_751_168_755_204_3;
    let n = n.max(1);
    // Indices repeat with period n (every index names a point of the set).
    let s = (index % n) as f64 + 0.5;
    let t = s / n as f64;
    let (r, big_r) = (t.sqrt(), (1.0 - t).sqrt());
    let (alpha, beta) = (TAU * s / PHI, TAU * s / PSI);
    let (sin, cos) = crate::trig::sin_cos_array(&[alpha, beta]);
    let q = Quaternion::new(big_r * cos[1], r * sin[0], r * cos[0], big_r * sin[1]);
    WeightedRotation {
        rotation: UnitQuaternion::new_unchecked(q).to_rotation_matrix(),
        weight: 1.0 / n as f64,
    }
}

/// A deterministic grid on SO(3) of equal-measure cells in ZYZ Euler angles:
/// `R = Rz(α) Ry(β) Rz(γ)` with α and γ uniform on [0, 2π) and cos β uniform on [-1, 1].
///
/// The Haar measure in these coordinates is `dα d(cos β) dγ / (8π²)`, so the `n_alpha * n_beta *
/// n_gamma` cells have identical measure and each sample (the cell's centre) carries weight
/// `1 / len`. Sums of weights over a set estimate the set's Haar fraction; the error is confined
/// to cells cut by the set's boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "So3GridCounts")]
pub struct So3Grid {
    n_alpha: usize,
    n_beta: usize,
    n_gamma: usize,
}

/// The serialised form of an [`So3Grid`], checked by [`So3Grid::new`] when read.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct So3GridCounts {
    n_alpha: usize,
    n_beta: usize,
    n_gamma: usize,
}

impl TryFrom<So3GridCounts> for So3Grid {
    type Error = crate::KinError;
    fn try_from(c: So3GridCounts) -> Result<Self> {
        So3Grid::new(c.n_alpha, c.n_beta, c.n_gamma)
    }
}

/// One sample of a grid or random set: the rotation and its Haar measure weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedRotation {
    /// The rotation.
    pub rotation: Rotation3<f64>,
    /// Its share of the Haar measure (weights of a sample set sum to one).
    pub weight: f64,
}

impl So3Grid {
    /// A grid with the given cell counts; each must be positive and the product at most 2^40.
    pub fn new(n_alpha: usize, n_beta: usize, n_gamma: usize) -> Result<Self> {
        for (name, n) in [("n_alpha", n_alpha), ("n_beta", n_beta), ("n_gamma", n_gamma)] {
            if n == 0 {
                return Err(InputError::InvalidCount { name, value: n, min: 1, max: MAX_GRID_CELLS }.into());
            }
        }
        let total =
            (n_alpha as u128).checked_mul(n_beta as u128).and_then(|p| p.checked_mul(n_gamma as u128));
        let total = total.unwrap_or(u128::MAX);
        if total > MAX_GRID_CELLS as u128 {
            return Err(InputError::InvalidCount {
                name: "n_alpha * n_beta * n_gamma",
                value: usize::try_from(total).unwrap_or(usize::MAX),
                min: 1,
                max: MAX_GRID_CELLS,
            }
            .into());
        }
        Ok(Self { n_alpha, n_beta, n_gamma })
    }

    /// A grid of about `n` samples with cells of roughly equal extent in each angle
    /// (`n_alpha = n_gamma = 2 n_beta`).
    pub fn with_about(n: usize) -> Result<Self> {
        let nb = ((n as f64 / 4.0).cbrt().round() as usize).max(1);
        Self::new(2 * nb, nb, 2 * nb)
    }

    /// Cells in α.
    pub fn n_alpha(&self) -> usize {
        self.n_alpha
    }

    /// Cells in cos β.
    pub fn n_beta(&self) -> usize {
        self.n_beta
    }

    /// Cells in γ.
    pub fn n_gamma(&self) -> usize {
        self.n_gamma
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.n_alpha * self.n_beta * self.n_gamma
    }

    /// Whether the grid is empty (never, for a grid built by [`So3Grid::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell indices (i, j, k) in α, β, γ of sample `index` (row-major order α, β, γ).
    #[inline]
    fn cell(&self, index: usize) -> (usize, usize, usize) {
        let k = index % self.n_gamma;
        let j = (index / self.n_gamma) % self.n_beta;
        let i = index / (self.n_gamma * self.n_beta);
        (i, j, k)
    }

    /// α of cell `i` (rad).
    #[inline]
    fn alpha(&self, i: usize) -> f64 {
        TAU * (i as f64 + 0.5) / self.n_alpha as f64
    }

    /// β of cell `j` (rad): the cells are equal in cos β.
    #[inline]
    fn beta(&self, j: usize) -> f64 {
        (1.0 - 2.0 * (j as f64 + 0.5) / self.n_beta as f64).acos()
    }

    /// γ of cell `k` (rad).
    #[inline]
    fn gamma(&self, k: usize) -> f64 {
        TAU * (k as f64 + 0.5) / self.n_gamma as f64
    }

    /// The ZYZ angles (α, β, γ) of sample `index` (in row-major order α, β, γ).
    pub fn angles(&self, index: usize) -> (f64, f64, f64) {
        let (i, j, k) = self.cell(index);
        (self.alpha(i), self.beta(j), self.gamma(k))
    }

    /// Sample `index` with its weight `1 / len`.
    pub fn sample(&self, index: usize) -> WeightedRotation {
        let (a, b, g) = self.angles(index);
        WeightedRotation { rotation: rot_z(a) * rot_y(b) * rot_z(g), weight: 1.0 / self.len() as f64 }
    }

    /// The grid with its elementary rotations tabulated, for sweeps over many of its samples.
    ///
    /// Errors if `n_alpha + n_beta + n_gamma` exceeds [`MAX_TABLE_ROTATIONS`].
    pub fn table(&self) -> Result<So3GridTable> {
        let total = self.n_alpha.saturating_add(self.n_beta).saturating_add(self.n_gamma);
        crate::input::count("n_alpha + n_beta + n_gamma of a tabulated grid", total, 3, MAX_TABLE_ROTATIONS)?;
        Ok(So3GridTable {
            grid: *self,
            alpha: (0..self.n_alpha).map(|i| rot_z(self.alpha(i))).collect(),
            beta: (0..self.n_beta).map(|j| rot_y(self.beta(j))).collect(),
            gamma: (0..self.n_gamma).map(|k| rot_z(self.gamma(k))).collect(),
        })
    }
}

/// The largest `n_alpha + n_beta + n_gamma` of [`So3Grid::table`] (the table holds that many
/// 3 x 3 matrices: 72 bytes each).
pub const MAX_TABLE_ROTATIONS: usize = 1 << 22;

/// An [`So3Grid`] with `Rz(α_i)`, `Ry(β_j)` and `Rz(γ_k)` of every cell computed once
/// ([`So3Grid::table`]): [`So3GridTable::sample`] is bit for bit [`So3Grid::sample`], for two
/// matrix products instead of three sines, three cosines, an arccosine and two products.
///
/// ```
/// use kin_core::so3::So3Grid;
/// let grid = So3Grid::new(8, 4, 6)?;
/// let table = grid.table()?;
/// assert!((0..grid.len()).all(|i| table.sample(i) == grid.sample(i)));
/// # Ok::<(), kin_core::KinError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct So3GridTable {
    grid: So3Grid,
    alpha: Vec<Rotation3<f64>>,
    beta: Vec<Rotation3<f64>>,
    gamma: Vec<Rotation3<f64>>,
}

impl So3GridTable {
    /// The grid tabulated.
    pub fn grid(&self) -> &So3Grid {
        &self.grid
    }

    /// Sample `index` with its weight `1 / len`: for `index < len`, bit for bit
    /// [`So3Grid::sample`]; beyond, the index wraps modulo `len` (where the grid's own `sample`
    /// turns α past 2π: the same rotation up to rounding).
    #[inline]
    pub fn sample(&self, index: usize) -> WeightedRotation {
        let (i, j, k) = self.grid.cell(index);
        // `cell` keeps j < n_beta and k < n_gamma, and i < n_alpha for index < len.
        let i = if i < self.grid.n_alpha { i } else { i % self.grid.n_alpha };
        WeightedRotation {
            rotation: self.alpha[i] * self.beta[j] * self.gamma[k],
            weight: 1.0 / self.grid.len() as f64,
        }
    }
}

/// The exact Haar fraction of rotations whose angle is at most `alpha` (rad):
/// `(α - sin α) / π` for α in [0, π].
pub fn fraction_within_angle(alpha: f64) -> f64 {
    let a = alpha.clamp(0.0, PI);
    (a - a.sin()) / PI
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::rotation_distance;

    fn covered(alpha: f64, samples: impl Iterator<Item = WeightedRotation>) -> f64 {
        let id = Rotation3::identity();
        samples.filter(|s| rotation_distance(&id, &s.rotation) <= alpha).map(|s| s.weight).sum()
    }

    #[test]
    fn grid_weights_sum_to_one_and_rotations_are_proper() {
        let g = So3Grid::new(8, 4, 6).unwrap();
        let total: f64 = (0..g.len()).map(|i| g.sample(i).weight).sum();
        assert!((total - 1.0).abs() < 1e-12);
        for i in 0..g.len() {
            let r = g.sample(i).rotation;
            assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn tabulated_grid_is_bit_identical_and_wraps() {
        for (a, b, g) in [(1, 1, 1), (8, 4, 6), (7, 5, 3), (64, 32, 64)] {
            let grid = So3Grid::new(a, b, g).unwrap();
            let t = grid.table().unwrap();
            for i in 0..grid.len() {
                assert_eq!(t.sample(i), grid.sample(i), "grid {a}x{b}x{g}, sample {i}");
            }
            let len = grid.len();
            assert_eq!(t.sample(len + 3), t.sample(3));
            assert!(
                (t.sample(len + 3).rotation.matrix() - grid.sample(len + 3).rotation.matrix()).norm() < 1e-13
            );
        }
        let huge = So3Grid::new(1 << 22, 1, 2).unwrap();
        assert!(huge.table().is_err());
    }

    #[test]
    fn grid_coverage_matches_the_haar_fraction_within_one_percent() {
        // 64 x 32 x 64 = 131072 samples.
        let g = So3Grid::new(64, 32, 64).unwrap();
        for &alpha in &[PI / 3.0, PI / 2.0, 2.0 * PI / 3.0, 5.0 * PI / 6.0] {
            let got = covered(alpha, (0..g.len()).map(|i| g.sample(i)));
            let exact = fraction_within_angle(alpha);
            assert!((got - exact).abs() <= 0.01 * exact, "alpha {alpha}: grid {got} vs exact {exact}");
        }
    }

    #[test]
    fn super_fibonacci_coverage_matches_the_haar_fraction() {
        let n = 50_000;
        for &alpha in &[PI / 6.0, PI / 3.0, PI / 2.0, 5.0 * PI / 6.0] {
            let got = covered(alpha, (0..n).map(|i| super_fibonacci(i, n)));
            let exact = fraction_within_angle(alpha);
            assert!((got - exact).abs() <= 0.01 * exact, "alpha {alpha}: {got} vs {exact}");
        }
    }

    #[test]
    fn random_rotations_are_uniform() {
        let n = 200_000;
        let w = 1.0 / n as f64;
        let samples = (0..n).map(|i| WeightedRotation {
            rotation: random_rotation(3, i as u64).to_rotation_matrix(),
            weight: w,
        });
        let alpha = PI / 2.0;
        let exact = fraction_within_angle(alpha);
        let got = covered(alpha, samples);
        // Binomial standard error sqrt(p(1-p)/n) ~ 7.5e-4; 5 sigma.
        assert!((got - exact).abs() < 5.0 * (exact * (1.0 - exact) / n as f64).sqrt(), "{got} vs {exact}");
    }

    #[test]
    fn bad_grid_sizes_are_errors() {
        assert!(So3Grid::new(0, 3, 3).is_err());
        assert!(So3Grid::new(1 << 20, 1 << 20, 2).is_err());
    }
}
