//! The shaderc crate, for vkhair's `build.rs`, with what it needs linked next to it.
//!
//! Using shaderc through this crate is what makes the link lines of this crate's build script
//! reach the binary that calls shaderc (a dependency nobody names is not linked at all); see
//! `build.rs` and [`plan`] for what it links and why.

pub use shaderc;

#[doc(hidden)]
pub mod plan;
