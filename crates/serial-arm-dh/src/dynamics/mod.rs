//! Rigid-body dynamics of DH chains: the Lagrangian form of Korayem Eq. (5-1), recursive
//! Newton-Euler, the composite-rigid-body mass matrix and forward dynamics. General: any DH
//! chain with any link inertias (Korayem's own model is in [`crate::korayem::anthropometry`]).
//!
//! | what | function | source |
//! |---|---|---|
//! | link inertial parameters | [`LinkInertia`] | — |
//! | a DH chain with inertias | [`DynamicChain`] | Korayem Eq. (3-1), (3-2) |
//! | `H`, `∂H/∂θ`, `h_ijk`, `G`, `Q = τ + Jᵀ F_ext` | [`DynamicChain::lagrange_terms`], [`LagrangeTerms`] | Korayem Eq. (5-1); Asada and Slotine 1986 |
//! | inverse dynamics, `O(N)` | [`DynamicChain::inverse_dynamics`] | Luh, Walker, Paul 1980 |
//! | mass matrix, `O(N²)` | [`DynamicChain::mass_matrix`] | Walker and Orin 1982 |
//! | forward dynamics, RK4 | [`DynamicChain::forward_dynamics`], [`DynamicChain::rk4_step`] | — |
//!
//! **Invariants** (tested): the recursions agree with the Lagrangian form to 1e-9 on random
//! states; `H` is symmetric positive definite; `Ḣ − 2C` is skew-symmetric; energy is conserved
//! by a torque-free simulation. Every evaluation is allocation-free on stack types.

mod crba;
mod elementary;
mod error;
mod forward;
mod inertia;
mod lagrange;
mod model;
mod rnea;
#[cfg(test)]
mod tests;

pub use error::{DynamicsError, Result};
pub use forward::JointState;
pub use inertia::{LinkInertia, MAX_INERTIA, MAX_MASS_KG, Wrench};
pub use lagrange::LagrangeTerms;
pub use model::{DynamicChain, STANDARD_GRAVITY, split_dh_link};
