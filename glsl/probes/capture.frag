#version 450
// Fragment stage of the capture pipeline: the image is not looked at.
layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(1.0);
}
