//! The tessellated techniques (thesis chapter 6): `tess` and `tess-lines`.

pub mod budget;
pub mod layout;
pub mod pass;
pub mod patch_shape;
