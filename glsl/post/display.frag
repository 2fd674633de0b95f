#version 460
// Display (output transform) pass: scene-linear HDR -> display-referred sRGB in an RGBA8
// UNORM image (the values are sRGB-encoded by this shader): exposure, tone-mapping curve,
// sRGB transfer function. Alpha is clamped to 0..1. See docs/post.md; Rust twin:
// crates/post/src/output.rs.
#include "post_types.glsl"
#include "post_tonemap.glsl"

// The tone-mapping curve (TONEMAP_*): one pipeline per curve.
layout(constant_id = 0) const uint TONEMAP = TONEMAP_NONE;

layout(binding = 0) uniform sampler2D u_input;
layout(push_constant) uniform Push {
    DisplayConstants pc;
};

layout(location = 0) out vec4 o_color;

void main() {
    vec4 hdr = texelFetch(u_input, ivec2(gl_FragCoord.xy), 0);
    vec3 linear = tonemap(max(hdr.rgb, vec3(0.0)) * pc.params.x, TONEMAP);
    float alpha = clamp(hdr.a, 0.0, 1.0);
    if (pc.mode.y != 0u) {
        // Composite over the background colour (the HDR colour is premultiplied).
        linear += (1.0 - alpha) * pc.params.yzw;
        alpha = 1.0;
    }
    o_color = vec4(srgb_encode(clamp(linear, 0.0, 1.0)), alpha);
}
