// How a patch covers its owner's curve, mirrored by `render::tess_layout::PatchShape`: the
// patch starting at guide segment `first` spans `patch_span(first)` guide segments
// (Hair::counts.w, or what is left of the curve) and is tessellated into
// `patch_segments(first)` isoline segments (Hair::counts.y for a full patch, proportionally
// fewer, rounded half up, for a shorter last one). Needs hair.glsl.
#ifndef PATCH_SPAN_GLSL
#define PATCH_SPAN_GLSL

uint patch_span(uint first) {
    return min(hair.counts.w, hair.counts.x - 1u - first);
}

uint patch_segments(uint first) {
    uint span = patch_span(first);
    uint full = hair.counts.w;
    return span == full ? hair.counts.y : max((2u * hair.counts.y * span + full) / (2u * full), 1u);
}

#endif
