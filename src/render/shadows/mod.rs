//! The light's passes, before the main pass: head and hair depth (the hair generated like the
//! main pass, with its own strand count and segments), then VSM moments with a separable blur,
//! or the deep-opacity layers. Leaves every map in `ShaderRead` use.

pub mod maps;

use crate::gpu::{
    shaders, vk, Attachment, Binding, BindingResource, Buffer, Cmd, Context, DescriptorSet,
    GraphicsPipelineDesc, Image, ImageUse, Load, MemoryLocation, Pipeline, ShaderStage,
};
use crate::hair::follow::GuideSet;
use crate::render::frame::FrameUniforms;
use crate::render::generated::strands::Detail;
use crate::render::head::HeadPass;
use crate::render::raster::light_pass::RasterDepthPass;
use crate::render::renderer::{Frame, HairPass};
use crate::render::shadows::maps::{ShadowMaps, ShadowMode, ShadowSettings};
use crate::render::targets::TargetFormats;
use crate::render::{RenderSettings, Result, Technique};
use crate::scene::Scene;

/// Bindings of descriptor set 0 (`frame.glsl` + `shadows.glsl`): the frame uniforms and the maps.
pub fn frame_bindings<'a>(uniforms: &'a Buffer, maps: &'a ShadowMaps) -> Vec<Binding<'a>> {
    let stages = vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE;
    let image = |binding, image: &'a Image, linear: bool| Binding {
        binding,
        stages,
        resource: BindingResource::SampledImage(
            image,
            if linear { &maps.linear } else { &maps.nearest },
        ),
    };
    vec![
        Binding {
            binding: 0,
            stages,
            resource: BindingResource::UniformBuffer(uniforms),
        },
        image(1, &maps.head_depth, false),
        image(2, &maps.hair_depth, false),
        image(3, &maps.moments, true),
        image(4, &maps.opacity, true),
    ]
}

struct Blur {
    pipeline: Pipeline,
    /// Reads the moments (horizontal pass) and the half-blurred copy (vertical pass).
    horizontal: DescriptorSet,
    vertical: DescriptorSet,
}

/// How the light's hair depth map is made.
// One per shadow pass, never in a collection: the size difference between variants is harmless.
#[allow(clippy::large_enum_variant)]
enum HairDepth {
    /// Drawn by the main pass's technique.
    Drawn(HairPass),
    /// Rasterized in compute (the raster technique).
    Rasterized(RasterDepthPass),
}

pub struct ShadowPass {
    settings: ShadowSettings,
    head: Option<HeadPass>,
    hair: HairDepth,
    moments: Option<(Pipeline, Blur)>,
    opacity: Option<HairPass>,
    // Last: the pipelines above refer to the light's set and uniforms.
    light_set: DescriptorSet,
    light_uniforms: Buffer,
}

fn fullscreen(
    ctx: &Context,
    name: &str,
    fragment: &[u32],
    format: vk::Format,
    sets: &[&DescriptorSet],
    push: u32,
) -> Result<Pipeline> {
    let stages = [
        (ShaderStage::Vertex, shaders::SHADOWS_FULLSCREEN_VERT),
        (ShaderStage::Fragment, fragment),
    ];
    let mut desc = GraphicsPipelineDesc::new(name, &stages);
    desc.depth_test = false;
    desc.depth_write = false;
    let formats = [format];
    desc.color_formats = &formats;
    desc.sets = sets;
    desc.push_constant_size = push;
    Ok(Pipeline::graphics(ctx, &desc)?)
}

impl ShadowPass {
    pub fn new(
        ctx: &Context,
        maps: &ShadowMaps,
        main_hair: &HairPass,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<ShadowPass> {
        let shadows = settings.shadows;
        let light_uniforms = Buffer::new(
            ctx,
            "light frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        let light_set = DescriptorSet::new(ctx, &frame_bindings(&light_uniforms, maps))?;
        let depth = TargetFormats::depth_only();
        let head = scene
            .head
            .as_ref()
            .map(|m| HeadPass::new(ctx, &depth, &light_set, m))
            .transpose()?;
        // The light's hair: same technique, its own density and segments (thesis chapter 9).
        let mut light_settings = settings.clone();
        light_settings.tess.strands = shadows.strands.or(settings.tess.strands);
        light_settings.tess.segments = shadows.segments;
        if settings.technique == Technique::Tess
            && shadows.mode != ShadowMode::Dom
            && fibers_under_a_texel(scene, settings, maps.size)
        {
            // Depth ribbons about a texel wide are one-texel lines: the isolines drawn as lines
            // leave nearly the same map and skip the geometry shader (thesis scene: the
            // light's pass 143 -> 82-89 ms, frames 485/500 -> 423/442 ms alternated).
            light_settings.technique = Technique::TessLines;
        }
        let main = Some(main_hair);
        let hair = match (main_hair, guides) {
            // Rasterized in compute as the main pass is, at the light's detail.
            (HairPass::Raster(r), Some(g)) => {
                let strands = r.strands().clone();
                let input = g.follow.strand_count();
                let detail = Detail::of(&strands, input, &light_settings.tess);
                HairDepth::Rasterized(RasterDepthPass::new(
                    ctx, &light_set, strands, detail, maps.size,
                )?)
            }
            _ => HairDepth::Drawn(HairPass::sharing(
                ctx,
                &depth,
                &light_set,
                main,
                scene,
                guides,
                &light_settings,
            )?),
        };
        let moments = if shadows.mode == ShadowMode::Vsm {
            let pipeline = fullscreen(
                ctx,
                "vsm moments",
                shaders::SHADOWS_MOMENTS_FRAG,
                maps.moments.desc().format,
                &[&light_set],
                0,
            )?;
            let source = |image| {
                DescriptorSet::new(
                    ctx,
                    &[Binding {
                        binding: 0,
                        stages: vk::ShaderStageFlags::FRAGMENT,
                        resource: BindingResource::SampledImage(image, &maps.nearest),
                    }],
                )
            };
            let horizontal = source(&maps.moments)?;
            let vertical = source(&maps.blur_temp)?;
            let blur = fullscreen(
                ctx,
                "vsm blur",
                shaders::SHADOWS_BLUR_FRAG,
                maps.moments.desc().format,
                &[&horizontal],
                16,
            )?;
            Some((
                pipeline,
                Blur {
                    pipeline: blur,
                    horizontal,
                    vertical,
                },
            ))
        } else {
            None
        };
        let opacity = if shadows.mode == ShadowMode::Dom {
            Some(HairPass::sharing(
                ctx,
                &TargetFormats::opacity(),
                &light_set,
                main,
                scene,
                guides,
                &light_settings,
            )?)
        } else {
            None
        };
        Ok(ShadowPass {
            settings: shadows,
            head,
            hair,
            moments,
            opacity,
            light_set,
            light_uniforms,
        })
    }

    /// Writes the light's frame uniforms (see `shadow_maps::light_frame`).
    pub fn update(&self, light_frame: &FrameUniforms) -> Result<()> {
        self.light_uniforms
            .write(0, bytemuck::bytes_of(light_frame))?;
        Ok(())
    }

    pub fn record(&self, cmd: &Cmd, maps: &ShadowMaps, frame: &Frame) {
        let frame = Frame {
            set: &self.light_set,
            state: frame.state,
        };
        let clear_depth = vk::ClearValue {
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 1.0,
                stencil: 0,
            },
        };
        let clear_color = vk::ClearValue {
            color: vk::ClearColorValue { float32: [0.0; 4] },
        };
        // Every map is in `ShaderRead` use between passes: sampled by the previous frame's main
        // pass or, within this one, by the blur that reads it. Its old contents are cleared,
        // but the discard must still wait for those reads.
        let depth_scope = |image: &Image, draw: &dyn Fn()| {
            cmd.discard(image, ImageUse::ShaderRead, ImageUse::DepthAttachment);
            cmd.begin_rendering(
                &[],
                Some(&Attachment {
                    image,
                    load: Load::Clear(clear_depth),
                    store: true,
                    resolve: None,
                }),
            );
            draw();
            cmd.end_rendering();
            cmd.transition(image, ImageUse::DepthAttachment, ImageUse::ShaderRead);
        };
        let color_scope = |image: &Image, draw: &dyn Fn()| {
            cmd.discard(image, ImageUse::ShaderRead, ImageUse::ColorAttachment);
            cmd.begin_rendering(
                &[Attachment {
                    image,
                    load: Load::Clear(clear_color),
                    store: true,
                    resolve: None,
                }],
                None,
            );
            draw();
            cmd.end_rendering();
            cmd.transition(image, ImageUse::ColorAttachment, ImageUse::ShaderRead);
        };
        depth_scope(&maps.head_depth, &|| {
            if let Some(h) = &self.head {
                h.record(cmd, &frame);
            }
        });
        match &self.hair {
            HairDepth::Rasterized(r) => r.record(cmd, &frame, &maps.hair_depth),
            HairDepth::Drawn(hair) => depth_scope(&maps.hair_depth, &|| hair.record(cmd, &frame)),
        }
        if let Some((moments, blur)) = &self.moments {
            color_scope(&maps.moments, &|| {
                cmd.bind_pipeline(moments);
                cmd.bind_descriptor_set(moments, 0, &self.light_set);
                cmd.draw(3, 1, 0, 0);
            });
            let radius = self.settings.vsm_blur as i32;
            for (target, set, direction) in [
                (&maps.blur_temp, &blur.horizontal, [1i32, 0]),
                (&maps.moments, &blur.vertical, [0, 1]),
            ] {
                color_scope(target, &|| {
                    cmd.bind_pipeline(&blur.pipeline);
                    cmd.bind_descriptor_set(&blur.pipeline, 0, set);
                    cmd.push_constants(
                        &blur.pipeline,
                        bytemuck::cast_slice(&[direction[0], direction[1], radius, 0]),
                    );
                    cmd.draw(3, 1, 0, 0);
                });
            }
        }
        if let Some(opacity) = &self.opacity {
            color_scope(&maps.opacity, &|| opacity.record(cmd, &frame));
        }
    }
}

/// True when the widest ribbon the hair draws (fiber diameter times the ribbon width scale) is
/// within half a texel of a one-texel line at the scene's center: the light's frustum holds the
/// scene's bounding sphere, so a texel there is about the sphere's diameter over the map size.
/// Measured with the light's tess hair drawn either way (`render --technique tess --shadows
/// pcf --shading marschner`, 512²): the pictures differ by a mean of 0.12 levels of 255 on
/// hair pixels for the built-in scene (ribbons 1.16 texels wide), 0.16 for the TressFX ponytail
/// (0.64), 0.58 for the bear.
fn fibers_under_a_texel(scene: &Scene, settings: &RenderSettings, map_size: u32) -> bool {
    let (lo, hi) = scene.bounds();
    let texel = (hi - lo).length() / map_size.max(1) as f32;
    let widest = scene.groom.thickness.iter().fold(0.0f32, |a, &b| a.max(b));
    widest * settings.tess.ribbon.width_scale <= 1.5 * texel
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lights_tess_hair_is_lines_only_where_ribbons_are_about_a_texel_wide() {
        let mut scene = crate::scene::built_in_groom(200);
        let settings = RenderSettings::default();
        // The built-in groom's ribbons: about a texel wide in a 1024² map, several in a 4096² one.
        assert!(fibers_under_a_texel(&scene, &settings, 1024));
        assert!(!fibers_under_a_texel(&scene, &settings, 4096));
        scene.groom.thickness.iter_mut().for_each(|t| *t *= 3.0);
        assert!(!fibers_under_a_texel(&scene, &settings, 1024));
    }
}
