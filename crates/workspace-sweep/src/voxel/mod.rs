//! Voxel occupancy and volume of point sets.
//!
//! A point set sampled from a solid (a reachable workspace) has no volume of its own: the
//! voxel estimate counts the cubes of side `h` that hold at least one point. It overestimates
//! by a boundary layer of order `h * area` when the sampling is dense, and underestimates
//! interior holes when it is sparse; the Korayem workspace figures report it at halving sizes
//! (`serial_arm_dh::workspace::convergence`) so a reader sees where it settles.
//!
//! The container is [`OccupancyGrid`] ([`dense`]), a bit per cell of a bounded cube: the points
//! of a workspace lie inside its reach, so a box is always known.

pub mod dense;
pub use dense::OccupancyGrid;
