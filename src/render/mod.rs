//! Render passes built from safe `gpu` types, and the frame that strings them together.

mod brute;
mod frame;
pub mod generated;
mod guides;
mod hair_data;
mod hair_pass;
mod head;
mod offscreen;
pub mod overlay;
pub mod probes;
mod raster;
mod renderer;
pub mod shading;
mod shadows;
pub mod simulation;
mod targets;
pub mod tess;
pub mod transparency;

pub use frame::{FrameState, FrameUniforms};
pub use hair_data::{GuidePoints, HairUniforms, RibbonParams};
pub use offscreen::default_frame_state;
pub use offscreen::{render_offscreen, OffscreenFrame};
/// The frame's background, linear RGB (what hair is blended over where there is no head).
pub use renderer::CLEAR as BACKGROUND;
pub use renderer::{HairPass, Mark, Renderer};
pub use shading::{HairShadingParams, ShadingModel};
pub use shadows::maps::{ShadowMaps, ShadowMode, ShadowSettings};
pub use targets::{OitTargets, RenderTargets, TargetFormats};
pub use tess::pass::{Interpolation, LodParams, TessParams};

use crate::gpu::GpuError;
use std::fmt;
use std::str::FromStr;

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Prep(#[from] crate::hair::prep::PrepError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T, E = RenderError> = std::result::Result<T, E>;

/// How the groom is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Technique {
    /// Every strand as a line strip, all strands in one indexed draw with primitive restart.
    Brute,
    /// Every strand as a line strip, one draw call per strand (the thesis's chapter 3 loop).
    BrutePerStrand,
    /// Only the guide strands, as camera-facing ribbons from the geometry shader (chapter 5).
    Guides,
    /// Guides as tessellated B-spline isolines generating follow strands, drawn as ribbons
    /// (chapter 6).
    Tess,
    /// The tess technique's isolines rasterized as lines: no geometry shader, for strands one
    /// or two pixels wide.
    TessLines,
    /// Follow strands generated once per frame in compute, drawn as hardware line strips.
    Lines,
    /// Follow strands generated once per frame in compute, drawn as camera-facing ribbons
    /// expanded in the vertex shader (no geometry shader).
    Ribbons,
    /// Follow strands generated in compute, rasterized in compute as one-pixel lines (an
    /// atomic minimum of depth and strand point per pixel) and shaded once per covered pixel,
    /// no fixed-function rasterizer for the hair of the main pass.
    Raster,
}

impl Technique {
    /// Whether the technique draws guide strands (and so needs `Scene::guides`).
    pub fn uses_guides(self) -> bool {
        !matches!(self, Technique::Brute | Technique::BrutePerStrand)
    }

    /// Whether `--smooth-lines` smooths the technique's lines: those drawing line strips.
    /// Not `tess-lines`: on lavapipe (Mesa 22.3.6) smooth lines after tessellation come out as
    /// garbage across the frame (its draw module's anti-aliased line stage), and no other
    /// device was at hand to show whether that is the driver's alone.
    pub fn smooths_lines(self) -> bool {
        matches!(
            self,
            Technique::Brute | Technique::BrutePerStrand | Technique::Lines
        )
    }

    /// Whether the technique draws follow strands generated from the guides (and so honours
    /// `TessParams`: strands, segments, interpolation).
    pub fn draws_follow_strands(self) -> bool {
        matches!(
            self,
            Technique::Tess
                | Technique::TessLines
                | Technique::Lines
                | Technique::Ribbons
                | Technique::Raster
        )
    }

    /// The optional device feature the technique cannot run without, if any, and what runs
    /// instead.
    pub fn required_feature(self, info: &crate::gpu::DeviceInfo) -> Option<&'static str> {
        match self {
            Technique::Brute
            | Technique::BrutePerStrand
            | Technique::Lines
            | Technique::Ribbons => None,
            Technique::Raster => (!info.int64_atomics).then_some("shaderBufferInt64Atomics"),
            Technique::Guides => (!info.geometry_shader).then_some("geometryShader"),
            Technique::TessLines => (!info.tessellation).then_some("tessellationShader"),
            Technique::Tess if !info.tessellation => Some("tessellationShader"),
            Technique::Tess => (!info.geometry_shader).then_some("geometryShader"),
        }
    }

    /// An error naming the missing feature when this device cannot run the technique.
    pub fn check_device(self, info: &crate::gpu::DeviceInfo) -> Result<()> {
        match self.required_feature(info) {
            None => Ok(()),
            Some(feature) => Err(GpuError::Unsupported {
                device: info.name.clone(),
                feature,
                what: format!("the `{self}` technique"),
                alternative: if info.geometry_shader {
                    "`--technique brute`, `brute-per-strand`, `guides`, `lines` or `ribbons` run \
                     without it"
                } else if info.tessellation {
                    "`--technique brute`, `brute-per-strand`, `tess-lines`, `lines` or `ribbons` \
                     run without it"
                } else {
                    "`--technique brute`, `brute-per-strand`, `lines` or `ribbons` run without it"
                },
            }
            .into()),
        }
    }

    pub const ALL: [Technique; 8] = [
        Technique::Brute,
        Technique::BrutePerStrand,
        Technique::Guides,
        Technique::Tess,
        Technique::TessLines,
        Technique::Lines,
        Technique::Ribbons,
        Technique::Raster,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Technique::Brute => "brute",
            Technique::BrutePerStrand => "brute-per-strand",
            Technique::Guides => "guides",
            Technique::Tess => "tess",
            Technique::TessLines => "tess-lines",
            Technique::Lines => "lines",
            Technique::Ribbons => "ribbons",
            Technique::Raster => "raster",
        }
    }
}

impl fmt::Display for Technique {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Technique {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Technique::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Technique::ALL.iter().map(|t| t.name()).collect();
                format!(
                    "unknown technique `{s}` (expected one of: {})",
                    names.join(", ")
                )
            })
    }
}

/// How hair fragments are combined (issue 14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Transparency {
    /// Depth-tested ribbons at least a pixel wide, blended in draw order (MSAA for smooth
    /// edges).
    #[default]
    Opaque,
    /// Analytic coverage as alpha, weighted blended order-independent transparency (McGuire &
    /// Bavoil 2013): accumulation and revealage targets composited over the head. One sample.
    Wboit,
    /// Analytic coverage as alpha, per-pixel linked lists resolved as a k-buffer (TressFX):
    /// the [`transparency::kbuffer::KBUFFER_K`] nearest fragments of a pixel sorted and blended exactly, the
    /// farther ones order-independently under them, node memory bounded
    /// (`RenderSettings::kbuffer_nodes`). One sample; needs `fragmentStoresAndAtomics`.
    KBuffer,
}

impl Transparency {
    pub const ALL: [Transparency; 3] = [
        Transparency::Opaque,
        Transparency::Wboit,
        Transparency::KBuffer,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Transparency::Opaque => "opaque",
            Transparency::Wboit => "wboit",
            Transparency::KBuffer => "kbuffer",
        }
    }

    /// `frame.oit.x` in the shaders.
    pub fn index(self) -> u32 {
        self as u32
    }

    /// Whether strands draw their analytic coverage as alpha (not widened to a pixel).
    pub fn coverage(self) -> bool {
        self != Transparency::Opaque
    }

    /// An error naming the missing feature when this device cannot draw the mode.
    pub fn check_device(self, info: &crate::gpu::DeviceInfo) -> Result<()> {
        if self == Transparency::KBuffer && !info.fragment_stores {
            return Err(GpuError::Unsupported {
                device: info.name.clone(),
                feature: "fragmentStoresAndAtomics",
                what: "the `kbuffer` transparency mode".into(),
                alternative: "`--transparency wboit` or `opaque` run without it",
            }
            .into());
        }
        Ok(())
    }
}

impl fmt::Display for Transparency {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Transparency {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Transparency::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Transparency::ALL.iter().map(|t| t.name()).collect();
                format!(
                    "unknown transparency `{s}` (expected one of: {})",
                    names.join(", ")
                )
            })
    }
}

/// Settings of one rendered image.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Scene time in seconds: drives the orbiting light.
    pub time: f32,
    pub technique: Technique,
    /// MSAA samples: 1 or 4 (transparency modes other than opaque draw one sample).
    pub samples: u32,
    /// How hair fragments combine: opaque, or coverage with order-independent transparency.
    pub transparency: Transparency,
    /// The k-buffer's node pool, in nodes per pixel of the frame (fragments past it are
    /// dropped and counted; 16 bytes a node).
    pub kbuffer_nodes: u32,
    /// Where the guide strands come from (guides and tess techniques).
    pub guides: crate::scene::GuideSource,
    /// Follow-strand generation (tess technique).
    pub tess: TessParams,
    pub shading: ShadingModel,
    pub shading_params: HairShadingParams,
    /// Multiplies the light on hair (Marschner's physical albedo is darker than Kajiya-Kay's).
    pub hair_light_gain: f32,
    /// Linear RGB replacing the groom's colors (and so Marschner's absorption) when set.
    pub hair_color: Option<glam::Vec3>,
    pub shadows: ShadowSettings,
    /// Head and hair ribbons as wireframe (devices with `fillModeNonSolid`).
    pub wireframe: bool,
    /// The framed camera moved this many times as far from the scene (LOD studies).
    pub camera_distance: f32,
    /// Lines and ribbons: shade once per strand vertex after the light's pass (the default)
    /// rather than once per fragment. Raster shades once per covered pixel, the other
    /// techniques per fragment.
    pub shade_per_vertex: bool,
    /// Simulate the guide strands (`--simulate`, `--motion`): frame time `t` shows 60 Hz step
    /// `round(t · 60)` of a run from rest.
    pub sim: Option<crate::hair::sim::SimSettings>,
    /// The line techniques' lines as `VK_EXT_line_rasterization` smooth lines (coverage of a
    /// one-pixel rectangle into alpha) in the opaque mode, where the device has them
    /// ([`RenderSettings::smooth_lines_drawn`]).
    pub smooth_lines: bool,
}

impl RenderSettings {
    /// The MSAA samples frames are drawn with: `samples`, where the device has 4x and the
    /// transparency mode uses MSAA (coverage replaces it in the others).
    pub fn effective_samples(&self, info: &crate::gpu::DeviceInfo) -> u32 {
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

    /// Whether the hair's lines are drawn smooth on this device: they apply and the device has
    /// `smoothLines`.
    pub fn smooth_lines_drawn(&self, info: &crate::gpu::DeviceInfo) -> bool {
        self.smooth_lines_apply() && info.smooth_lines
    }

    /// Checks the image size (1..=16384 per side), the sample count and that the options go
    /// together.
    pub fn validate(&self) -> Result<()> {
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
        if !(1..=transparency::kbuffer::MAX_NODES_PER_PIXEL).contains(&self.kbuffer_nodes) {
            return Err(RenderError::Invalid(format!(
                "{} k-buffer nodes per pixel: use 1 to {}",
                self.kbuffer_nodes,
                transparency::kbuffer::MAX_NODES_PER_PIXEL
            )));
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
            technique: Technique::Brute,
            samples: 4,
            transparency: Transparency::Opaque,
            kbuffer_nodes: transparency::kbuffer::DEFAULT_NODES_PER_PIXEL,
            guides: crate::scene::GuideSource::default(),
            tess: TessParams::default(),
            shading: ShadingModel::default(),
            shading_params: HairShadingParams::default(),
            hair_light_gain: 1.0,
            hair_color: None,
            shadows: ShadowSettings::default(),
            wireframe: false,
            camera_distance: 1.0,
            shade_per_vertex: true,
            sim: None,
            smooth_lines: false,
        }
    }
}
