//! The light's passes, before the main pass: head and hair depth (the hair drawn by its
//! technique's light's hair, with its own strand count and segments), then VSM moments with a
//! separable blur, or the deep-opacity layers. Leaves every map in `ShaderRead` use.

pub mod maps;

use crate::gpu::{
    shaders, vk, Binding, BindingResource, Buffer, Cmd, Context, DescriptorSet,
    GraphicsPipelineDesc, Image, MemoryLocation, Pipeline, ShaderStage,
};
use crate::render::error::Result;
use crate::render::formats::TargetFormats;
use crate::render::frame::{Frame, FrameUniforms};
use crate::render::hair_technique::{HairInputs, LightHair, LightTarget, MainHair};
use crate::render::head::HeadPass;
use crate::render::map_scope;
use crate::render::strands::StrandSettings;
use maps::{ShadowMaps, ShadowMode, ShadowSettings};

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

/// The light's passes of one renderer.
pub struct ShadowPass {
    settings: ShadowSettings,
    head: Option<HeadPass>,
    hair: Box<dyn LightHair>,
    moments: Option<(Pipeline, Blur)>,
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
    /// The light's passes into `maps` for `shadows`, the hair built by the main pass's `hair`
    /// at the light's strand count and segments (thesis chapter 9).
    pub fn new(
        ctx: &Context,
        maps: &ShadowMaps,
        shadows: &ShadowSettings,
        hair: &dyn MainHair,
        inputs: &HairInputs,
    ) -> Result<ShadowPass> {
        let light_uniforms = Buffer::new(
            ctx,
            "light frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        let light_set = DescriptorSet::new(ctx, &frame_bindings(&light_uniforms, maps))?;
        let head = inputs
            .scene
            .head
            .as_ref()
            .map(|m| HeadPass::new(ctx, &TargetFormats::depth_only(), &light_set, m))
            .transpose()?;
        let light = LightTarget {
            frame_set: &light_set,
            strands: StrandSettings {
                count: shadows.strands.or(inputs.strands.count),
                segments: shadows.segments,
                ..*inputs.strands
            },
            map_size: maps.size,
            deep_opacity: shadows.mode == ShadowMode::Dom,
        };
        let hair = hair.light_hair(ctx, &light, inputs)?;
        let moments = match shadows.mode {
            ShadowMode::Vsm => Some(vsm_pipelines(ctx, maps, &light_set)?),
            _ => None,
        };
        Ok(ShadowPass {
            settings: *shadows,
            head,
            hair,
            moments,
            light_set,
            light_uniforms,
        })
    }

    /// What draws the hair's depth (the technique's name).
    pub fn hair_name(&self) -> &'static str {
        self.hair.name()
    }

    /// Writes the light's frame uniforms (see `maps::light_frame`).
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
        map_scope::depth(cmd, &maps.head_depth, || {
            if let Some(h) = &self.head {
                h.record(cmd, &frame);
            }
        });
        self.hair.record_depth(cmd, &frame, &maps.hair_depth);
        if let Some((moments, blur)) = &self.moments {
            map_scope::color(cmd, &maps.moments, || {
                cmd.bind_pipeline(moments);
                cmd.bind_descriptor_set(moments, 0, &self.light_set);
                cmd.draw(3, 1, 0, 0);
            });
            let radius = self.settings.vsm_blur as i32;
            for (target, set, direction) in [
                (&maps.blur_temp, &blur.horizontal, [1i32, 0]),
                (&maps.moments, &blur.vertical, [0, 1]),
            ] {
                map_scope::color(cmd, target, || {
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
        if self.settings.mode == ShadowMode::Dom {
            map_scope::color(cmd, &maps.opacity, || self.hair.draw_opacity(cmd, &frame));
        }
    }
}

/// VSM: the moments from the depth maps and the blur that filters them.
fn vsm_pipelines(
    ctx: &Context,
    maps: &ShadowMaps,
    light_set: &DescriptorSet,
) -> Result<(Pipeline, Blur)> {
    let format = maps.moments.desc().format;
    let moments = fullscreen(
        ctx,
        "vsm moments",
        shaders::SHADOWS_MOMENTS_FRAG,
        format,
        &[light_set],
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
    let pipeline = fullscreen(
        ctx,
        "vsm blur",
        shaders::SHADOWS_BLUR_FRAG,
        format,
        &[&horizontal],
        16,
    )?;
    Ok((
        moments,
        Blur {
            pipeline,
            horizontal,
            vertical,
        },
    ))
}
