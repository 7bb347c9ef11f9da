//! Shading once per pixel on the hardware-rasterized techniques (`ShadingRate::Pixel`): the
//! hair's draw writes no color but each pixel's nearest fiber, its tangent, color, opacity and
//! seed, and its point, the window depth and where it lies from the pixel's center
//! ([`FIBER_FORMATS`], `glsl/common/fiber.glsl`). Then, in compute, the covered pixels are
//! listed (`glsl/pixel_shading/collect.comp`) and each is shaded once at its fiber's point
//! (`shade.comp`), and a draw over the rectangle holding them blends the colors over the head
//! (`resolve.vert`, `resolve.frag`). The main pass is recorded as three rendering scopes, as in
//! the transparency modes: the head into color and depth (depth stored), the hair into the
//! fibers depth tested against the head and writing depth, and the resolve over the color.
//!
//! Why: per fragment, every strand that crosses a pixel runs the shading model and the shadow
//! lookups there, and a CPU driver runs a fragment shader for every 4x4 block a thin strand
//! touches, so a frame of overlapping strands shades each pixel many times. Per pixel, the
//! nearest strand is shaded once, which is all the opaque mode shows when the strands are
//! opaque, on full SIMD lanes over every core. What it changes: hair that is not opaque (a
//! groom's transparency, ribbons' opacity) blends over the head only, not over the hair behind
//! it, which the depth test hides as it does when the nearest strand is drawn first.

use crate::gpu::{
    shaders, vk, Attachment, Binding, BindingResource, BlendMode, Buffer, Cmd, Context,
    DescriptorSet, GraphicsPipelineDesc, Image, ImageDesc, ImageUse, Load, MemoryLocation,
    Pipeline, Sampler, ShaderStage,
};
use crate::render::error::Result;
use crate::render::formats::{TargetFormats, FIBER_FORMATS};
use crate::render::frame::Frame;
use crate::render::targets::RenderTargets;

/// Bytes of `CoveredCount` (`glsl/pixel_shading/pixels.glsl`): the count, the shading's
/// dispatch and the covered rectangle's corners.
const COVERED_COUNT_BYTES: u64 = 32;
/// Where the shading's `VkDispatchIndirectCommand` begins in it.
const SHADE_GROUPS_OFFSET: u64 = 4;
/// The collection's runs of pixels per invocation and invocations per workgroup, one row's
/// runs per row of workgroups (`PIXELS_RUN` and `PIXELS_GROUP` in `pixels.glsl`).
const PIXELS_RUN: u32 = 32;
const PIXELS_GROUP: u32 = 64;

/// The per-pixel storage of frames up to one size, and the set that binds it (set 1 of the
/// collection, the shading and the resolve; `glsl/pixel_shading/pixels.glsl`).
struct PixelTargets {
    /// First: dropped before what it refers to.
    set: DescriptorSet,
    fiber: Image,
    /// Window depth and offset from the pixel's center.
    point: Image,
    _covered: Buffer,
    count: Buffer,
    _shaded: Buffer,
    _sampler: Sampler,
}

impl PixelTargets {
    fn new(ctx: &Context, width: u32, height: u32) -> Result<PixelTargets> {
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
        let image =
            |name, format| Image::new(ctx, name, ImageDesc::new(width, height, format, usage));
        let fiber = image("hair fibers", FIBER_FORMATS[0])?;
        let point = image("hair fiber points", FIBER_FORMATS[1])?;
        let pixels = width.max(1) as u64 * height.max(1) as u64;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let buffer =
            |name, size, usage| Buffer::new(ctx, name, size, usage, MemoryLocation::GpuOnly);
        let covered = buffer("covered hair pixels", pixels * 4, storage)?;
        let count = buffer(
            "covered hair pixel count",
            COVERED_COUNT_BYTES,
            storage | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
        )?;
        let shaded = buffer("shaded hair pixels", pixels * 4, storage)?;
        let sampler = Sampler::new(ctx, false)?;
        use vk::ShaderStageFlags as St;
        let sampled = |binding, image| Binding {
            binding,
            stages: St::COMPUTE | St::FRAGMENT,
            resource: BindingResource::SampledImage(image, &sampler),
        };
        let set = DescriptorSet::new(
            ctx,
            &[
                sampled(0, &fiber),
                sampled(1, &point),
                Binding {
                    binding: 2,
                    stages: St::COMPUTE,
                    resource: BindingResource::StorageBuffer(&covered),
                },
                Binding {
                    binding: 3,
                    stages: St::COMPUTE | St::VERTEX,
                    resource: BindingResource::StorageBuffer(&count),
                },
                Binding {
                    binding: 4,
                    stages: St::COMPUTE | St::FRAGMENT,
                    resource: BindingResource::StorageBuffer(&shaded),
                },
            ],
        )?;
        Ok(PixelTargets {
            set,
            fiber,
            point,
            _covered: covered,
            count,
            _shaded: shaded,
            _sampler: sampler,
        })
    }

    fn extent(&self) -> vk::Extent2D {
        self.fiber.extent()
    }
}

/// The fibers, and the passes that shade them and draw the colors.
pub(crate) struct PixelShading {
    collect: Pipeline,
    shade: Pipeline,
    resolve: Pipeline,
    targets: PixelTargets,
    // Last: the pipelines' layouts were made from its set (any PixelTargets' set is compatible).
    _layout_template: PixelTargets,
}

impl PixelShading {
    /// The storage of `width` x `height` frames, the shading with the main pass's shading
    /// constants and the resolve writing `formats.color` (one sample).
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        width: u32,
        height: u32,
    ) -> Result<PixelShading> {
        debug_assert!(
            !formats.multisampled(),
            "per-pixel shading draws one sample"
        );
        let template = PixelTargets::new(ctx, 1, 1)?;
        let sets = [frame_set, &template.set];
        let collect = Pipeline::compute(ctx, shaders::PIXEL_SHADING_COLLECT_COMP, &sets, 0)?;
        let shade = Pipeline::compute_specialized(
            ctx,
            shaders::PIXEL_SHADING_SHADE_COMP,
            &sets,
            0,
            formats.shading_constants(),
        )?;
        let stages = [
            (ShaderStage::Vertex, shaders::PIXEL_SHADING_RESOLVE_VERT),
            (ShaderStage::Fragment, shaders::PIXEL_SHADING_RESOLVE_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("hair pixel resolve", &stages);
        desc.depth_test = false;
        desc.depth_write = false;
        desc.blend = BlendMode::Alpha;
        let color = [formats.color];
        desc.color_formats = &color;
        desc.samples = formats.samples;
        desc.sets = &sets;
        let resolve = Pipeline::graphics(ctx, &desc)?;
        Ok(PixelShading {
            collect,
            shade,
            resolve,
            targets: PixelTargets::new(ctx, width, height)?,
            _layout_template: template,
        })
    }

    /// Makes the storage cover frames of `width` x `height` (nothing when it already does).
    /// The GPU must be done with the previous frames.
    pub fn fit(&mut self, ctx: &Context, width: u32, height: u32) -> Result<()> {
        let e = self.targets.extent();
        if e.width < width || e.height < height {
            self.targets = PixelTargets::new(ctx, e.width.max(width), e.height.max(height))?;
        }
        Ok(())
    }

    /// Whether the storage covers `extent`.
    pub fn covers(&self, extent: vk::Extent2D) -> bool {
        let e = self.targets.extent();
        extent.width <= e.width && extent.height <= e.height
    }

    /// Ends the head's rendering scope and begins the hair's: into the fibers, their depth
    /// cleared to the far plane, with the head's depth (which the head's scope must store),
    /// tested and written.
    pub fn begin_hair(&self, cmd: &Cmd, targets: &RenderTargets) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        cmd.end_rendering();
        let t = &self.targets;
        // The count restarts, after the previous frame's collection, shading and resolve.
        cmd.memory_barrier(
            (
                S::COMPUTE_SHADER | S::DRAW_INDIRECT | S::VERTEX_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE | A::INDIRECT_COMMAND_READ,
            ),
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
        );
        cmd.fill_buffer(&t.count, 0, 8, 0);
        cmd.fill_buffer(&t.count, 8, 8, 1);
        cmd.fill_buffer(&t.count, 16, 8, u32::MAX);
        cmd.fill_buffer(&t.count, 24, 8, 0);
        // The previous frame's collection, shading and resolve sampled them.
        cmd.discard(&t.fiber, ImageUse::ShaderRead, ImageUse::ColorAttachment);
        cmd.discard(&t.point, ImageUse::ShaderRead, ImageUse::ColorAttachment);
        cmd.transition(
            &targets.depth,
            ImageUse::DepthAttachment,
            ImageUse::DepthAttachment,
        );
        // The far plane's depth, 1.0, as bits.
        let far = vk::ClearValue {
            color: vk::ClearColorValue {
                uint32: [1.0f32.to_bits(), 0, 0, 0],
            },
        };
        cmd.begin_rendering(
            &[
                // Read only where the depth says a fiber was written.
                Attachment {
                    image: &t.fiber,
                    load: Load::DontCare,
                    store: true,
                    resolve: None,
                },
                Attachment {
                    image: &t.point,
                    load: Load::Clear(far),
                    store: true,
                    resolve: None,
                },
            ],
            Some(&Attachment {
                image: &targets.depth,
                load: Load::Keep,
                // The hair's depth stays in an application's frame, as when shaded per
                // fragment.
                store: targets.loads,
                resolve: None,
            }),
        );
    }

    /// Ends the hair's scope, lists and shades the covered pixels, and draws their colors over
    /// the color target, leaving the rendering scope of the resolve open (the frame ends it).
    pub fn resolve(&self, cmd: &Cmd, targets: &RenderTargets, frame: &Frame) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        cmd.end_rendering();
        let t = &self.targets;
        cmd.transition(&t.fiber, ImageUse::ColorAttachment, ImageUse::ShaderRead);
        cmd.transition(&t.point, ImageUse::ColorAttachment, ImageUse::ShaderRead);
        // The cleared count before the collection; the previous frame's resolve read the
        // colors the shading is about to write.
        cmd.memory_barrier(
            (
                S::ALL_TRANSFER | S::FRAGMENT_SHADER,
                A::TRANSFER_WRITE | A::SHADER_STORAGE_READ,
            ),
            (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            ),
        );
        let extent = targets.output().extent();
        self.bind(cmd, &self.collect, frame);
        let runs = extent.width.div_ceil(PIXELS_RUN);
        cmd.dispatch(runs.div_ceil(PIXELS_GROUP), extent.height, 1);
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::COMPUTE_SHADER | S::DRAW_INDIRECT,
                A::SHADER_STORAGE_READ | A::INDIRECT_COMMAND_READ,
            ),
        );
        self.bind(cmd, &self.shade, frame);
        cmd.dispatch_indirect(&t.count, SHADE_GROUPS_OFFSET);
        // The resolve's vertices read the rectangle, its fragments the colors.
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::VERTEX_SHADER | S::FRAGMENT_SHADER,
                A::SHADER_STORAGE_READ,
            ),
        );
        targets.begin_color_pass(cmd);
        self.bind(cmd, &self.resolve, frame);
        // Two triangles over the covered rectangle (`glsl/pixel_shading/resolve.vert`).
        cmd.draw(6, 1, 0, 0);
    }

    /// Binds `pipeline` with the frame set and the storage.
    fn bind(&self, cmd: &Cmd, pipeline: &Pipeline, frame: &Frame) {
        cmd.bind_pipeline(pipeline);
        cmd.bind_descriptor_set(pipeline, 0, frame.set);
        cmd.bind_descriptor_set(pipeline, 1, &self.targets.set);
    }
}
