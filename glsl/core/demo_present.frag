#version 460
// Demo full-screen pass: swizzles the compute result into the 8-bit output.

layout(binding = 0) uniform sampler2D u_combined;
layout(location = 0) out vec4 o_color;

void main() {
    vec4 c = texelFetch(u_combined, ivec2(gl_FragCoord.xy), 0);
    o_color = vec4(c.b, c.r, c.g, 1.0 - c.a);
}
