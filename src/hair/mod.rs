//! CPU hair data: the groom model, the Yuksel `.hair` format and the procedural groom generator.
//!
//! No Vulkan here: everything in this module is plain data and pure functions, so it can be
//! tested without a GPU and reused by every render technique.

pub mod apportion;
pub mod bspline;
pub mod follow;
pub mod follow_groom;
pub mod format;
pub mod generate;
mod groom;
pub mod import;
pub mod orient;
pub mod prep;
pub mod sim;
pub mod tressfx;

pub use format::{read_hair_file, write_hair_file, HairError, HairFile};
pub use groom::{Groom, GroomStats};
