//! Image metrics over rendered frames: how faithfully a technique draws a groom, the
//! anti-aliasing error of the transparency modes, and the golden-image difference of render
//! tests.

pub mod aa_error;
pub mod fidelity;
pub mod image_diff;
