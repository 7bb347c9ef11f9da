//! Camera-facing ribbons (thesis chapter 5): the geometry shader that expands each strand
//! segment into a quad facing the camera, at least a pixel wide (`glsl/camera_ribbons/`), and
//! the fragment shader of every ribbon. The guides and the tessellated strands are expanded by
//! it; the `ribbons` technique expands its own in the vertex shader and shades them here too.

use crate::gpu::shaders;
use crate::render::formats::TargetFormats;

/// The ribbons' shaded fragment shader.
pub(crate) const SHADE: &[u32] = shaders::CAMERA_RIBBONS_SHADE_FRAG;

/// [`SHADE`]'s variants for the WBOIT targets, the k-buffer and the deep opacity layers (the
/// order `targets::hair_pipeline` takes).
pub(crate) const VARIANTS: [&[u32]; 3] = [
    shaders::CAMERA_RIBBONS_SHADE_WBOIT_FRAG,
    shaders::CAMERA_RIBBONS_SHADE_KBUFFER_FRAG,
    shaders::CAMERA_RIBBONS_OPACITY_FRAG,
];

/// The expanding geometry shader for this output: without fragment data when depth-only
/// (llvmpipe copies every output slot of every vertex).
pub(crate) fn expand(formats: &TargetFormats) -> &'static [u32] {
    match formats.is_depth_only() {
        true => shaders::CAMERA_RIBBONS_EXPAND_DEPTH_GEOM,
        false => shaders::CAMERA_RIBBONS_EXPAND_GEOM,
    }
}
