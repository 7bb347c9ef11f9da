#version 450
// One direction of a separable Gaussian blur of the VSM moments (exact texel taps).
layout(set = 0, binding = 0) uniform sampler2D source;
layout(push_constant) uniform Blur {
    ivec2 direction;  // (1, 0) or (0, 1)
    int radius;       // taps on each side; sigma = radius / 2
} blur;

layout(location = 0) out vec2 moments;

void main() {
    ivec2 size = textureSize(source, 0);
    ivec2 center = ivec2(gl_FragCoord.xy);
    float sigma = max(float(blur.radius) * 0.5, 0.5);
    vec2 sum = vec2(0.0);
    float weights = 0.0;
    for (int k = -blur.radius; k <= blur.radius; ++k) {
        float w = exp(-0.5 * float(k * k) / (sigma * sigma));
        sum += w * texelFetch(source, clamp(center + k * blur.direction, ivec2(0), size - 1), 0).xy;
        weights += w;
    }
    moments = sum / weights;
}
