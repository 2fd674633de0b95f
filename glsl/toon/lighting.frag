#version 460
// Deferred toon lighting, full-screen variant: G-buffer -> HDR scene colour, one draw per
// shading-model class selected by the stencil, background rejected by the depth test.
#include "toon_lighting_bindings.glsl"
#include "toon_deferred.glsl"

// 0: branch on the pixel's model; 1 body, 2 face, 3 hair, 4 non-toon (the stencil test of
// the pipeline admits only pixels of that class, so each variant is branch-free).
layout(constant_id = 0) const uint MODEL_CLASS = 0u;

layout(location = 0) out vec4 o_color;

void main() {
    o_color = light_pixel(ivec2(gl_FragCoord.xy), frame.viewport.xy, MODEL_CLASS);
}
