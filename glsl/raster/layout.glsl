// The raster technique's push constants (render::raster_words::RasterLayout), shared by the
// rasterizer (raster/rasterize.glsl) and the per-pixel shading (raster/shade.comp). Include it before
// compute_strands/vertex_reads.glsl, which reads strand_layout.vertices_per_strand.
#ifndef RASTER_LAYOUT_GLSL
#define RASTER_LAYOUT_GLSL
#define STRAND_LAYOUT_DECLARED

layout(push_constant) uniform RasterLayout {
    uint strand_count;
    uint vertices_per_strand;
    uint strand_step;
    uint vertex_step;
    // Main pass: the low bits of a word's low half that hold the position along the segment
    // (the rest hold the segment's first vertex; render::raster_words::param_bits).
    uint param_bits;
} strand_layout;

#endif
