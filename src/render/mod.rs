//! The renderer: the frame ([`Renderer::render_frame`]) and its passes, built from safe `gpu`
//! types.
//!
//! Each technique has a folder of its own (`brute`, `guides`, `tess`, `generated` for `lines`
//! and `ribbons`, `raster`) that implements `hair_technique::HairTechnique`, mirrored by a
//! folder of shaders under `glsl/`; `technique.rs` lists them. Around them: the head, the
//! light's passes (`shadows`), shading once per pixel (`pixel_shading`), order-independent
//! transparency (`transparency`), the guide simulation (`simulation`) and the overlay. `shading` holds the shading models' CPU
//! references and `probes` the read-backs the tests check against them.

mod brute;
mod camera_ribbons;
#[doc(hidden)]
pub mod compute_strands;
mod error;
mod formats;
mod frame;
mod guides;
mod hair_data;
mod hair_technique;
mod head;
mod map_scope;
mod offscreen;
pub(crate) mod overlay;
mod pixel_shading;
#[doc(hidden)]
pub mod probes;
mod raster;
mod renderer;
mod settings;
pub mod shading;
mod shadows;
pub mod simulation;
pub mod strands;
mod targets;
mod technique;
#[doc(hidden)]
pub mod tess;
pub mod transparency;

pub use error::{RenderError, Result};
pub use formats::{TargetFormats, Transparency, BACKGROUND};
pub use frame::{FrameState, FrameUniforms, Mark, ViewMatrices};
pub use hair_data::{GuidePoints, HairUniforms};
pub use offscreen::{default_frame_state, render_offscreen, OffscreenFrame};
pub use renderer::Renderer;
pub use settings::{RenderSettings, ShadingRate, ShadingSpec};
pub use shading::{HairShadingParams, ShadingModel};
pub use shadows::maps::{ShadowMaps, ShadowMode, ShadowSettings};
pub use strands::{Interpolation, LodParams, RibbonParams, StrandSettings};
pub use targets::{OitTargets, RenderTargets};
pub use technique::Technique;
