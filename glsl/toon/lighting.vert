#version 460
// The lighting pass's full-screen triangle at the far plane: with depth test GREATER against
// the scene depth it covers drawn pixels only, and the background never runs the shader.
#include "fullscreen.glsl"

void main() {
    gl_Position = vec4(fullscreen_position(gl_VertexIndex).xy, 1.0, 1.0);
}
