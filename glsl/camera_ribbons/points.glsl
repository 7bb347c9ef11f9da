// The strand points the ribbon geometry shader (camera_ribbons/expand.geom) expands, as the tessellation
// evaluation shader (tess) and the guides' vertex shader write them. Kept to gl_Position and two
// slots because llvmpipe's geometry front end copies every output slot of every point it passes
// on (as camera_ribbons/expand_depth.geom writes no fragment data for the same reason).
//
// gl_Position: xyz the world position (scene units), w the fiber diameter (scene units). It is
// not a clip position: the geometry shader makes the ribbon's clip positions itself.
#ifdef RIBBON_POINTS_IN
#define RIBBON_POINTS_QUALIFIER in
#define RIBBON_POINTS_ARRAY []
#else
#define RIBBON_POINTS_QUALIFIER out
#define RIBBON_POINTS_ARRAY
#endif
// rgb: the strand's color (linear), a: s, 0 at the root and 1 at the full guide length.
layout(location = 0) RIBBON_POINTS_QUALIFIER vec4 ribbon_point RIBBON_POINTS_ARRAY;
// x: the strand's seed, y: the bits of `keep`, the s where the strand ends (length jitter).
layout(location = 1) flat RIBBON_POINTS_QUALIFIER uvec2 ribbon_strand RIBBON_POINTS_ARRAY;
