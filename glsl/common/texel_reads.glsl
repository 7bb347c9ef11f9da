// Reads of a buffer bound twice, as a storage buffer and as a uniform texel view of it
// (render::hair_data, render::generate_pass, render::sim_pass). On a CPU driver (lavapipe) a storage-buffer load
// with a different address per lane is a scalar load per lane and per component, a texel fetch
// one load per lane or a gather. `enabled` is a specialization constant, true where every view
// covers its buffer (a device's maxTexelBufferElements may be as small as 65,536); false, its
// default, reads the storage buffer, so a pipeline not given the constant is only slower.
#ifndef TEXEL_READS_GLSL
#define TEXEL_READS_GLSL

// `type name(uint i)`: element i of `buffer`, or texel i of `texels` swizzled to `type`.
#define TEXEL_READ(type, name, enabled, texels, buffer, swizzle) \
    type name(uint i) {                                          \
        if (enabled) {                                           \
            return texelFetch(texels, int(i)).swizzle;           \
        }                                                        \
        return buffer[i];                                        \
    }

#endif
