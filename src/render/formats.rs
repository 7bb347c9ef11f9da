//! What a pass writes: the formats, sample count and kind of output its pipelines are made
//! for, and how hair fragments combine.

use crate::gpu::{vk, BlendMode, GraphicsPipelineDesc, LineMode};
use crate::render::error::Result as RenderResult;
use clap::ValueEnum;

/// How hair fragments are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, ValueEnum)]
pub enum Transparency {
    /// Strands at least a pixel wide, depth tested and blended in draw order (MSAA for smooth
    /// edges).
    #[default]
    Opaque,
    /// Analytic coverage as alpha, weighted blended order-independent transparency (McGuire &
    /// Bavoil 2013): accumulation and revealage targets composited over the head. One sample.
    Wboit,
    /// Analytic coverage as alpha, per-pixel linked lists resolved as a k-buffer (TressFX): the
    /// 8 nearest fragments of a pixel sorted and blended exactly, the farther ones
    /// order-independently under them, node memory bounded (`RenderSettings::kbuffer_nodes`).
    /// One sample; needs `fragmentStoresAndAtomics`.
    #[value(name = "kbuffer")]
    KBuffer,
}

impl Transparency {
    /// Every mode, in the command line's order.
    pub const ALL: [Transparency; 3] = [
        Transparency::Opaque,
        Transparency::Wboit,
        Transparency::KBuffer,
    ];

    /// `frame.oit.x` in the shaders.
    pub fn index(self) -> u32 {
        self as u32
    }

    /// Whether strands draw their analytic coverage as alpha (not widened to a pixel).
    pub fn coverage(self) -> bool {
        self != Transparency::Opaque
    }

    /// An error naming the missing feature when this device cannot draw the mode.
    pub fn check_device(self, info: &crate::gpu::DeviceInfo) -> RenderResult<()> {
        if self == Transparency::KBuffer && !info.fragment_stores {
            return Err(crate::gpu::GpuError::Unsupported {
                device: info.name.clone(),
                feature: "fragmentStoresAndAtomics",
                what: "the `kbuffer` transparency mode".into(),
                alternative: "`--transparency wboit` or `opaque` run without it".into(),
            }
            .into());
        }
        Ok(())
    }
}

display_as_value_name!(Transparency);

/// The frame's background, linear RGB (what hair is blended over where there is no head).
pub const BACKGROUND: [f32; 4] = [0.045, 0.05, 0.06, 1.0];

/// What a pass writes: shaded color, depth only (shadow maps) or deep-opacity layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    Shaded,
    DepthOnly,
    /// Hair only: additive opacity into `color`, no depth test.
    Opacity,
    /// Hair only, shaded into the weighted blended OIT targets ([`OIT_FORMATS`]), depth tested
    /// against the head without writing depth.
    Wboit,
    /// Hair only, shaded into the k-buffer's per-pixel lists (`crate::render::transparency::kbuffer`): no color
    /// attachment, depth tested against the head without writing depth.
    KBuffer,
    /// Hair only, unshaded: each pixel's nearest fiber and its depth into the
    /// [`FIBER_FORMATS`] targets, depth tested against the head and written, for per-pixel
    /// shading to shade once (`crate::render::pixel_shading`).
    Fiber,
}

/// The WBOIT targets: accumulation (rgb: sum of color x alpha x weight, a: revealage) and the
/// sum of alpha x weight. Half floats: every Vulkan device renders to and blends them.
pub const OIT_FORMATS: [vk::Format; 2] = [vk::Format::R16G16B16A16_SFLOAT, vk::Format::R16_SFLOAT];

/// Per-pixel shading's targets (`glsl/common/fiber.glsl`): the fiber (tangent, color,
/// opacity, seed) and its point (window depth, offset from the pixel's center). Both are
/// formats every Vulkan device renders to and samples.
pub const FIBER_FORMATS: [vk::Format; 2] = [vk::Format::R32G32B32A32_UINT, vk::Format::R32G32_UINT];

/// A hair pass's fragment shaders, one for each output it can draw into
/// ([`TargetFormats::fragment`] picks one).
#[derive(Clone, Copy)]
pub(crate) struct HairFragments {
    /// Shaded color, straight alpha.
    pub shaded: &'static [u32],
    /// The WBOIT targets.
    pub wboit: &'static [u32],
    /// The k-buffer's lists.
    pub kbuffer: &'static [u32],
    /// Per-pixel shading's fibers (`HAIR_FIBER`).
    pub fiber: &'static [u32],
    /// The deep opacity layers, reading the pass's vertex-stage outputs.
    pub opacity: &'static [u32],
}

/// Formats and sample count shared by a pass's pipelines and their attachments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TargetFormats {
    /// The color attachment's format (linear blending into sRGB by default).
    pub color: vk::Format,
    /// The depth attachment's format.
    pub depth: vk::Format,
    /// Samples of the color and depth attachments.
    pub samples: vk::SampleCountFlags,
    /// What the pass writes.
    pub kind: OutputKind,
    /// Triangles as lines (main pass only; needs `fillModeNonSolid`).
    pub wireframe: bool,
    /// How hair combines in the main pass: the targets hold the OIT images it needs.
    pub transparency: Transparency,
    /// The main pass's shading choices as specialization constants of its pipelines
    /// ([`ShadingSpec::constants`](crate::render::ShadingSpec::constants); `None`: the shaders read them from the frame uniforms).
    pub shading: Option<[(u32, u32); 4]>,
    /// The hair's lines drawn smooth (`--smooth-lines`; main pass, shaded output only: see
    /// `TargetFormats::line_mode`).
    pub smooth_lines: bool,
    /// The main pass's hair writes fibers for per-pixel shading rather than shaded fragments
    /// (opaque, one sample; [`TargetFormats::hair`]).
    pub pixel_shading: bool,
}

impl TargetFormats {
    /// sRGB color so blending happens in linear space and PNGs get sRGB bytes; 32-bit depth.
    pub fn new(samples: u32) -> TargetFormats {
        TargetFormats {
            color: vk::Format::R8G8B8A8_SRGB,
            depth: vk::Format::D32_SFLOAT,
            samples: if samples >= 4 {
                vk::SampleCountFlags::TYPE_4
            } else {
                vk::SampleCountFlags::TYPE_1
            },
            kind: OutputKind::Shaded,
            wireframe: false,
            transparency: Transparency::Opaque,
            shading: None,
            smooth_lines: false,
            pixel_shading: false,
        }
    }

    /// The hair pass's formats in the main pass: the OIT targets' when the transparency mode
    /// has them, the fibers' when the hair is shaded per pixel.
    pub fn hair(&self) -> TargetFormats {
        match self.transparency {
            Transparency::Wboit => TargetFormats {
                kind: OutputKind::Wboit,
                ..*self
            },
            Transparency::KBuffer => TargetFormats {
                kind: OutputKind::KBuffer,
                ..*self
            },
            Transparency::Opaque if self.pixel_shading => TargetFormats {
                kind: OutputKind::Fiber,
                ..*self
            },
            Transparency::Opaque => *self,
        }
    }

    /// Shadow-map depth: no color, single sample.
    pub fn depth_only() -> TargetFormats {
        TargetFormats {
            color: vk::Format::UNDEFINED,
            depth: vk::Format::D32_SFLOAT,
            samples: vk::SampleCountFlags::TYPE_1,
            kind: OutputKind::DepthOnly,
            wireframe: false,
            transparency: Transparency::Opaque,
            shading: None,
            smooth_lines: false,
            pixel_shading: false,
        }
    }

    /// Deep opacity layers: four half-float channels, single sample.
    pub fn opacity() -> TargetFormats {
        TargetFormats {
            color: vk::Format::R16G16B16A16_SFLOAT,
            depth: vk::Format::D32_SFLOAT,
            samples: vk::SampleCountFlags::TYPE_1,
            kind: OutputKind::Opacity,
            wireframe: false,
            transparency: Transparency::Opaque,
            shading: None,
            smooth_lines: false,
            pixel_shading: false,
        }
    }

    /// [`TargetFormats::shading`] as a slice (empty when `None`).
    pub fn shading_constants(&self) -> &[(u32, u32)] {
        self.shading.as_ref().map_or(&[], |c| c.as_slice())
    }

    /// [`TargetFormats::shading_constants`] followed by a pass's own `extra` constants (e.g.
    /// the texel-read switches of `render::hair_data`), for `GraphicsPipelineDesc::specialization`
    /// after `TargetFormats::configure`.
    pub fn shading_constants_with(&self, extra: &[(u32, u32)]) -> Vec<(u32, u32)> {
        [self.shading_constants(), extra].concat()
    }

    /// Color formats of the pipelines (none for depth-only passes).
    pub fn color_formats(&self) -> &[vk::Format] {
        match self.kind {
            OutputKind::DepthOnly | OutputKind::KBuffer => &[],
            OutputKind::Wboit => &OIT_FORMATS,
            OutputKind::Fiber => &FIBER_FORMATS,
            _ => std::slice::from_ref(&self.color),
        }
    }

    /// True for a depth-only output (the light's shadow map): no fragment shader, and the
    /// vertex stages that pass no fragment data on (`CAMERA_RIBBONS_EXPAND_DEPTH_GEOM`,
    /// `TESS_LINES_DEPTH_TESE`), as llvmpipe copies every output slot of every vertex.
    pub fn is_depth_only(&self) -> bool {
        self.kind == OutputKind::DepthOnly
    }

    /// The fragment shader of `fragments` a pass uses for this output: none for depth.
    pub(crate) fn fragment(&self, fragments: &HairFragments) -> Option<&'static [u32]> {
        match self.kind {
            OutputKind::Shaded => Some(fragments.shaded),
            OutputKind::Wboit => Some(fragments.wboit),
            OutputKind::KBuffer => Some(fragments.kbuffer),
            OutputKind::Fiber => Some(fragments.fiber),
            OutputKind::DepthOnly => None,
            OutputKind::Opacity => Some(fragments.opacity),
        }
    }

    /// Sets attachments, samples, blending and depth state of `desc` for this output.
    /// `shaded_blend` is the pass's own blending when it writes color.
    pub(crate) fn configure<'a>(
        &'a self,
        desc: &mut GraphicsPipelineDesc<'a>,
        shaded_blend: BlendMode,
    ) {
        desc.color_formats = self.color_formats();
        desc.depth_format = self.depth_format();
        desc.specialization = self.shading_constants();
        desc.samples = self.samples;
        if self.wireframe {
            desc.polygon_mode = vk::PolygonMode::LINE;
        }
        match self.kind {
            OutputKind::Shaded => desc.blend = shaded_blend,
            // Slope-scaled bias against shadow acne on surfaces facing away from the light.
            OutputKind::DepthOnly => desc.depth_bias = Some((1.25, 1.75)),
            OutputKind::Opacity => {
                desc.blend = BlendMode::Additive;
                desc.depth_test = false;
                desc.depth_write = false;
            }
            // Tested against the head's depth; hair behind hair is blended, not hidden.
            OutputKind::Wboit => {
                desc.blend = BlendMode::WeightedOit;
                desc.depth_write = false;
            }
            // No attachment to blend: the fragments go into the lists.
            OutputKind::KBuffer => desc.depth_write = false,
            // The nearest fiber replaces the farther ones: integers do not blend.
            OutputKind::Fiber => desc.blend = BlendMode::Opaque,
        }
    }

    /// How a pass that draws hair as lines rasterizes them: smooth where asked for, in the
    /// shaded output (straight alpha blending, where the coverage the rasterizer puts in alpha
    /// means coverage); the light's passes and the OIT modes keep aliased lines (the latter
    /// compute their own coverage, which the rasterizer's would not reach: WBOIT premultiplies
    /// and the k-buffer writes no attachment).
    pub(crate) fn line_mode(&self) -> LineMode {
        if self.smooth_lines && self.kind == OutputKind::Shaded {
            LineMode::Smooth
        } else {
            LineMode::Aliased
        }
    }

    /// The depth format, if the pass has a depth attachment.
    pub fn depth_format(&self) -> Option<vk::Format> {
        match self.kind {
            OutputKind::Opacity => None,
            _ => Some(self.depth),
        }
    }

    /// Whether the attachments have more than one sample.
    pub fn multisampled(&self) -> bool {
        self.samples != vk::SampleCountFlags::TYPE_1
    }
}
