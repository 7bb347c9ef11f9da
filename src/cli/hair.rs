//! The render options: the frame, the technique, and the hair's options in groups, each group
//! turning into its part of [`RenderSettings`] with its ranges checked.

use super::number;
use crate::hair::sim::{Motion, SimSettings};
use crate::render::transparency::kbuffer;
use crate::render::{
    Interpolation, RenderSettings, ShadingModel, ShadingRate, ShadowMode, Technique, Transparency,
};
use crate::scene::GuideSource;
use clap::Args;
use std::path::PathBuf;

/// The most follow strands a frame takes.
pub const MAX_STRANDS: u32 = 64 * 1024 * 1024;
/// The most segments a follow strand takes.
pub const MAX_SEGMENTS: u32 = 4096;

/// The frame and its camera.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Frame")]
pub struct FrameArgs {
    /// Frame width, pixels (the window's in the viewer).
    #[arg(long, default_value_t = 1280, allow_negative_numbers = true, value_parser = number::count(1u32..=16384, "pixels"))]
    pub width: u32,
    /// Frame height, pixels.
    #[arg(long, default_value_t = 720, allow_negative_numbers = true, value_parser = number::count(1u32..=16384, "pixels"))]
    pub height: u32,
    /// Scene time of the (first) frame, seconds: drives the orbiting light and the simulation.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = number::finite("seconds"))]
    pub time: f32,
    /// MSAA samples (1 or 4).
    #[arg(long, default_value_t = 4, value_parser = super::parse_msaa)]
    pub msaa: u32,
    /// Move the framed camera this many times as far from the scene.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = number::positive("times the framed distance"))]
    pub camera_distance: f32,
}

/// Where the guide strands come from.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Guides")]
pub struct GuideArgs {
    /// Guide strands picked from the groom (default: as many as cover it, from 418 up).
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(3usize..=1 << 24, "guide strands"))]
    pub guides: Option<usize>,
    /// A hand-made growth mesh (.obj, any polygons): its vertices pick the guide strands.
    #[arg(long, conflicts_with_all = ["guides", "prep"])]
    pub growth_mesh: Option<PathBuf>,
    /// A `vkhair prep` output folder: its growth mesh picks the guide strands.
    #[arg(long, conflicts_with = "guides")]
    pub prep: Option<PathBuf>,
}

/// The follow strands.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Follow strands")]
pub struct StrandArgs {
    /// Follow strands in total (default: the groom's strand count).
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(1u32..=MAX_STRANDS, "follow strands"))]
    pub strands: Option<u32>,
    /// Segments per follow strand.
    #[arg(long, default_value_t = 30, allow_negative_numbers = true, value_parser = number::count(1u32..=MAX_SEGMENTS, "segments per strand"))]
    pub segments: u32,
    /// How follow strands are made from the guides.
    #[arg(long, default_value = "groom")]
    pub interp: Interpolation,
    /// Fraction of multi-strand follow strands with --interp mix.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true, value_parser = number::within(0.0..=1.0, "a fraction of the follow strands"))]
    pub mix: f32,
    /// Radius of the follow-strand disc around every guide root (single-strand), scene units
    /// (default: each guide's, measured from the strands it stands for).
    #[arg(long, allow_negative_numbers = true, value_parser = number::non_negative("scene units"))]
    pub radius: Option<f32>,
    /// Distance LOD: fewer, wider follow strands and fewer segments far away.
    #[arg(long)]
    pub lod: bool,
    /// Distance of full detail for --lod, scene units (default: the framed camera's).
    #[arg(long, allow_negative_numbers = true, value_parser = number::positive("scene units"))]
    pub lod_distance: Option<f32>,
    /// Keep tessellated patches outside the view frustum (culling is on by default).
    #[arg(long)]
    pub no_cull: bool,
}

/// How hair is lit.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Shading")]
pub struct ShadingArgs {
    /// The hair's shading model.
    #[arg(long, default_value = "kajiya-kay")]
    pub shading: ShadingModel,
    /// Marschner longitudinal shift alpha_R, degrees (TT and TRT follow).
    #[arg(long, default_value_t = -7.0, allow_negative_numbers = true, value_parser = number::within(-45.0..=45.0, "degrees"))]
    pub shift: f32,
    /// Marschner longitudinal roughness beta_R, degrees (TT and TRT follow).
    #[arg(long, default_value_t = 7.5, allow_negative_numbers = true, value_parser = number::above(0.0, 90.0, "degrees"))]
    pub roughness: f32,
    /// Marschner lobe weights R,TT,TRT.
    #[arg(long, value_delimiter = ',', num_args = 1..=3, default_values_t = [1.0, 1.0, 1.0], allow_negative_numbers = true, value_parser = number::non_negative("a weight"))]
    pub lobes: Vec<f32>,
    /// Hair color r,g,b (linear, 0..1) replacing the groom's; drives Marschner's absorption
    /// (with multiple scattering it is the hair volume's color).
    #[arg(long, value_delimiter = ',', num_args = 1..=3, allow_negative_numbers = true, value_parser = number::within(0.0..=1.0, "linear color"))]
    pub hair_color: Option<Vec<f32>>,
    /// Multiplies the light on hair (default: 1, pi^2 for Marschner's physical albedo).
    #[arg(long, allow_negative_numbers = true, value_parser = number::positive("times the light"))]
    pub hair_gain: Option<f32>,
    /// Marschner: single scattering only (no dual-scattering approximation).
    #[arg(long)]
    pub single_scattering: bool,
    /// Where the shading model runs: once per covered pixel (opaque, --msaa 1, aliased lines;
    /// elsewhere as `vertex`), per strand vertex (lines, ribbons; the rest per fragment) or per
    /// fragment. Raster always shades once per covered pixel.
    #[arg(long, value_enum, default_value_t = ShadingRate::Pixel)]
    pub shading_rate: ShadingRate,
}

/// The light's shadows.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Shadows")]
pub struct ShadowArgs {
    /// How the light's shadows are drawn.
    #[arg(long, default_value = "pcf")]
    pub shadows: ShadowMode,
    /// Shadow-map size, texels.
    #[arg(long, default_value_t = 1024, allow_negative_numbers = true, value_parser = number::count(16u32..=8192, "texels"))]
    pub shadow_size: u32,
    /// PCF taps on each side of the center texel.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = number::count(0u32..=8, "texels"))]
    pub pcf_radius: u32,
    /// Follow strands in the light's pass (default: as the main pass).
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(1u32..=MAX_STRANDS, "follow strands"))]
    pub shadow_strands: Option<u32>,
    /// Segments per follow strand in the light's pass.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true, value_parser = number::count(1u32..=MAX_SEGMENTS, "segments per strand"))]
    pub shadow_segments: u32,
}

/// The guide simulation.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Simulation")]
pub struct SimArgs {
    /// Simulate the guide strands on the GPU (TressFX model; fixed 60 Hz steps: `render --time
    /// T` shows step round(60 T) of a run from rest). Follow strands of tess, tess-lines, lines,
    /// ribbons and raster follow; brute force and guides draw the rest pose.
    #[arg(long)]
    pub simulate: bool,
    /// Scripted head motion (implies --simulate).
    #[arg(long, default_value = "none")]
    pub motion: Motion,
    /// Wind strength with --simulate: 0 calm, 1 a breeze (4 m/s^2 across the strands).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = number::within(0.0..=10.0, "breezes"))]
    pub wind: f32,
    /// Simulation substeps per 60 Hz step (default 2).
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(1u32..=16, "substeps per step"))]
    pub sim_substeps: Option<u32>,
    /// Local shape constraint iterations per substep (default 2).
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(0u32..=16, "iterations per substep"))]
    pub sim_iterations: Option<u32>,
}

/// How hair fragments combine.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Transparency")]
pub struct TransparencyArgs {
    /// How hair fragments combine: opaque strands at least a pixel wide with MSAA, or analytic
    /// coverage with order-independent transparency (one sample).
    #[arg(long, default_value = "opaque")]
    pub transparency: Transparency,
    /// The k-buffer's node pool in nodes per pixel (1..=64, 16 bytes each; fragments past it
    /// are dropped and counted).
    #[arg(long, default_value_t = kbuffer::DEFAULT_NODES_PER_PIXEL, allow_negative_numbers = true, value_parser = number::count(1u32..=kbuffer::MAX_NODES_PER_PIXEL, "nodes per pixel"))]
    pub kbuffer_nodes: u32,
    /// brute, brute-per-strand and lines draw smooth lines (VK_EXT_line_rasterization: each
    /// pixel's coverage of the one-pixel line blended as alpha; with --msaa 1 and opaque
    /// transparency); aliased where the device lacks them.
    #[arg(long)]
    pub smooth_lines: bool,
}

/// Every hair option: what sets a [`RenderSettings`] besides the frame and the technique.
#[derive(Debug, Clone, Args)]
pub struct HairOptions {
    /// Where the guide strands come from.
    #[command(flatten)]
    pub guides: GuideArgs,
    /// The follow strands.
    #[command(flatten)]
    pub strands: StrandArgs,
    /// How hair is lit.
    #[command(flatten)]
    pub shading: ShadingArgs,
    /// The light's shadows.
    #[command(flatten)]
    pub shadows: ShadowArgs,
    /// The guide simulation.
    #[command(flatten)]
    pub sim: SimArgs,
    /// How hair fragments combine.
    #[command(flatten)]
    pub transparency: TransparencyArgs,
}

/// The options of one rendered frame: what `vkhair render` draws.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Technique")]
pub struct RenderOptions {
    /// How the groom is drawn.
    #[arg(long, default_value = "tess")]
    pub technique: Technique,
    /// The frame and its camera.
    #[command(flatten)]
    pub frame: FrameArgs,
    /// The hair's options.
    #[command(flatten)]
    pub hair: HairOptions,
}

impl Default for RenderOptions {
    /// The command-line defaults.
    fn default() -> Self {
        super::defaults()
    }
}

impl RenderOptions {
    /// The settings these options ask for, with their ranges checked.
    pub fn settings(&self) -> Result<RenderSettings, String> {
        self.hair.settings(&self.frame, self.technique)
    }
}

impl HairOptions {
    /// The settings of `technique` in `frame` with these options, their ranges checked.
    pub fn settings(
        &self,
        frame: &FrameArgs,
        technique: Technique,
    ) -> Result<RenderSettings, String> {
        let positive = |x: f32| x.is_finite() && x > 0.0;
        if !positive(frame.camera_distance) {
            return Err("--camera-distance must be positive".into());
        }
        let mut s = RenderSettings {
            width: frame.width,
            height: frame.height,
            time: frame.time,
            technique,
            samples: frame.msaa,
            camera_distance: frame.camera_distance,
            ..RenderSettings::default()
        };
        self.guides.apply(&mut s)?;
        self.strands.apply(&mut s)?;
        self.shading.apply(&mut s)?;
        self.shadows.apply(&mut s)?;
        self.sim.apply(&mut s)?;
        self.transparency.apply(&mut s);
        Ok(s)
    }
}

impl GuideArgs {
    fn apply(&self, s: &mut RenderSettings) -> Result<(), String> {
        if self.guides.is_some_and(|g| g < 3) {
            return Err("--guides must be at least 3".into());
        }
        s.guides = match (&self.growth_mesh, &self.prep) {
            (Some(mesh), _) => GuideSource::GrowthMesh(mesh.clone()),
            (None, Some(dir)) => GuideSource::Prepared(dir.clone()),
            (None, None) => GuideSource::Auto(self.guides),
        };
        Ok(())
    }
}

impl StrandArgs {
    fn apply(&self, s: &mut RenderSettings) -> Result<(), String> {
        let count_ok = self
            .strands
            .map_or(true, |n| (1..=64 * 1024 * 1024).contains(&n));
        if !count_ok || !(1..=4096).contains(&self.segments) {
            return Err("--strands must be 1..=67108864 and --segments 1..=4096".into());
        }
        let radius_ok = self.radius.map_or(true, |r| r.is_finite() && r >= 0.0);
        if !(0.0..=1.0).contains(&self.mix) || !radius_ok {
            return Err("--mix must be in [0, 1] and --radius at least 0".into());
        }
        if self
            .lod_distance
            .is_some_and(|d| !(d.is_finite() && d > 0.0))
        {
            return Err("--lod-distance must be positive".into());
        }
        let strands = &mut s.strands;
        strands.count = self.strands;
        strands.segments = self.segments;
        strands.interpolation = self.interp;
        strands.mix_fraction = self.mix;
        strands.follow.radius = self.radius;
        strands.lod.enabled = self.lod;
        strands.lod.full_detail_distance = self.lod_distance.unwrap_or(0.0);
        strands.lod.cull = !self.no_cull;
        Ok(())
    }
}

impl ShadingArgs {
    fn apply(&self, s: &mut RenderSettings) -> Result<(), String> {
        s.shading = self.shading;
        s.shading_rate = self.shading_rate;
        if let Some(c) = &self.hair_color {
            if c.len() != 3 || c.iter().any(|x| !(0.0..=1.0).contains(x)) {
                return Err("--hair-color takes three values in [0, 1]".into());
            }
            s.hair_color = Some(glam::Vec3::new(c[0], c[1], c[2]));
        }
        let p = &mut s.shading_params;
        p.scatter.x = if self.single_scattering { 0.0 } else { 1.0 };
        p.lobes.x = self.shift.to_radians();
        p.lobes.y = self.roughness.to_radians();
        let [r, tt, trt] = self.lobes[..] else {
            return Err(format!(
                "--lobes takes three weights R,TT,TRT (got {})",
                self.lobes.len()
            ));
        };
        p.weights = glam::Vec4::new(r, tt, trt, p.weights.w);
        s.hair_light_gain = self.hair_gain.unwrap_or(self.shading.default_light_gain());
        Ok(())
    }
}

impl ShadowArgs {
    fn apply(&self, s: &mut RenderSettings) -> Result<(), String> {
        if !(16..=8192).contains(&self.shadow_size)
            || self.pcf_radius > 8
            || !(1..=4096).contains(&self.shadow_segments)
        {
            return Err("--shadow-size must be 16..=8192, --pcf-radius at most 8, \
                        --shadow-segments 1..=4096"
                .into());
        }
        let shadows = &mut s.shadows;
        shadows.mode = self.shadows;
        shadows.size = self.shadow_size;
        shadows.pcf_radius = self.pcf_radius;
        shadows.strands = self.shadow_strands;
        shadows.segments = self.shadow_segments;
        Ok(())
    }
}

impl SimArgs {
    fn apply(&self, s: &mut RenderSettings) -> Result<(), String> {
        if !(self.wind.is_finite() && (0.0..=10.0).contains(&self.wind))
            || self.sim_substeps.is_some_and(|n| !(1..=16).contains(&n))
            || self.sim_iterations.is_some_and(|i| i > 16)
        {
            return Err(
                "--wind must be in [0, 10], --sim-substeps 1..=16 and --sim-iterations at most 16"
                    .into(),
            );
        }
        let simulate = self.simulate || self.motion != Motion::None;
        s.sim = simulate.then_some(SimSettings {
            motion: self.motion,
            wind: self.wind,
            substeps: self.sim_substeps,
            local_iterations: self.sim_iterations,
        });
        Ok(())
    }
}

impl TransparencyArgs {
    fn apply(&self, s: &mut RenderSettings) {
        s.transparency = self.transparency;
        s.kbuffer_nodes = self.kbuffer_nodes;
        s.smooth_lines = self.smooth_lines;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_render_defaults() {
        let s = RenderOptions::default().settings().unwrap();
        assert_eq!(s, RenderSettings::default());
    }

    #[test]
    fn ranges_are_checked() {
        let mut bad = RenderOptions::default();
        bad.hair.strands.strands = Some(0);
        assert!(bad.settings().unwrap_err().contains("--strands"));
        let mut bad = RenderOptions::default();
        bad.hair.strands.mix = 1.5;
        assert!(bad.settings().unwrap_err().contains("--mix"));
        let mut bad = RenderOptions::default();
        bad.frame.camera_distance = 0.0;
        assert!(bad.settings().unwrap_err().contains("--camera-distance"));
    }
}
