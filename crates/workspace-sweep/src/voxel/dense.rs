//! A dense occupancy grid: one bit per cube of side `size` over the cube `[-half, half]^3`, so
//! that a sweep of millions of samples spends its time in the kinematics, not in set insertions.
//!
//! As a [`Reduce`] accumulator it buffers the cell indices of its chunk and sets the bits when
//! merged, so that only the final accumulator holds the bit array. Every query sees the buffered
//! cells too.
//!
//! ```
//! use workspace_sweep::voxel::OccupancyGrid;
//! use nalgebra::Point3;
//! let mut g = OccupancyGrid::new(0.1, 1.0).unwrap();
//! g.insert(&Point3::new(0.05, 0.05, 0.05));
//! g.insert(&Point3::new(0.06, 0.01, 0.09)); // the same cell
//! g.insert(&Point3::new(5.0, 0.0, 0.0)); // outside the grid: ignored
//! assert_eq!(g.len(), 1);
//! assert!((g.volume() - 1e-3).abs() < 1e-15);
//! assert!(OccupancyGrid::new(1e-9, 1.0).is_err()); // 2e9 cells per axis: refused
//! ```

use kin_core::input::{self, InputError};
use nalgebra::Point3;

use crate::sweep::Reduce;

/// Most cells per axis: at most 512³ = 1.3e8 cells, 16 MB of bits per grid (and a 32-bit index).
pub const MAX_CELLS_PER_AXIS: usize = 512;

/// The largest half-width of a grid (m or any length unit).
pub const MAX_HALF_WIDTH: f64 = 1e9;

/// Occupancy of the cubes of side `size` over `[-half, half]^3`.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    size: f64,
    half: f64,
    n: usize,
    bits: Vec<u64>,
    pending: Vec<u32>,
}

impl OccupancyGrid {
    /// A grid of cubes of side `size` covering `[-half, half]^3`: both finite and positive,
    /// `half` at most [`MAX_HALF_WIDTH`], `size` at most `2 half`, and at most [`MAX_CELLS_PER_AXIS`] cells per axis
    /// (`ceil(2 half / size) + 1`); the bit array is allocated on the first settled insert.
    pub fn new(size: f64, half: f64) -> Result<Self, InputError> {
        input::positive("grid half-width", half, MAX_HALF_WIDTH)?;
        input::positive("voxel size", size, 2.0 * half)?;
        // In floating point first, so that a tiny voxel cannot overflow the cast or the sum.
        let cells = (2.0 * half / size).ceil();
        if cells.is_nan() || cells > (MAX_CELLS_PER_AXIS - 1) as f64 {
            let smallest = 2.0 * half / (MAX_CELLS_PER_AXIS - 1) as f64;
            return Err(InputError::OutOfRange {
                name: "voxel size",
                index: input::At(None),
                value: size,
                min: smallest,
                max: 2.0 * half,
            });
        }
        let n = cells as usize + 1;
        Ok(Self { size, half, n, bits: Vec::new(), pending: Vec::new() })
    }

    /// Voxel side.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Half-width of the covered cube.
    pub fn half(&self) -> f64 {
        self.half
    }

    /// Cells per axis.
    pub fn cells_per_axis(&self) -> usize {
        self.n
    }

    /// The cell index of `p` (x fastest), if `p` lies inside the grid; NaN fails the range test.
    /// Grids of the same size and extent give the same index, so a sweep that fills several
    /// (all points, and those clear of a body) computes it once ([`OccupancyGrid::insert_cell`]).
    #[inline]
    pub fn cell(&self, p: &Point3<f64>) -> Option<u32> {
        self.cell_coords(p).and_then(|c| self.index_of(c))
    }

    /// The cell coordinates (x, y, z) of `p`, if `p` lies inside the grid; NaN fails the range
    /// test.
    #[inline]
    pub fn cell_coords(&self, p: &Point3<f64>) -> Option<[usize; 3]> {
        let mut out = [0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            let c = (p[k] + self.half) / self.size;
            // For c >= 0 the truncating cast is the floor (no libm call), and floor(c) < n
            // exactly when c < n, as n is an integer.
            if !(c >= 0.0 && c < self.n as f64) {
                return None;
            }
            *o = c as usize;
        }
        Some(out)
    }

    /// The index of the cell at coordinates `c`, if each is below [`Self::cells_per_axis`] (as
    /// [`Self::cell_coords`] gives them).
    #[inline]
    pub fn index_of(&self, [x, y, z]: [usize; 3]) -> Option<u32> {
        let n = self.n;
        // n <= 512, so the index < 512^3 < 2^32: no overflow.
        (x < n && y < n && z < n).then(|| ((z * n + y) * n + x) as u32)
    }

    /// The cell of this grid holding the points of cell `fine` of `finer`, when this grid halves
    /// `finer` (the same extent, twice the voxel side): the fine coordinates halved. It is
    /// the index [`Self::cell`] gives for every point of the fine cell, bit for bit: with
    /// `x = p + half`, `x / (2 s)` rounds to exactly half of `x / s` (scaling by two is exact),
    /// `floor(y / 2) = floor(floor(y) / 2)` for `y >= 0`, and a fine cell inside its grid
    /// halves to a cell inside this one. `None` if this grid does not halve `finer` or the
    /// halved coordinates lie outside it.
    #[inline]
    pub fn halved_cell(&self, finer: &OccupancyGrid, fine: [usize; 3]) -> Option<(u32, [usize; 3])> {
        let halves = self.half == finer.half && self.size == 2.0 * finer.size;
        if !halves {
            return None;
        }
        let c = fine.map(|v| v / 2);
        Some((self.index_of(c)?, c))
    }

    /// Marks cell `cell` ([`OccupancyGrid::cell`]); an index outside the grid is ignored.
    #[inline]
    pub fn insert_cell(&mut self, cell: u32) {
        if (cell as usize) < self.n * self.n * self.n {
            self.pending.push(cell);
        }
    }

    /// The cell coordinates of an index.
    fn coords(&self, idx: usize) -> [usize; 3] {
        [idx % self.n, (idx / self.n) % self.n, idx / (self.n * self.n)]
    }

    /// The coordinates of cell `cell`, if it lies in the grid (the inverse of
    /// [`Self::index_of`]).
    pub fn coords_of(&self, cell: u32) -> Option<[usize; 3]> {
        ((cell as usize) < self.n * self.n * self.n).then(|| self.coords(cell as usize))
    }

    /// The corners `(min, max)` of the cube of the cell at coordinates `c`, if `c` lies in the
    /// grid: the points whose [`Self::cell_coords`] are `c` fill it (up to rounding on its
    /// faces).
    pub fn cell_bounds(&self, c: [usize; 3]) -> Option<(Point3<f64>, Point3<f64>)> {
        self.index_of(c)?;
        let lo = c.map(|v| v as f64 * self.size - self.half);
        let hi = c.map(|v| (v as f64 + 1.0) * self.size - self.half);
        Some((Point3::from(lo), Point3::from(hi)))
    }

    /// The cells sharing a face with the cell at coordinates `c` (up to 6; fewer on the grid's
    /// border), in index order.
    pub fn face_neighbours(&self, c: [usize; 3]) -> impl Iterator<Item = u32> + '_ {
        // In index order: -z, -y, -x, +x, +y, +z (x varies fastest).
        [(2, false), (1, false), (0, false), (0, true), (1, true), (2, true)].into_iter().filter_map(
            move |(axis, up)| {
                let mut d = c;
                d[axis] = if up { c[axis].checked_add(1)? } else { c[axis].checked_sub(1)? };
                self.index_of(d)
            },
        )
    }

    /// Whether cell `cell` is occupied (buffered cells included).
    pub fn is_occupied(&self, cell: u32) -> bool {
        self.bit(cell) || self.pending.contains(&cell)
    }

    /// The occupied cells, in index order.
    pub fn occupied_cells(&self) -> Vec<u32> {
        if !self.pending.is_empty() {
            return self.clone().settled().occupied_cells();
        }
        let mut out = Vec::new();
        for (w, &bits) in self.bits.iter().enumerate() {
            out.extend((0..64).filter(|b| bits >> b & 1 == 1).map(|b| (w * 64 + b) as u32));
        }
        out
    }

    /// Marks the cell holding `p` (points outside the grid or not finite are ignored).
    #[inline]
    pub fn insert(&mut self, p: &Point3<f64>) {
        if let Some(i) = self.cell(p) {
            self.pending.push(i);
        }
    }

    /// Moves the buffered cells into the bit array.
    pub fn settle(&mut self) {
        if self.pending.is_empty() {
            return;
        }
        if self.bits.is_empty() {
            self.bits = vec![0; (self.n * self.n * self.n).div_ceil(64)];
        }
        for &i in &self.pending {
            self.bits[i as usize / 64] |= 1 << (i % 64);
        }
        self.pending.clear();
    }

    /// The grid with every buffered cell settled.
    pub fn settled(mut self) -> Self {
        self.settle();
        self
    }

    fn bit(&self, i: u32) -> bool {
        self.bits.get(i as usize / 64).is_some_and(|w| w >> (i % 64) & 1 == 1)
    }

    /// Whether the cell holding `p` is occupied.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.cell(p).is_some_and(|i| self.is_occupied(i))
    }

    /// Occupied cells.
    pub fn len(&self) -> usize {
        if self.pending.is_empty() {
            self.bits.iter().map(|w| w.count_ones() as usize).sum()
        } else {
            self.clone().settled().len()
        }
    }

    /// Whether no cell is occupied.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty() && self.bits.iter().all(|&w| w == 0)
    }

    /// Occupied volume, `len * size^3`.
    pub fn volume(&self) -> f64 {
        self.len() as f64 * self.size.powi(3)
    }

    /// Centres of the occupied cells, in index order (x fastest).
    pub fn centres(&self) -> Vec<Point3<f64>> {
        let centre = |c: usize| (c as f64 + 0.5) * self.size - self.half;
        self.occupied_cells()
            .into_iter()
            .map(|i| {
                let c = self.coords(i as usize);
                Point3::new(centre(c[0]), centre(c[1]), centre(c[2]))
            })
            .collect()
    }

    /// Adds the cells of `later` (a grid of the same size and extent; a different one is
    /// ignored, as the sweep never builds one).
    pub fn merge_from(&mut self, mut later: Self) {
        if later.n != self.n || later.size != self.size || later.half != self.half {
            return;
        }
        self.settle();
        if self.bits.is_empty() {
            later.settle();
            self.bits = later.bits;
            return;
        }
        // Set `later`'s buffered cells straight into our bits: a chunk of a sweep holds a few
        // thousand cells, so allocating and OR-ing a whole bit array for it would cost more
        // than the cells themselves (and run on the one thread that merges).
        for &i in &later.pending {
            self.bits[i as usize / 64] |= 1 << (i % 64);
        }
        for (a, b) in self.bits.iter_mut().zip(&later.bits) {
            *a |= b;
        }
    }
}

impl Reduce<Option<Point3<f64>>> for OccupancyGrid {
    fn add(&mut self, _index: usize, item: &Option<Point3<f64>>) {
        if let Some(p) = item {
            self.insert(p);
        }
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(later);
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn halved_cells_are_the_cells_of_the_coarser_grid() {
        let fine = OccupancyGrid::new(0.01, 1.23).unwrap();
        let mid = OccupancyGrid::new(0.02, 1.23).unwrap();
        let coarse = OccupancyGrid::new(0.04, 1.23).unwrap();
        let other = OccupancyGrid::new(0.04, 1.5).unwrap();
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.6 - 1.3
        };
        let mut inside = 0;
        for i in 0..200_000 {
            // Random points, and points on the fine cells' faces (where rounding would show).
            let p = if i % 2 == 0 {
                Point3::new(next(), next(), next())
            } else {
                Point3::new(-1.23 + 0.01 * (i % 246) as f64, -1.23 + 0.01 * ((i / 7) % 246) as f64, next())
            };
            let Some(c) = fine.cell_coords(&p) else { continue };
            inside += 1;
            let (m, mc) = mid.halved_cell(&fine, c).unwrap();
            assert_eq!(Some(m), mid.cell(&p), "{p:?}");
            let (k, _) = coarse.halved_cell(&mid, mc).unwrap();
            assert_eq!(Some(k), coarse.cell(&p), "{p:?}");
            assert_eq!(fine.index_of(c), fine.cell(&p));
        }
        assert!(inside > 150_000);
        assert!(other.halved_cell(&mid, [0, 0, 0]).is_none());
        assert!(coarse.halved_cell(&fine, [0, 0, 0]).is_none());
        assert!(
            mid.halved_cell(&fine, [usize::MAX; 3]).is_none() && fine.index_of([usize::MAX, 0, 0]).is_none()
        );
    }
    use super::*;
    use crate::sweep::reduce;

    #[test]
    fn dense_grid_agrees_with_the_hash_set() {
        let pts: Vec<Point3<f64>> = (0..5000)
            .map(|i| {
                let f = |k: f64| (i as f64 * k).sin() * 0.9;
                Point3::new(f(1.3), f(2.7), f(0.77))
            })
            .collect();
        let grid = reduce(pts.len(), || OccupancyGrid::new(0.1, 1.0).unwrap(), |i| Some(pts[i]));
        // The independent reference: the integer cells floor(p / 0.1) in a hash set. The grid's
        // cells are offset by `half` = 10 cells: the same partition of space.
        let cell = |p: &Point3<f64>| p.coords.map(|c| (c / 0.1).floor() as i64);
        let set: std::collections::HashSet<_> = pts.iter().map(cell).collect();
        assert_eq!(grid.len(), set.len());
        for c in grid.centres() {
            assert!(set.contains(&cell(&c)));
        }
    }

    #[test]
    fn cells_know_their_bounds_and_neighbours() {
        let mut g = OccupancyGrid::new(0.1, 1.0).unwrap();
        let n = g.cells_per_axis();
        for idx in [0u32, 1, 57, (n * n * n - 1) as u32] {
            let c = g.coords_of(idx).unwrap();
            assert_eq!(g.index_of(c), Some(idx));
            let (lo, hi) = g.cell_bounds(c).unwrap();
            assert_eq!(g.cell(&Point3::from((lo.coords + hi.coords) * 0.5)), Some(idx));
            // Every neighbour's cube shares a face with this one, and there are 6 inside the grid.
            let nb: Vec<u32> = g.face_neighbours(c).collect();
            let inner = c.iter().all(|&v| v > 0 && v + 1 < n);
            assert!(!inner || nb.len() == 6, "{c:?}: {}", nb.len());
            assert!(nb.windows(2).all(|w| w[0] < w[1]) && !nb.contains(&idx));
            for k in nb {
                let d = g.coords_of(k).unwrap();
                assert_eq!((0..3).map(|a| c[a].abs_diff(d[a])).sum::<usize>(), 1, "{c:?} {d:?}");
            }
        }
        assert_eq!(g.face_neighbours([0, 0, 0]).count(), 3);
        assert_eq!(g.face_neighbours([1, 1, 1]).count(), 6);
        assert!(g.coords_of((n * n * n) as u32).is_none());
        assert!(g.cell_bounds([n, 0, 0]).is_none() && g.cell_bounds([usize::MAX; 3]).is_none());
        g.insert(&Point3::new(0.05, 0.05, 0.05));
        g.insert(&Point3::new(-0.95, 0.05, 0.05));
        let cells = g.occupied_cells();
        assert_eq!(cells.len(), 2);
        assert!(cells.iter().all(|&c| g.is_occupied(c)) && !g.is_occupied(cells[0] + 1));
        assert_eq!(g.clone().settled().occupied_cells(), cells);
    }

    #[test]
    fn bad_sizes_are_refused() {
        for (size, half) in [(0.0, 1.0), (f64::NAN, 1.0), (0.1, f64::INFINITY), (0.1, -1.0), (1e-300, 1.0)] {
            assert!(OccupancyGrid::new(size, half).is_err(), "{size} {half}");
        }
        let mut g = OccupancyGrid::new(0.5, 1.0).unwrap();
        g.insert(&Point3::new(f64::NAN, 0.0, 0.0));
        assert!(g.is_empty());
    }
}
