//! vkhair: real-time strand hair rendering on Vulkan.
//!
//! Layers, one direction: [`gpu`] (the only module with `unsafe`) owns Vulkan objects;
//! [`hair`] and [`scene`] are CPU data with no Vulkan; [`render`] builds passes from safe `gpu`
//! types; [`viewer`] is the (safe) windowed front end.
#![deny(unsafe_code)]

pub mod bench;
pub mod cli;
pub mod gpu;
pub mod hair;
pub mod render;
pub mod scene;
pub mod viewer;
