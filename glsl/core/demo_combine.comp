#version 460
// Demo compute pass: reads every G-buffer target and depth, writes one RGBA16F image.

layout(local_size_x = 32, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D u_albedo;
layout(binding = 1) uniform sampler2D u_position;
layout(binding = 2) uniform usampler2D u_code;
layout(binding = 3) uniform sampler2D u_depth;
layout(binding = 4, rgba16f) uniform writeonly image2D u_out;

layout(push_constant) uniform Push {
    ivec2 size;
} pc;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, pc.size))) {
        return;
    }
    vec4 albedo = texelFetch(u_albedo, p, 0);
    vec4 position = texelFetch(u_position, p, 0);
    uint code = texelFetch(u_code, p, 0).r;
    float depth = texelFetch(u_depth, p, 0).r;
    vec4 result;
    result.r = albedo.r * position.x + 0.25 * (1.0 - depth);
    result.g = albedo.g * (1.0 - position.y);
    result.b = float((code >> 28u) & 0xFu) * 0.25 + float(code & 0xFFu) / 1024.0;
    result.a = depth;
    imageStore(u_out, p, result);
}
