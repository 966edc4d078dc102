//! Voxel occupancy and volume of point sets, and the convergence of the volume as voxels halve.
//!
//! A point set sampled from a solid (a reachable workspace) has no volume of its own: the
//! voxel estimate counts the cubes of side `h` that hold at least one point. It overestimates
//! by a boundary layer of order `h * area` when the sampling is dense, and underestimates
//! interior holes when it is sparse; [`volume_convergence`] reports it at halving sizes so a
//! reader sees where it settles.
//!
//! Two containers: [`VoxelSet`], a hash set of cells over an unbounded domain, and
//! [`OccupancyGrid`] ([`dense`]), a bit per cell of a bounded cube, faster when the points are
//! known to lie in a box (a workspace inside its reach).

use std::collections::HashSet;

use nalgebra::Point3;

use crate::sweep::Reduce;

pub mod dense;
pub use dense::OccupancyGrid;

/// The set of occupied voxels of side `size`, keyed by integer cell coordinates.
///
/// The cells live in a `HashSet` (fast inserts; its *contents* do not depend on the order of
/// insertion), and every output is sorted: [`VoxelSet::cells`] yields them in lexicographic
/// order, so nothing that reaches a table depends on hashing.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelSet {
    size: f64,
    cells: HashSet<[i64; 3]>,
}

impl VoxelSet {
    /// An empty set of voxels of side `size` (> 0 and finite, else `None`).
    pub fn new(size: f64) -> Option<Self> {
        (size > 0.0 && size.is_finite()).then(|| Self { size, cells: HashSet::new() })
    }

    /// Voxel side.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// The cell holding `p`.
    #[inline]
    pub fn cell_of(&self, p: &Point3<f64>) -> [i64; 3] {
        [(p.x / self.size).floor() as i64, (p.y / self.size).floor() as i64, (p.z / self.size).floor() as i64]
    }

    /// Marks the voxel holding `p` (non-finite points are ignored).
    #[inline]
    pub fn insert(&mut self, p: &Point3<f64>) {
        if p.coords.iter().all(|c| c.is_finite()) {
            self.cells.insert(self.cell_of(p));
        }
    }

    /// Whether the voxel holding `p` is occupied.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.cells.contains(&self.cell_of(p))
    }

    /// Occupied voxels.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether no voxel is occupied.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Occupied volume, `len * size^3`.
    pub fn volume(&self) -> f64 {
        self.cells.len() as f64 * self.size.powi(3)
    }

    /// The occupied cells in (x, y, z) lexicographic order.
    pub fn cells(&self) -> Vec<[i64; 3]> {
        let mut v: Vec<[i64; 3]> = self.cells.iter().copied().collect();
        v.sort_unstable();
        v
    }

    /// The centre of a cell.
    pub fn centre(&self, cell: &[i64; 3]) -> Point3<f64> {
        Point3::new(
            (cell[0] as f64 + 0.5) * self.size,
            (cell[1] as f64 + 0.5) * self.size,
            (cell[2] as f64 + 0.5) * self.size,
        )
    }
}

impl Reduce<Option<Point3<f64>>> for VoxelSet {
    fn add(&mut self, _index: usize, item: &Option<Point3<f64>>) {
        if let Some(p) = item {
            self.insert(p);
        }
    }
    fn merge(&mut self, later: Self) {
        if later.cells.len() > self.cells.len() {
            let mut bigger = later.cells;
            bigger.extend(self.cells.drain());
            self.cells = bigger;
        } else {
            self.cells.extend(later.cells);
        }
    }
}

/// Several voxel sizes at once, so one sweep gives the whole convergence table.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelLadder {
    /// One set per size, largest first.
    pub sets: Vec<VoxelSet>,
}

impl VoxelLadder {
    /// Sizes `coarsest, coarsest/2, ...` (`levels` of them); `None` if `coarsest` is not positive.
    pub fn halving(coarsest: f64, levels: usize) -> Option<Self> {
        let sets = (0..levels)
            .map(|k| VoxelSet::new(coarsest / f64::powi(2.0, k as i32)))
            .collect::<Option<Vec<_>>>()?;
        Some(Self { sets })
    }

    /// `(size, occupied voxels, volume)` for each level, largest voxel first.
    pub fn table(&self) -> Vec<(f64, usize, f64)> {
        self.sets.iter().map(|s| (s.size(), s.len(), s.volume())).collect()
    }
}

impl Reduce<Option<Point3<f64>>> for VoxelLadder {
    fn add(&mut self, index: usize, item: &Option<Point3<f64>>) {
        for s in &mut self.sets {
            s.add(index, item);
        }
    }
    fn merge(&mut self, later: Self) {
        for (s, l) in self.sets.iter_mut().zip(later.sets) {
            s.merge(l);
        }
    }
}

/// The voxel volume of `points` at sizes `coarsest / 2^k`, `k = 0..levels`.
pub fn volume_convergence(points: &[Point3<f64>], coarsest: f64, levels: usize) -> Vec<(f64, usize, f64)> {
    let Some(mut ladder) = VoxelLadder::halving(coarsest, levels) else {
        return Vec::new();
    };
    for (i, p) in points.iter().enumerate() {
        ladder.add(i, &Some(*p));
    }
    ladder.table()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::reduce;

    #[test]
    fn unit_cube_volume_converges() {
        // A dense lattice in [0, 1)^3 fills exactly the voxels of the cube at every size 1/2^k.
        let n = 64;
        let pts: Vec<Point3<f64>> = (0..n * n * n)
            .map(|i| {
                let (a, b, c) = (i % n, (i / n) % n, i / (n * n));
                Point3::new(
                    (a as f64 + 0.5) / n as f64,
                    (b as f64 + 0.5) / n as f64,
                    (c as f64 + 0.5) / n as f64,
                )
            })
            .collect();
        for (size, count, vol) in volume_convergence(&pts, 0.5, 4) {
            assert!((vol - 1.0).abs() < 1e-12, "size {size}: {count} voxels, volume {vol}");
        }
        let ladder = reduce(pts.len(), || VoxelLadder::halving(0.25, 2).unwrap(), |i| Some(pts[i]));
        assert_eq!(ladder.sets[1].len(), 512);
    }

    #[test]
    fn bad_sizes_and_points_are_rejected() {
        assert!(VoxelSet::new(0.0).is_none());
        assert!(VoxelSet::new(f64::NAN).is_none());
        let mut v = VoxelSet::new(1.0).unwrap();
        v.insert(&Point3::new(f64::NAN, 0.0, 0.0));
        assert!(v.is_empty());
    }
}
