#version 460
#include "fullscreen.glsl"

void main() {
    gl_Position = fullscreen_position(gl_VertexIndex);
}
