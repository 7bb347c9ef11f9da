//! Shadow settings, the light's projection, and the shadow-map images every main pass samples.

use crate::gpu::{vk, Attachment, Context, Image, ImageDesc, ImageUse, Load, Result, Sampler};
use crate::render::frame::{FrameUniforms, ShadowUniforms};
use glam::{Mat4, Vec3, Vec4};

/// How the light's shadows are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum ShadowMode {
    /// No shadows.
    None,
    /// Percentage-closer filtering of the head and hair depth.
    Pcf,
    /// Variance shadow maps: blurred depth moments and the Chebyshev bound.
    Vsm,
    /// Deep opacity maps for hair (translucent self-shadowing), PCF for the head.
    Dom,
}

impl ShadowMode {
    /// The GLSL mode number (`frame.shadow.x`, `SPEC_SHADOW_MODE`).
    pub fn index(self) -> u32 {
        match self {
            ShadowMode::None => 0,
            ShadowMode::Pcf => 1,
            ShadowMode::Vsm => 2,
            ShadowMode::Dom => 3,
        }
    }

    /// Every mode, in the command line's order.
    pub const ALL: [ShadowMode; 4] = [
        ShadowMode::None,
        ShadowMode::Pcf,
        ShadowMode::Vsm,
        ShadowMode::Dom,
    ];
    /// The optional device capability the mode cannot run without, if any (the others are
    /// what every device vkhair runs on has: see `DeviceInfo::unusable`).
    pub fn required_feature(self, info: &crate::gpu::DeviceInfo) -> Option<&'static str> {
        match self {
            // The main pass filters the blurred moments linearly.
            ShadowMode::Vsm => {
                (!info.rg32f_linear).then_some("linear filtering of R32G32_SFLOAT images")
            }
            ShadowMode::None | ShadowMode::Pcf | ShadowMode::Dom => None,
        }
    }

    /// An error naming the missing capability when this device cannot run the mode.
    pub fn check_device(self, info: &crate::gpu::DeviceInfo) -> crate::render::error::Result<()> {
        match self.required_feature(info) {
            None => Ok(()),
            Some(feature) => Err(crate::gpu::GpuError::Unsupported {
                device: info.name.clone(),
                feature,
                what: format!("`--shadows {self}`"),
                alternative: "`--shadows pcf` and `dom` run without it".into(),
            }
            .into()),
        }
    }
}

display_as_value_name!(ShadowMode);

/// How the light's shadows are drawn and filtered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowSettings {
    /// The shadow mode.
    pub mode: ShadowMode,
    /// Shadow-map width and height, texels.
    pub size: u32,
    /// PCF taps on each side of the center texel.
    pub pcf_radius: u32,
    /// Depth bias in light-linear units (the light's depth range is 1).
    pub bias: f32,
    /// VSM Gaussian blur radius, texels.
    pub vsm_blur: u32,
    /// VSM: variance floor, and the fraction of the Chebyshev bound cut to reduce light bleeding.
    pub min_variance: f32,
    /// (see `min_variance`)
    pub light_bleed: f32,
    /// DOM: opacity each hair fragment adds, and the extinction per unit opacity.
    pub dom_opacity: f32,
    /// (see `dom_opacity`)
    pub dom_extinction: f32,
    /// Follow strands and segments in the light's pass (tess technique): `None` = as the
    /// main pass. Fewer segments cost little quality in a shadow map (thesis chapter 9).
    pub strands: Option<u32>,
    /// Segments per follow strand in the light's pass.
    pub segments: u32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            mode: ShadowMode::Pcf,
            size: 1024,
            pcf_radius: 2,
            bias: 0.003,
            vsm_blur: 3,
            min_variance: 1e-6,
            light_bleed: 0.3,
            dom_opacity: 0.5,
            dom_extinction: 1.0,
            strands: None,
            segments: 10,
        }
    }
}

/// The light's perspective view of a scene sphere and the shadow uniforms for it.
pub fn shadow_uniforms(
    settings: &ShadowSettings,
    light: Vec3,
    center: Vec3,
    radius: f32,
) -> (ShadowUniforms, Mat4, Mat4) {
    let to_center = center - light;
    let d = to_center.length().max(1e-4);
    let axis = to_center / d;
    let r = radius * 1.05;
    let near = (d - r).max(d * 0.05);
    let far = d + r;
    let fov = 2.0 * (r / d).min(0.99).asin();
    let up = if axis.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    let view = glam::camera::rh::view::look_at_mat4(light, center, up);
    let proj = glam::camera::rh::proj::vulkan::perspective(fov, 1.0, near, far);
    let range = far - near;
    // Layer ends behind the first hair: a few percent of the scene radius, growing, as
    // Yuksel & Keyser suggest for a hair volume.
    let layers = Vec4::new(0.03, 0.08, 0.16, 0.32) * radius / range;
    let mode = settings.mode.index() as f32;
    let u = ShadowUniforms {
        light_view_proj: proj * view,
        shadow: Vec4::new(
            mode,
            settings.pcf_radius as f32,
            settings.bias,
            1.0 / settings.size.max(1) as f32,
        ),
        light_axis: axis.extend(0.0),
        light_range: Vec4::new(near, far, settings.min_variance, settings.light_bleed),
        dom_layers: layers,
        dom_params: Vec4::new(settings.dom_opacity, settings.dom_extinction, 0.0, 0.0),
    };
    (u, view, proj)
}

/// The light's frame: its view and projection in place of the camera's.
pub fn light_frame(
    camera_frame: &FrameUniforms,
    shadows: &ShadowUniforms,
    view: Mat4,
    proj: Mat4,
    size: u32,
) -> FrameUniforms {
    let s = size as f32;
    FrameUniforms {
        view,
        proj,
        view_proj: proj * view,
        camera_pos: camera_frame.light_pos,
        viewport: Vec4::new(s, s, 1.0 / s, 1.0 / s),
        // The light's maps draw strands at least a texel wide and opaque (no analytic coverage).
        oit: Vec4::ZERO,
        ..*camera_frame
    }
    .with_shadows(shadows)
}

/// The maps; 1x1 when shadows are off, so descriptor sets are always complete.
pub struct ShadowMaps {
    /// Width and height of every used map, texels (unused maps are 1×1).
    pub size: u32,
    /// The head's depth from the light.
    pub head_depth: Image,
    /// The hair's depth from the light.
    pub hair_depth: Image,
    /// VSM: the blurred depth moments.
    pub moments: Image,
    /// VSM: the half-blurred copy between the blur's two passes.
    pub blur_temp: Image,
    /// DOM: the deep opacity layers.
    pub opacity: Image,
    /// Nearest filtering (depth maps).
    pub nearest: Sampler,
    /// Linear filtering (moments, opacity).
    pub linear: Sampler,
}

impl ShadowMaps {
    /// Creates the maps and leaves them all in `ShaderRead` use.
    pub fn new(ctx: &Context, settings: &ShadowSettings) -> Result<ShadowMaps> {
        let size = if settings.mode == ShadowMode::None {
            1
        } else {
            settings.size.clamp(16, 8192)
        };
        let sampled = vk::ImageUsageFlags::SAMPLED;
        let depth = |name| {
            Image::new(
                ctx,
                name,
                ImageDesc::new(
                    size,
                    size,
                    vk::Format::D32_SFLOAT,
                    // Transfer: the raster technique copies its hair depth in.
                    vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                        | sampled
                        | vk::ImageUsageFlags::TRANSFER_DST,
                ),
            )
        };
        // Maps the mode does not use stay 1x1 (bound, never read).
        let color = |name, format, used: bool| {
            let n = if used { size } else { 1 };
            Image::new(
                ctx,
                name,
                ImageDesc::new(
                    n,
                    n,
                    format,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | sampled,
                ),
            )
        };
        let (vsm, dom) = (
            settings.mode == ShadowMode::Vsm,
            settings.mode == ShadowMode::Dom,
        );
        let maps = ShadowMaps {
            size,
            head_depth: depth("shadow head depth")?,
            hair_depth: depth("shadow hair depth")?,
            moments: color("vsm moments", vk::Format::R32G32_SFLOAT, vsm)?,
            blur_temp: color("vsm blur", vk::Format::R32G32_SFLOAT, vsm)?,
            opacity: color("deep opacity", vk::Format::R16G16B16A16_SFLOAT, dom)?,
            nearest: Sampler::new(ctx, false)?,
            linear: Sampler::new(ctx, true)?,
        };
        // Cleared once, so maps a mode binds but never renders (and every map before the first
        // light pass) hold defined values: depth 1 (lit) and zero moments and opacity. A plain
        // UNDEFINED -> read-only transition would leave them undefined.
        ctx.submit_and_wait(|cmd| {
            let depth = vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            };
            let color = vk::ClearValue {
                color: vk::ClearColorValue { float32: [0.0; 4] },
            };
            for image in maps.images() {
                let attachment = |clear| Attachment {
                    image,
                    load: Load::Clear(clear),
                    store: true,
                    resolve: None,
                };
                let is_depth = image.desc().format == vk::Format::D32_SFLOAT;
                let used = if is_depth {
                    cmd.transition(image, ImageUse::Undefined, ImageUse::DepthAttachment);
                    cmd.begin_rendering(&[], Some(&attachment(depth)));
                    ImageUse::DepthAttachment
                } else {
                    cmd.transition(image, ImageUse::Undefined, ImageUse::ColorAttachment);
                    cmd.begin_rendering(&[attachment(color)], None);
                    ImageUse::ColorAttachment
                };
                cmd.end_rendering();
                cmd.transition(image, used, ImageUse::ShaderRead);
            }
            Ok(())
        })?;
        Ok(maps)
    }

    /// Every map, for transitions and tests.
    pub fn images(&self) -> [&Image; 5] {
        [
            &self.head_depth,
            &self.hair_depth,
            &self.moments,
            &self.blur_temp,
            &self.opacity,
        ]
    }
}
