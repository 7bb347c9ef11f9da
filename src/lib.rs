//! vkhair: real-time strand hair on Vulkan. A groom (Yuksel `.hair`, TressFX `.tfx`,
//! USC-HairSalon `.data`, USD `BasisCurves` in `.usda`, `.usdc` or `.usdz`) is drawn as brute-force line strips, as
//! guide strands in camera-facing ribbons, or as follow strands that the tessellation stages
//! generate from guide strands over a growth mesh; shaded Kajiya-Kay or Marschner, shadowed by
//! PCF, VSM or deep opacity maps.
//!
//! # Layers
//!
//! Each module uses only those above it:
//!
//! * [`gpu`]: instance, device, allocator and RAII Vulkan objects; the only `unsafe`.
//! * [`geometry`]: meshes (the head, growth meshes) shared by the CPU data below.
//! * [`hair`] and [`scene`]: the groom model, its file readers and preparation (guide strands,
//!   growth mesh, simulation); the scene a frame shows. CPU data, no Vulkan.
//! * [`render`]: one room per [`render::Technique`] behind [`render::Renderer`], the shadow
//!   maps, transparency and shading; [`metrics`]: image comparisons of its frames.
//! * [`bench`](mod@bench), [`viewer`], [`cli`]: the front ends, which use only the public API above.
//!
//! `gpu`, `render`, `metrics`, `viewer`, `bench` and `cli` need the default `renderer` feature
//! (Vulkan, the window, shaderc at build time); without it the crate is the CPU side alone
//! (`geometry`, `hair`, `scene`), which is what the fuzz targets build.
//!
//! # A groom to an image
//!
//! ```no_run
//! use vkhair::gpu::{Context, ContextOptions};
//! use vkhair::render::{render_offscreen, RenderSettings};
//!
//! # fn main() -> anyhow::Result<()> {
//! let scene = vkhair::scene::load_scene(Some("groom.hair".as_ref()), None)?;
//! let ctx = Context::new(&ContextOptions::default())?;
//! let frame = render_offscreen(&ctx, &scene, &RenderSettings::default())?;
//! frame.image.save("groom.png")?;
//! # Ok(())
//! # }
//! ```
//!
//! # vkhair's hair in your renderer
//!
//! The application keeps its instance, device, queue, images and command buffers; vkhair
//! records its passes into the application's command buffer and its images, depth tested
//! against what the application drew:
//!
//! ```no_run
//! use glam::Mat4;
//! use vkhair::gpu::{vk, Context, DeviceRequest, ExternalDevice, Image, ImageDesc};
//! use vkhair::render::{FrameState, RenderSettings, RenderTargets, Renderer};
//! use vkhair::scene::{light::OrbitLight, Scene};
//!
//! /// vkhair's part of the application, made once (fields drop in this order).
//! struct Hair {
//!     renderer: Renderer,
//!     targets: RenderTargets,
//!     ctx: Context,
//! }
//!
//! impl Hair {
//!     /// `device` was made with what `request` lists enabled; `color` and `depth` are the
//!     /// application's attachments, `settings.width`×`height`, one sample.
//!     fn new(
//!         device: ExternalDevice,
//!         request: &DeviceRequest,
//!         color: (vk::Image, ImageDesc),
//!         depth: (vk::Image, ImageDesc),
//!         scene: &Scene,
//!         settings: &RenderSettings,
//!     ) -> anyhow::Result<Hair> {
//!         // SAFETY: the handles are live and outlive `Hair`; the descriptions are the images'.
//!         let ctx = unsafe { Context::from_external(device, request)? };
//!         let color = unsafe { Image::from_raw(&ctx, color.0, color.1)? };
//!         let depth = unsafe { Image::from_raw(&ctx, depth.0, depth.1)? };
//!         let targets =
//!             RenderTargets::from_images(&ctx, color, None, depth, settings.transparency)?;
//!         let guides = settings.guides_for(scene)?;
//!         let renderer = Renderer::new(&ctx, targets.formats, scene, guides.as_ref(), settings)?;
//!         Ok(Hair { renderer, targets, ctx })
//!     }
//!
//!     /// Records the hair into the application's recording `cb`, after its own geometry
//!     /// (both images in their attachment layouts, and left so). The GPU must be done with
//!     /// the last frame recorded here; the application submits `cb`.
//!     fn record(&self, cb: vk::CommandBuffer, view: Mat4, proj: Mat4) -> anyhow::Result<()> {
//!         let size = (self.renderer.settings().width, self.renderer.settings().height);
//!         let light = OrbitLight::fixed(glam::Vec3::new(2.0, 3.0, 2.0));
//!         let state = FrameState::from_matrices(view, proj, light, 0.0, size);
//!         self.renderer.update(&state)?;
//!         let cmd = self.ctx.record(cb);
//!         self.renderer.render_frame(&cmd, &self.targets, &state);
//!         Ok(cmd.finish()?)
//!     }
//! }
//! ```
//!
//! `examples/embed_ash` is a whole application (its own instance, device, render passes and box),
//! and `docs/embedding.md` says what vkhair needs of the device, the images and the queue.
#![deny(unsafe_code)]
#![deny(missing_docs)]

/// `Display` as the command-line name that clap's `ValueEnum` derive gives each variant, so
/// a choice is written as it is typed.
#[cfg(feature = "renderer")]
macro_rules! display_as_value_name {
    ($t:ty) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                let value = clap::ValueEnum::to_possible_value(self);
                f.write_str(value.expect("no variant is skipped").get_name())
            }
        }
    };
}

#[cfg(feature = "renderer")]
pub mod bench;
#[cfg(feature = "renderer")]
pub mod cli;
pub mod geometry;
#[cfg(feature = "renderer")]
pub mod gpu;
pub mod hair;
#[cfg(feature = "renderer")]
pub mod metrics;
#[cfg(feature = "renderer")]
pub mod render;
pub mod scene;
#[cfg(feature = "renderer")]
pub mod viewer;
