//! The groom, its units and axes, and the head it grows on.

use crate::hair::import::{ImportOptions, UpAxis};
use crate::hair::tressfx::FollowRequest;
use crate::scene::{Scene, SceneError};
use clap::Args;
use std::path::PathBuf;

/// The scene's files.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Groom")]
pub struct GroomArgs {
    /// Groom file (.hair, .tfx, .tfxproj, .data, .usda, .usdc, .usdz). Default: the built-in
    /// groom.
    #[arg(long)]
    pub hair: Option<PathBuf>,
    /// Head mesh (.obj). Default: the built-in head with the built-in groom, none otherwise.
    #[arg(long)]
    pub head: Option<PathBuf>,
    /// How the groom file's units and axes map to the scene's.
    #[command(flatten)]
    pub import: ImportArgs,
    /// TressFX's follow hairs around a `.tfx`'s guide strands.
    #[command(flatten)]
    pub follow: FollowArgs,
}

impl GroomArgs {
    /// Loads the scene these options name.
    pub fn load(&self) -> Result<Scene, SceneError> {
        crate::scene::load_groom_scene(
            self.hair.as_deref(),
            self.head.as_deref(),
            &self.import.options(),
            &self.follow.request(),
        )
    }
}

/// TressFX's follow hairs: the strands of a `.tfx` are guides, and TressFX generates follow
/// hairs around each at load time (a `.tfxproj` gives each section's parameters; these flags
/// override them). Defaults: docs/formats.md.
#[derive(Debug, Clone, Copy, Default, Args)]
#[command(next_help_heading = "Groom")]
pub struct FollowArgs {
    /// TressFX follow hairs per guide strand (0: the guides alone; default: 4, more for a
    /// sparse groom, at most 15, or the project's).
    #[arg(long, allow_negative_numbers = true, value_parser = super::number::count(0u32..=64, "follow hairs per guide"))]
    pub follow_per_guide: Option<u32>,
    /// Half-width of the square of follow-hair roots around a guide's root, scene units
    /// (default: half the median spacing of the guide roots, or the project's).
    #[arg(long, allow_negative_numbers = true, value_parser = super::number::non_negative("scene units"))]
    pub follow_radius: Option<f32>,
    /// How much farther apart follow hairs are at the tip than at the root, as TressFX's
    /// tipSeparationFactor: the offset grows by 1 + this from root to tip (default 1, or the
    /// project's).
    #[arg(long, allow_negative_numbers = true, value_parser = super::number::within(0.0..=100.0, "times the root offset"))]
    pub tip_separation: Option<f32>,
}

impl FollowArgs {
    /// What these flags ask of the follow hairs.
    pub fn request(&self) -> FollowRequest {
        FollowRequest {
            per_guide: self.follow_per_guide,
            radius: self.follow_radius,
            tip_separation: self.tip_separation,
        }
    }
}

/// How a groom file's units and axes map to the scene's (applied to the groom only).
#[derive(Debug, Clone, Copy, Args)]
#[command(next_help_heading = "Groom")]
pub struct ImportArgs {
    /// Multiply the groom's points and thickness by this (file units to scene units, e.g. 100
    /// for metres to the default scene's centimetres).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = super::number::positive("scene units per file unit"))]
    pub scale: f32,
    /// Up axis of the groom file: auto (detected from the groom, see `vkhair info`; a USD
    /// stage's own upAxis is applied when reading, and auto then keeps it), y, or z (converted
    /// to y-up: (x, y, z) -> (x, z, -y), on top of what the file declares).
    #[arg(long, default_value_t = UpAxis::Auto, ignore_case = true)]
    pub up: UpAxis,
    /// Fiber diameter in scene units for every point, replacing the file's (default: the
    /// file's, unless it is a uniform placeholder implausible for the groom's size).
    #[arg(long, allow_negative_numbers = true, value_parser = super::number::positive("scene units"))]
    pub thickness: Option<f32>,
}

impl ImportArgs {
    /// The import options these flags ask for (the placeholder thickness fixed).
    pub fn options(&self) -> ImportOptions {
        ImportOptions {
            scale: self.scale,
            up: self.up,
            thickness: self.thickness,
            fix_placeholder_thickness: true,
        }
    }
}
