//! The settings of one rendered image: what `vkhair render` and the viewer's keys choose.

use crate::gpu::DeviceInfo;
use crate::hair::follow::GuideSet;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::formats::TargetFormats;
use crate::render::formats::Transparency;
use crate::render::shading::{HairShadingParams, ShadingModel};
use crate::render::shadows::maps::ShadowMode;
use crate::render::shadows::maps::ShadowSettings;
use crate::render::strands::StrandSettings;
use crate::render::technique::Technique;
use crate::render::transparency::kbuffer;
use crate::scene::Scene;
use clap::ValueEnum;

/// Settings of one rendered image.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
    /// Scene time in seconds: drives the orbiting light.
    pub time: f32,
    /// How the hair is drawn.
    pub technique: Technique,
    /// MSAA samples: 1 or 4 (transparency modes other than opaque draw one sample).
    pub samples: u32,
    /// How hair fragments combine: opaque, or coverage with order-independent transparency.
    pub transparency: Transparency,
    /// The k-buffer's node pool, in nodes per pixel of the frame (fragments past it are
    /// dropped and counted; 16 bytes a node).
    pub kbuffer_nodes: u32,
    /// Where the guide strands come from (every technique but brute force).
    pub guides: crate::scene::GuideSource,
    /// The drawn strands: follow-strand count, segments, interpolation, ribbons, LOD.
    pub strands: StrandSettings,
    /// The hair's shading model.
    pub shading: ShadingModel,
    /// The shading model's parameters.
    pub shading_params: HairShadingParams,
    /// Multiplies the light on hair (Marschner's physical albedo is darker than Kajiya-Kay's).
    pub hair_light_gain: f32,
    /// Linear RGB replacing the groom's colors (and so Marschner's absorption) when set.
    pub hair_color: Option<glam::Vec3>,
    /// The light's shadows.
    pub shadows: ShadowSettings,
    /// Head and hair ribbons as wireframe (devices with `fillModeNonSolid`).
    pub wireframe: bool,
    /// The framed camera moved this many times as far from the scene (LOD studies).
    pub camera_distance: f32,
    /// Where the shading model is evaluated ([`ShadingRate`]; `raster` always shades once per
    /// covered pixel).
    pub shading_rate: ShadingRate,
    /// Simulate the guide strands (`--simulate`, `--motion`): frame time `t` shows 60 Hz step
    /// `round(t · 60)` of a run from rest.
    pub sim: Option<crate::hair::sim::SimSettings>,
    /// The line techniques' lines as `VK_EXT_line_rasterization` smooth lines (coverage of a
    /// one-pixel rectangle into alpha) in the opaque mode, where the device has them
    /// ([`RenderSettings::smooth_lines_drawn`]).
    pub smooth_lines: bool,
}

impl RenderSettings {
    /// The guide strands this technique draws from, picked from `scene` as `self.guides` says
    /// (`None` for brute force, which draws every strand of the groom itself); what
    /// [`Renderer::new`](crate::render::Renderer::new) takes with these settings.
    pub fn guides_for(&self, scene: &Scene) -> Result<Option<GuideSet>> {
        if !self.technique.uses_guides() {
            return Ok(None);
        }
        Ok(Some(scene.guides_from(&self.guides)?))
    }

    /// These settings with distance LOD at "auto" resolved: full detail at the distance of the
    /// camera framed on `scene`.
    pub fn resolved(&self, scene: &Scene) -> RenderSettings {
        let settings = self;
        let mut resolved = settings.clone();
        if resolved.strands.lod.full_detail_distance <= 0.0 {
            let (lo, hi) = scene.bounds();
            let aspect = settings.width as f32 / settings.height.max(1) as f32;
            let framed = crate::scene::camera::Camera::frame_bounds(lo, hi, aspect);
            resolved.strands.lod.full_detail_distance = (framed.eye - framed.target).length();
        }
        resolved
    }

    /// The main pass's formats on a device with (`msaa4`) or without 4x MSAA.
    pub fn target_formats(&self, info: &DeviceInfo) -> TargetFormats {
        TargetFormats {
            transparency: self.transparency,
            ..TargetFormats::new(self.effective_samples(info))
        }
    }

    /// The shading choices the main pass's pipelines are compiled with.
    pub fn shading_spec(&self) -> ShadingSpec {
        ShadingSpec {
            model: self.shading,
            scattering: self.shading_params.scatter.x >= 0.5,
            shadows: self.shadows.mode,
            pcf_radius: self.shadows.pcf_radius,
        }
    }

    /// The MSAA samples frames are drawn with: `samples`, where the device has 4x and the
    /// transparency mode uses MSAA (coverage replaces it in the others).
    pub fn effective_samples(&self, info: &DeviceInfo) -> u32 {
        if self.samples >= 4 && info.msaa4 && !self.transparency.coverage() {
            4
        } else {
            1
        }
    }

    /// Whether smooth lines apply to these settings: asked for, a technique that smooths its
    /// lines, opaque, one sample (else the lines are aliased, as in the viewer when its
    /// technique, transparency or MSAA changes to one where smoothing does not apply).
    pub fn smooth_lines_apply(&self) -> bool {
        self.smooth_lines
            && self.technique.smooths_lines()
            && self.transparency == Transparency::Opaque
            && self.samples == 1
    }

    /// Whether the main pass shades the hair once per pixel ([`ShadingRate::Pixel`]): where
    /// it draws one opaque sample per pixel without smooth lines, with a technique that
    /// rasterizes through the fixed-function pipeline.
    pub fn shades_per_pixel(&self, info: &DeviceInfo) -> bool {
        self.shading_rate == ShadingRate::Pixel
            && self.transparency == Transparency::Opaque
            && self.effective_samples(info) == 1
            && !self.smooth_lines_drawn(info)
            && self.technique.writes_fibers()
    }

    /// Whether `lines` and `ribbons` shade once per strand vertex: asked for, or per-pixel
    /// shading asked for where it does not apply.
    pub fn shades_per_vertex(&self, info: &DeviceInfo) -> bool {
        match self.shading_rate {
            ShadingRate::Vertex => true,
            ShadingRate::Pixel => !self.shades_per_pixel(info),
            ShadingRate::Fragment => false,
        }
    }

    /// Whether the hair's lines are drawn smooth on this device: they apply and the device has
    /// `smoothLines`.
    pub fn smooth_lines_drawn(&self, info: &DeviceInfo) -> bool {
        self.smooth_lines_apply() && info.smooth_lines
    }

    /// Checks the image size (1..=16384 per side), the sample count and that the options go
    /// together.
    pub fn validate(&self) -> Result<()> {
        self.validate_numbers()?;
        let ok = |v: u32| (1..=16384).contains(&v);
        if !ok(self.width) || !ok(self.height) {
            return Err(RenderError::Invalid(format!(
                "image size {} x {} is out of range (1 to 16384 pixels per side)",
                self.width, self.height
            )));
        }
        if !matches!(self.samples, 1 | 4) {
            return Err(RenderError::Invalid(format!(
                "{} MSAA samples: use 1 or 4",
                self.samples
            )));
        }
        if self.smooth_lines && !self.technique.smooths_lines() {
            return Err(RenderError::Invalid(format!(
                "--smooth-lines smooths line strips: the `{}` technique draws none (brute, \
                 brute-per-strand and lines do)",
                self.technique
            )));
        }
        if self.smooth_lines && self.transparency != Transparency::Opaque {
            return Err(RenderError::Invalid(format!(
                "--smooth-lines puts the rasterizer's coverage into straight alpha blending: \
                 `--transparency {}` has its own analytic coverage",
                self.transparency
            )));
        }
        if self.smooth_lines && self.samples != 1 {
            return Err(RenderError::Invalid(
                "--smooth-lines is the one-sample alternative to MSAA (with both, every line's \
                 coverage counts twice): add --msaa 1"
                    .into(),
            ));
        }
        if !(1..=kbuffer::MAX_NODES_PER_PIXEL).contains(&self.kbuffer_nodes) {
            return Err(RenderError::Invalid(format!(
                "{} k-buffer nodes per pixel: use 1 to {}",
                self.kbuffer_nodes,
                kbuffer::MAX_NODES_PER_PIXEL
            )));
        }
        Ok(())
    }
}

impl RenderSettings {
    /// Every number finite and in its range (the command line checks the same where it parses;
    /// settings built in code come here).
    fn validate_numbers(&self) -> Result<()> {
        let invalid = |what: String| Err(RenderError::Invalid(what));
        if !self.time.is_finite() {
            return invalid(format!("time {} s is not a finite number", self.time));
        }
        let max = crate::hair::sim::MAX_SIM_SECONDS;
        if self.sim.is_some() && self.time > max {
            return invalid(format!(
                "--time {} s with the simulation: at most {max} s (a frame runs every 1/60 s \
                 step from rest)",
                self.time
            ));
        }
        if !(self.camera_distance.is_finite() && self.camera_distance > 0.0) {
            return invalid(format!(
                "camera distance {} must be a finite number > 0",
                self.camera_distance
            ));
        }
        if !(self.hair_light_gain.is_finite() && self.hair_light_gain > 0.0) {
            return invalid(format!(
                "hair light gain {} must be a finite number > 0",
                self.hair_light_gain
            ));
        }
        let p = &self.shading_params;
        let weights = [p.weights.x, p.weights.y, p.weights.z];
        if weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return invalid(format!(
                "Marschner lobe weights {weights:?} must be finite and ≥ 0"
            ));
        }
        if !(p.lobes.x.is_finite() && p.lobes.y.is_finite() && p.lobes.y > 0.0) {
            return invalid(format!(
                "Marschner shift {} and roughness {} (radians) must be finite, the roughness > 0",
                p.lobes.x, p.lobes.y
            ));
        }
        if let Some(c) = self.hair_color {
            if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > 1.0 {
                return invalid(format!("hair color {c} must be in [0, 1]"));
            }
        }
        if let Some(sim) = &self.sim {
            if !(sim.wind.is_finite() && sim.wind >= 0.0) {
                return invalid(format!("wind {} must be finite and ≥ 0", sim.wind));
            }
        }
        Ok(())
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 1280,
            height: 720,
            time: 0.0,
            technique: Technique::Tess,
            samples: 4,
            transparency: Transparency::Opaque,
            kbuffer_nodes: kbuffer::DEFAULT_NODES_PER_PIXEL,
            guides: crate::scene::GuideSource::default(),
            strands: StrandSettings::default(),
            shading: ShadingModel::default(),
            shading_params: HairShadingParams::default(),
            hair_light_gain: 1.0,
            hair_color: None,
            shadows: ShadowSettings::default(),
            wireframe: false,
            camera_distance: 1.0,
            shading_rate: ShadingRate::Pixel,
            sim: None,
            smooth_lines: false,
        }
    }
}

/// Where the hardware-rasterized techniques evaluate the shading model (and the light's maps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, ValueEnum)]
pub enum ShadingRate {
    /// Once per covered pixel: the hair's draw writes each pixel's nearest fiber and a
    /// fullscreen pass shades it (`render::pixel_shading`). Opaque mode with one sample and
    /// aliased lines; elsewhere as `vertex`.
    #[default]
    Pixel,
    /// `lines` and `ribbons` once per strand vertex after the light's pass, the fragments
    /// interpolating the color; the other techniques once per fragment.
    Vertex,
    /// Once per fragment: every fragment of every overlapping strand.
    Fragment,
}

display_as_value_name!(ShadingRate);

/// The shading choices a main-pass pipeline is compiled with (`SPEC_*` in
/// `glsl/common/frame.glsl`), which must be the frame uniforms' (`Renderer::update` writes
/// them from the same settings): on a SIMD CPU driver every model and shadow mode left in a
/// shader costs each fragment or vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadingSpec {
    /// The shading model.
    pub model: ShadingModel,
    /// Marschner's multiple scattering (`HairShadingParams::scatter.x >= 0.5`).
    pub scattering: bool,
    /// The shadow mode.
    pub shadows: ShadowMode,
    /// PCF taps: a (2 r + 1)^2 texel square.
    pub pcf_radius: u32,
}

impl ShadingSpec {
    /// `(constant_id, value)` of `SPEC_HAIR_MODEL`, `SPEC_HAIR_SCATTER`, `SPEC_SHADOW_MODE`
    /// and `SPEC_PCF_RADIUS`.
    pub fn constants(&self) -> [(u32, u32); 4] {
        [
            (10, self.model.index()),
            (11, self.scattering as u32),
            (12, self.shadows.index()),
            (13, self.pcf_radius),
        ]
    }
}
