//! The figure pipeline as a library, so the cross-crate tests can check the registry and the
//! renderer: [`registry::all`] lists every figure, [`plot::render_svg`] draws one.

pub mod explore;
pub mod plot;
pub mod registry;
