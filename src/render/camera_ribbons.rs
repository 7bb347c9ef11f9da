//! Camera-facing ribbons (thesis chapter 5): the geometry shader that expands each strand
//! segment into a quad facing the camera, at least a pixel wide (`glsl/camera_ribbons/`), and
//! the fragment shader of every ribbon. The guides and the tessellated strands are expanded by
//! it; the `ribbons` technique expands its own in the vertex shader and shades them here too.

use crate::gpu::shaders;
use crate::render::formats::{HairFragments, OutputKind, TargetFormats};

/// The fragment shaders of the ribbons [`expand`] makes: shaded, into the OIT targets, per-pixel
/// shading's fibers (from the fiber-only geometry shader) and the deep opacity layers.
pub(crate) const FRAGMENTS: HairFragments = HairFragments {
    shaded: shaders::CAMERA_RIBBONS_SHADE_FRAG,
    wboit: shaders::CAMERA_RIBBONS_SHADE_WBOIT_FRAG,
    kbuffer: shaders::CAMERA_RIBBONS_SHADE_KBUFFER_FRAG,
    fiber: shaders::CAMERA_RIBBONS_FIBER_FRAG,
    opacity: shaders::CAMERA_RIBBONS_OPACITY_FRAG,
};

/// [`FRAGMENTS`] for vertex stages that write the expanding geometry shader's whole interface
/// themselves (the compute-generated strands' vertex shaders), which its fiber variant reads.
pub(crate) const FULL_INTERFACE_FRAGMENTS: HairFragments = HairFragments {
    fiber: shaders::CAMERA_RIBBONS_SHADE_FIBER_FRAG,
    ..FRAGMENTS
};

/// The expanding geometry shader for this output: without fragment data when depth-only, with
/// the fiber's alone for per-pixel shading (llvmpipe copies every output slot of every vertex).
pub(crate) fn expand(formats: &TargetFormats) -> &'static [u32] {
    match formats.kind {
        OutputKind::DepthOnly => shaders::CAMERA_RIBBONS_EXPAND_DEPTH_GEOM,
        OutputKind::Fiber => shaders::CAMERA_RIBBONS_EXPAND_FIBER_GEOM,
        _ => shaders::CAMERA_RIBBONS_EXPAND_GEOM,
    }
}
