#version 450
// One vertex per tessellation patch: its global patch id, from gl_VertexIndex (draws are split
// with a first vertex, and gl_PrimitiveID restarts with every draw). The control and
// evaluation shaders read the patch's guide control points from the hair set themselves, so a
// patch can span a whole curve (render::tess_layout::PatchShape).
layout(location = 0) flat out uint patch_id;

void main() {
    patch_id = uint(gl_VertexIndex);
}
