//! The renderer: owns the passes and records one frame.

use crate::gpu::{vk, Buffer, Cmd, Context, DescriptorSet, MemoryLocation, QueryPool};
use crate::hair::follow::GuideSet;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::formats::TargetFormats;
use crate::render::formats::Transparency;
use crate::render::frame::{Frame, FrameState, FrameUniforms, Mark};
use crate::render::hair_technique::{HairInputs, MainHair, PassTarget};
use crate::render::head::HeadPass;
use crate::render::pixel_shading::PixelShading;
use crate::render::settings::{RenderSettings, ShadingRate};
use crate::render::shading::volume_color;
use crate::render::shadows::maps::{light_frame, shadow_uniforms, ShadowMaps, ShadowMode};
use crate::render::shadows::{frame_bindings, ShadowPass};
use crate::render::simulation::Simulation;
use crate::render::targets::RenderTargets;
use crate::render::transparency::kbuffer::{KBuffer, KBufferStats};
use crate::render::transparency::{self, OitInputs, OitPass};
use crate::scene::Scene;
use glam::{Vec3, Vec4};

/// Every pass of one frame, built for one [`RenderSettings`].
pub struct Renderer {
    formats: TargetFormats,
    settings: RenderSettings,
    /// Bounding sphere of the scene, for the light's projection.
    center: Vec3,
    radius: f32,
    /// The mean free path of a view ray in the hair, scene units (WBOIT's depth weight).
    free_path: f32,
    /// Multiple scattering's volume color table for the settings' shading parameters.
    hair_volume: volume_color::VolumeTable,
    // Passes first: they are dropped before the uniform buffer and maps their sets refer to.
    head: Option<HeadPass>,
    hair: Box<dyn MainHair>,
    shadow: Option<ShadowPass>,
    sim: Option<Simulation>,
    /// The composite or resolve of the transparency modes (none when opaque).
    oit: Option<OitPass>,
    /// The fibers and their resolve when the hair is shaded once per pixel.
    pixel: Option<PixelShading>,
    /// Where the main pass's hair is shaded, as it applied.
    shading_rate: ShadingRate,
    frame_set: DescriptorSet,
    frame_uniforms: Buffer,
    shadow_maps: ShadowMaps,
    /// The k-buffer mode's lists (bound by the frame set, so after it).
    kbuffer: Option<KBuffer>,
}

impl Renderer {
    /// The passes of `settings` for `scene`, drawing into targets of `formats`. `guides` is
    /// required by every technique but brute force (see `Scene::guides_from`).
    pub fn new(
        ctx: &Context,
        formats: TargetFormats,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<Renderer> {
        let settings = &settings.resolved(scene);
        let info = ctx.info();
        settings.technique.check_device(info)?;
        settings.shadows.mode.check_device(info)?;
        settings.transparency.check_device(info)?;
        if settings.smooth_lines_apply() && !info.smooth_lines {
            log::warn!(
                "{}: no VK_EXT_line_rasterization smoothLines, so the lines are aliased",
                info.name
            );
        }
        let formats = TargetFormats {
            wireframe: settings.wireframe && info.fill_mode_non_solid,
            shading: Some(settings.shading_spec().constants()),
            smooth_lines: settings.smooth_lines_drawn(info),
            // An application's multisampled targets keep the per-fragment shading.
            pixel_shading: settings.shades_per_pixel(info) && !formats.multisampled(),
            ..formats
        };
        if formats.transparency != settings.transparency
            || (settings.transparency.coverage() && formats.multisampled())
        {
            return Err(RenderError::Invalid(format!(
                "render targets made for `{}` transparency with {:?} samples cannot draw `{}` \
                 (make them with RenderSettings::target_formats)",
                formats.transparency, formats.samples, settings.transparency
            )));
        }
        let frame_uniforms = Buffer::new(
            ctx,
            "frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        let shadow_maps = ShadowMaps::new(ctx, &settings.shadows)?;
        let kbuffer = match settings.transparency {
            Transparency::KBuffer => Some(KBuffer::new(
                ctx,
                settings.width,
                settings.height,
                settings.kbuffer_nodes,
            )?),
            _ => None,
        };
        let frame_set = main_frame_set(ctx, &frame_uniforms, &shadow_maps, kbuffer.as_ref())?;
        let head = scene
            .head
            .as_ref()
            .map(|m| HeadPass::new(ctx, &formats, &frame_set, m))
            .transpose()?;
        let sim = Simulation::for_settings(ctx, scene, guides, settings)?;
        let inputs = HairInputs {
            scene,
            guides,
            strands: &settings.strands,
            points: sim.as_ref().map(|s| s.pass.points()),
            transparency: settings.transparency,
            shade_per_vertex: settings.shades_per_vertex(info) && !formats.pixel_shading,
            width: settings.width,
            height: settings.height,
        };
        let hair_formats = formats.hair();
        let target = PassTarget {
            formats: &hair_formats,
            frame_set: &frame_set,
        };
        let hair = settings.technique.room().main_hair(ctx, target, &inputs)?;
        let shading_rate = if formats.pixel_shading || !settings.technique.writes_fibers() {
            ShadingRate::Pixel
        } else if hair.shades_per_vertex() {
            ShadingRate::Vertex
        } else {
            ShadingRate::Fragment
        };
        let oit = match settings.transparency {
            Transparency::Opaque => None,
            _ => Some(OitPass::new(ctx, &formats, &frame_set)?),
        };
        let pixel = formats
            .pixel_shading
            .then(|| PixelShading::new(ctx, &formats, &frame_set, settings.width, settings.height))
            .transpose()?;
        let shadow = match settings.shadows.mode {
            ShadowMode::None => None,
            _ => Some(ShadowPass::new(
                ctx,
                &shadow_maps,
                &settings.shadows,
                hair.as_ref(),
                &inputs,
            )?),
        };
        let (lo, hi) = scene.bounds();
        let radius = ((hi - lo).length() * 0.5).max(1e-3);
        let follow_strands = settings
            .technique
            .draws_follow_strands()
            .then_some(settings.strands.count)
            .flatten();
        Ok(Renderer {
            formats,
            settings: settings.clone(),
            center: (lo + hi) * 0.5,
            radius,
            free_path: transparency::free_path(
                &scene.groom,
                follow_strands,
                &settings.strands.ribbon,
                radius,
            ),
            hair_volume: volume_color::table(&settings.shading_params),
            head,
            hair,
            shadow,
            sim,
            oit,
            pixel,
            shading_rate,
            frame_set,
            frame_uniforms,
            shadow_maps,
            kbuffer,
        })
    }

    /// Makes the k-buffer's lists and the hair's per-pixel storage cover frames of `width` x
    /// `height` (nothing when they already do), keeping the pool's nodes per pixel. The GPU
    /// must be done with the previous frames (the lists, the words and the frame set are
    /// replaced).
    pub fn fit(&mut self, ctx: &Context, width: u32, height: u32) -> Result<()> {
        self.hair.fit(ctx, width, height)?;
        if let Some(pixel) = &mut self.pixel {
            pixel.fit(ctx, width, height)?;
        }
        let Some(k) = &self.kbuffer else {
            return Ok(());
        };
        let e = k.extent();
        if e.width >= width && e.height >= height {
            return Ok(());
        }
        let (w, h) = (e.width.max(width), e.height.max(height));
        let kbuffer = KBuffer::new(ctx, w, h, self.settings.kbuffer_nodes)?;
        self.frame_set =
            main_frame_set(ctx, &self.frame_uniforms, &self.shadow_maps, Some(&kbuffer))?;
        self.kbuffer = Some(kbuffer);
        Ok(())
    }

    /// What the last completed frame put into the k-buffer (`None` in the other modes).
    pub fn kbuffer_stats(&self) -> Result<Option<KBufferStats>> {
        Ok(self.kbuffer.as_ref().map(KBuffer::stats).transpose()?)
    }

    /// Strands the main pass draws per frame (follow strands, guides or the groom's).
    pub fn strands_drawn(&self) -> u64 {
        self.hair.strands_drawn()
    }

    /// Where the main pass shades the hair, as it applies to these settings and targets: once
    /// per pixel, per strand vertex (`lines`, `ribbons`) or per fragment.
    pub fn shading_rate(&self) -> ShadingRate {
        self.shading_rate
    }

    /// What draws the hair in the light's passes: the technique's name, which may be a
    /// cheaper variant of the main pass's (`None` without shadows).
    pub fn light_hair(&self) -> Option<&'static str> {
        self.shadow.as_ref().map(ShadowPass::hair_name)
    }

    /// The guide simulation (`RenderSettings::sim` with a technique that draws follow strands).
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// The formats the renderer's pipelines were made for.
    pub fn formats(&self) -> &TargetFormats {
        &self.formats
    }

    /// The settings the renderer draws, with "automatic" values resolved.
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// Uploads this frame's uniforms. The GPU must not be reading the previous frame's copy
    /// (callers wait for the frame's fence first).
    pub fn update(&self, state: &FrameState) -> Result<()> {
        let s = &self.settings;
        let (shadows, light_view, light_proj) = shadow_uniforms(
            &s.shadows,
            state.light.position(state.time),
            self.center,
            self.radius,
        );
        let mut u = state.uniforms().with_shadows(&shadows);
        u.hair_shading = s.shading_params;
        u.hair_volume = self.hair_volume;
        if let Some(c) = s.hair_color {
            u.hair_shading.base_color = c.extend(1.0);
        }
        let override_color = if s.hair_color.is_some() { 1.0 } else { 0.0 };
        if let Some(sim) = &self.sim {
            u.head_model = sim.pose().matrix();
        }
        u.hair_model = Vec4::new(
            s.shading.index() as f32,
            s.hair_light_gain,
            0.08,
            override_color,
        );
        // WBOIT weights exp(-(depth - near) / free path): what a ray keeps after that depth in
        // hair of the groom's mean density, from the near side of the scene's bounding sphere
        // (view depth along the camera axis, as gl_FragCoord.w gives).
        let t = s.transparency;
        let forward = (state.camera.target - state.camera.eye).normalize_or_zero();
        let near = (self.center - state.camera.eye).dot(forward) - self.radius;
        u.oit = Vec4::new(
            t.index() as f32,
            if t.coverage() { 1.0 } else { 0.0 },
            near,
            1.0 / self.free_path,
        );
        self.frame_uniforms.write(0, bytemuck::bytes_of(&u))?;
        if let Some(shadow) = &self.shadow {
            shadow.update(&light_frame(
                &u,
                &shadows,
                light_view,
                light_proj,
                self.shadow_maps.size,
            ))?;
        }
        Ok(())
    }

    /// Records one frame into `targets`, leaving the output image in `ColorAttachment` use.
    pub fn render_frame(&self, cmd: &Cmd, targets: &RenderTargets, state: &FrameState) {
        self.render_frame_timed(cmd, targets, state, None);
    }

    /// [`Renderer::render_frame`], writing a GPU timestamp at each [`Mark`] when `timer` is given.
    pub fn render_frame_timed(
        &self,
        cmd: &Cmd,
        targets: &RenderTargets,
        state: &FrameState,
        timer: Option<&QueryPool>,
    ) {
        let mark = |m: Mark| {
            if let Some(t) = timer {
                cmd.timestamp(t, m as u32);
            }
        };
        let frame = Frame {
            set: &self.frame_set,
            state,
        };
        self.check_fits(targets);
        mark(Mark::Start);
        if let Some(sim) = &self.sim {
            sim.record(cmd);
        }
        mark(Mark::Simulate);
        self.hair.generate(cmd);
        mark(Mark::Generate);
        self.record_shadows(cmd, &frame);
        mark(Mark::Shadow);
        self.hair.shade(cmd, &frame);
        mark(Mark::Shade);
        // The OIT and per-pixel hair passes test against the head's depth in a scope of
        // their own.
        targets.begin_main_pass(cmd, self.oit.is_some() || self.pixel.is_some());
        if self.hair.before_head() && self.pixel.is_none() {
            self.record_hair(cmd, targets, &frame);
            mark(Mark::Hair);
            self.record_head(cmd, &frame);
            mark(Mark::Head);
        } else {
            self.record_head(cmd, &frame);
            mark(Mark::Head);
            self.record_hair(cmd, targets, &frame);
            mark(Mark::Hair);
        }
        cmd.end_rendering(); // the MSAA resolve happens here
        mark(Mark::End);
    }

    /// Per-pixel storage must cover the targets ([`Renderer::fit`]).
    fn check_fits(&self, targets: &RenderTargets) {
        if let Some(pixel) = &self.pixel {
            let t = targets.output().extent();
            debug_assert!(
                pixel.covers(t),
                "{}x{} targets for smaller fibers (Renderer::fit)",
                t.width,
                t.height
            );
        }
        if let Some(k) = &self.kbuffer {
            let (e, t) = (k.extent(), targets.output().extent());
            debug_assert!(
                t.width <= e.width && t.height <= e.height,
                "{}x{} targets for {}x{} k-buffer lists (Renderer::fit)",
                t.width,
                t.height,
                e.width,
                e.height
            );
        }
    }

    fn record_head(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(head) = &self.head {
            head.record(cmd, frame);
        }
    }

    /// The hair in the main pass, through the transparency mode's targets or per-pixel
    /// shading's fibers.
    fn record_hair(&self, cmd: &Cmd, targets: &RenderTargets, frame: &Frame) {
        if let Some(pixel) = &self.pixel {
            pixel.begin_hair(cmd, targets);
            self.hair.draw(cmd, frame);
            pixel.resolve(cmd, targets, frame);
            return;
        }
        match &self.oit {
            None => self.hair.draw(cmd, frame),
            Some(oit) => {
                let inputs = match &self.kbuffer {
                    Some(k) => OitInputs::KBuffer(k, &self.frame_set),
                    None => OitInputs::Wboit(
                        targets
                            .oit
                            .as_ref()
                            .expect("OIT targets for a WBOIT renderer"),
                    ),
                };
                oit.begin_hair(cmd, targets, inputs);
                self.hair.draw(cmd, frame);
                oit.composite(cmd, targets, inputs);
            }
        }
    }

    /// The light's passes (nothing when shadows are off).
    fn record_shadows(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(shadow) = &self.shadow {
            shadow.record(cmd, &self.shadow_maps, frame);
        }
    }

    /// A frame's work up to its light's passes, which leave the maps for `state` in
    /// `ShaderRead` use (for probes of the maps).
    pub(crate) fn record_light_passes(&self, cmd: &Cmd, state: &FrameState) {
        self.hair.generate(cmd);
        let frame = Frame {
            set: &self.frame_set,
            state,
        };
        self.record_shadows(cmd, &frame);
    }

    /// The light's maps (in `ShaderRead` use between frames).
    pub fn shadow_maps(&self) -> &ShadowMaps {
        &self.shadow_maps
    }

    pub(crate) fn frame_set(&self) -> &DescriptorSet {
        &self.frame_set
    }
}

/// The main pass's frame set: the uniforms and the light's maps, and the k-buffer's lists when
/// the mode has them.
fn main_frame_set(
    ctx: &Context,
    uniforms: &Buffer,
    maps: &ShadowMaps,
    kbuffer: Option<&KBuffer>,
) -> Result<DescriptorSet> {
    let mut bindings = frame_bindings(uniforms, maps);
    if let Some(k) = kbuffer {
        bindings.extend(k.bindings());
    }
    Ok(DescriptorSet::new(ctx, &bindings)?)
}
