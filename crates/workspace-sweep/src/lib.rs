//! # workspace-sweep: the sweep engine and the figure data model
//!
//! * [`sweep`]: a deterministic rayon map-reduce over `0..n` ([`sweep::reduce`]) with
//!   accumulators that reduce on the fly ([`sweep::Extremum`] with the arg-min/arg-max and its
//!   sample, [`sweep::Stats`], [`sweep::Histogram`], [`sweep::Coverage`] for weighted coverage
//!   fractions), and one-parameter design sweeps ([`sweep::design_sweep`]).
//! * [`voxel`]: occupancy and volume of point sets, and their convergence at halving voxel sizes.
//! * [`figure`]: tables with units, plots and headline numbers that mechanism crates compute and
//!   the xtask writes out.
//! * [`mechanism`]: the one registration a mechanism crate implements ([`mechanism::Registration`]:
//!   names, design, figures, metric groups, 3D scene), and the `dyn` [`mechanism::Mechanism`] every command
//!   uses.
//! * [`explore`]: design-space exploration over any registered mechanism's metrics.
//! * [`export`]: the simulator exports' general machinery (the XML element builder, MJCF
//!   pieces and keyframes, the telescopic leg of a closed loop, the MJCF tree as URDF, and
//!   [`export::ExportError`]); each mechanism's builder lives in its own crate.
//!
//! **Invariant:** every result is bit-identical whatever the thread count: chunks are fixed
//! ([`sweep::CHUNK`]) and merged in index order; voxel sets are emitted sorted.
//!
//! ```
//! use workspace_sweep::sweep::{reduce, Coverage};
//! use kin_core::so3::{So3Grid, fraction_within_angle};
//! use kin_core::rotation::rotation_distance;
//! let g = So3Grid::new(32, 16, 32).unwrap();
//! let alpha = core::f64::consts::FRAC_PI_2;
//! let c = reduce(g.len(), Coverage::default, |i| {
//!     let s = g.sample(i);
//!     (rotation_distance(&nalgebra::Rotation3::identity(), &s.rotation) <= alpha, s.weight)
//! });
//! assert!((c.fraction() - fraction_within_angle(alpha)).abs() < 0.01);
//! ```

pub mod explore;
pub mod export;
pub mod figure;
pub mod figures;
pub mod mechanism;
pub mod scene;
pub mod sweep;
pub mod voxel;
