//! The compute-generated techniques: `lines` and `ribbons`.

pub mod draw;
pub mod strands;
