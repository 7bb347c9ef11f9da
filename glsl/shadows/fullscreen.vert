#version 450
// A triangle covering the viewport. No outputs: its fragment shaders address texels by
// gl_FragCoord (an output they did not read would be a validation warning on devices without
// maintenance4).

void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
