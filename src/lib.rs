//! vkhair: real-time strand hair rendering on Vulkan.
//!
//! Layers, one direction: [`gpu`] (the only module with `unsafe`) owns Vulkan objects;
//! [`hair`] and [`scene`] are CPU data with no Vulkan; [`render`] builds passes from safe `gpu`
//! types; [`viewer`] is the (safe) windowed front end.
//!
//! `gpu`, `render`, `viewer`, `bench` and `cli` need the default `renderer` feature (Vulkan,
//! the window, shaderc at build time); without it the crate is the CPU side alone, `hair` and
//! `scene` (the file readers, the groom model and its preparation), which is what the fuzz
//! targets build.
#![deny(unsafe_code)]

/// `Display` as the command-line name that clap's `ValueEnum` derive gives each variant, so
/// a choice is written as it is typed.
#[cfg(feature = "renderer")]
macro_rules! display_as_value_name {
    ($t:ty) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                let value = clap::ValueEnum::to_possible_value(self);
                f.write_str(value.expect("no variant is skipped").get_name())
            }
        }
    };
}

#[cfg(feature = "renderer")]
pub mod bench;
#[cfg(feature = "renderer")]
pub mod cli;
pub mod geometry;
#[cfg(feature = "renderer")]
pub mod gpu;
pub mod hair;
#[cfg(feature = "renderer")]
pub mod metrics;
#[cfg(feature = "renderer")]
pub mod render;
pub mod scene;
#[cfg(feature = "renderer")]
pub mod viewer;
