//! Image metrics over rendered frames: how faithfully a technique draws a groom, and the
//! anti-aliasing error of the transparency modes.

pub mod aa_error;
pub mod fidelity;
