#version 460
// Demo G-buffer: three colour targets of different formats, plus depth.

layout(location = 0) flat in uint v_quad;
layout(location = 0) out vec4 o_albedo;   // R8G8B8A8_UNORM
layout(location = 1) out vec4 o_position; // R16G16B16A16_SFLOAT
layout(location = 2) out uint o_code;     // R32_UINT

layout(push_constant) uniform Push {
    vec2 size;
} pc;

const vec4 COLORS[2] = vec4[2](vec4(0.8, 0.2, 0.4, 1.0), vec4(0.1, 0.6, 0.9, 1.0));

void main() {
    uvec2 pixel = uvec2(gl_FragCoord.xy);
    o_albedo = COLORS[v_quad];
    o_position = vec4(gl_FragCoord.xy / pc.size, float(v_quad), 1.0);
    o_code = pixel.x | (pixel.y << 14) | ((v_quad + 1u) << 28);
}
