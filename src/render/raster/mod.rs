//! The compute-rasterized technique: `raster`.

pub mod light_pass;
pub mod main_pass;
pub mod words;
