#version 460
// Deferred toon lighting, full-screen variant: G-buffer -> HDR scene colour.
#include "toon_lighting_bindings.glsl"
#include "toon_shade.glsl"

layout(location = 0) out vec4 o_color;

void main() {
    o_color = light_pixel(ivec2(gl_FragCoord.xy), frame.viewport.xy);
}
