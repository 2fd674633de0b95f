#version 460
// Deferred toon lighting, compute variant (kept to measure against the full-screen one).
#include "toon_lighting_bindings.glsl"
#include "toon_deferred.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(binding = 12, rgba16f) uniform writeonly image2D o_color;

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.viewport.x) || px.y >= int(frame.viewport.y)) {
        return;
    }
    imageStore(o_color, px, light_pixel(px, frame.viewport.xy, 0u));
}
