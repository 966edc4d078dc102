//! Thread-count independence: the same sweep on a 1-thread and a 2-thread pool gives the same
//! bits (the in-process equivalent of `RAYON_NUM_THREADS=1` vs `2`).

use kin_core::rotation::rotation_distance;
use kin_core::so3::{So3Grid, random_rotation};
use nalgebra::{Point3, Rotation3};
use workspace_sweep::sweep::{Coverage, Extremum, Histogram, Stats, reduce};
use workspace_sweep::voxel::OccupancyGrid;

fn on_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(f)
}

/// A sweep whose floating-point sums depend on the order of addition.
fn sweep() -> String {
    let g = So3Grid::new(24, 12, 24).unwrap();
    let id = Rotation3::identity();
    let (cov, (stats, (hist, (ext, vox)))) = reduce(
        g.len(),
        || {
            (
                Coverage::default(),
                (
                    Stats::default(),
                    (
                        Histogram::new(0.0, 3.2, 16).unwrap(),
                        (Extremum::<usize>::min(), OccupancyGrid::new(0.0625, 2.0).unwrap()),
                    ),
                ),
            )
        },
        |i| {
            let s = g.sample(i);
            let a = rotation_distance(&id, &s.rotation);
            let q = random_rotation(11, i as u64);
            let p = Point3::from(q * nalgebra::Vector3::new(1.0, 0.3, 0.1) * (a / 3.0));
            ((a < 1.0, s.weight), (a.sin() * 1e-3, ((a, s.weight), ((a.cos(), i), Some(p)))))
        },
    );
    format!(
        "{:?} {:?} {:?} {:?} {:?} {:?}",
        cov.fraction().to_bits(),
        stats.sum.to_bits(),
        hist.bins().iter().map(|b| b.to_bits()).collect::<Vec<_>>(),
        (ext.value().map(f64::to_bits), ext.index(), ext.sample()),
        (
            vox.len(),
            vox.centres()
                .iter()
                .fold(0u64, |h, c| h.rotate_left(5) ^ c.x.to_bits() ^ c.y.to_bits() ^ c.z.to_bits())
        ),
        stats.mean().to_bits()
    )
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let one = on_threads(1, sweep);
    let two = on_threads(2, sweep);
    let three = on_threads(3, sweep);
    assert_eq!(one, two);
    assert_eq!(one, three);
}
