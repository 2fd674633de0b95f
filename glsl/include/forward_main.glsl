// The forward fragment stage (forward.frag, forward_normal.frag): a transparent (BLEND)
// surface, a hull outline, or an opaque surface of a frame lit forward, lit at once with the
// lighting pass's functions (toon_shade.glsl) and written as premultiplied colour. Rust twin:
// crates/toon/src/twin/forward.rs. With FORWARD_NORMAL_TARGET defined it also writes the
// G-buffer's normal target at location 1.
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "toon_types.glsl"

layout(constant_id = 0) const bool ALPHA_TEST = false;
// The hull outline of the material instead of its surface.
layout(constant_id = 1) const bool OUTLINE = false;

layout(push_constant) uniform Draw {
    uint instance;
    uint material;
} draw;

layout(binding = 0, std140) uniform Frame {
    FrameUniforms frame;
};

layout(binding = 2, std430) readonly buffer Materials {
    MaterialParams materials[];
};

layout(binding = 13) uniform sampler2D u_ramp;
layout(binding = 14) uniform sampler2D u_shadow;
layout(binding = 15, std140) uniform Params {
    LightingParams params;
};
layout(binding = 16, std140) uniform Lights {
    LightData lights[MAX_LIGHTS];
};

#include "material_surface.glsl"
#include "toon_shade.glsl"

layout(location = 0) out vec4 o_color;
#ifdef FORWARD_NORMAL_TARGET
// The G-buffer's normal target (octahedral normal, shading model, flags) as the base pass
// encodes it, for a frame lit forward that reads back the normal AOV.
layout(location = 1) out vec4 o_normal;
#endif

void main() {
    GBuffer g;
    float alpha;
    // The outline draws the hull's back faces; its normal already points outwards.
    material_surface(OUTLINE || gl_FrontFacing, ALPHA_TEST, g, alpha);
    uint mi = draw.material;
    vec4 ndc = vec4(gl_FragCoord.xy * frame.viewport.zw * 2.0 - 1.0, gl_FragCoord.z, 1.0);
    vec4 world = frame.inv_view_proj * ndc;
    vec3 p = world.xyz / world.w;
    vec3 v = normalize(frame.camera_position.xyz - p);
    vec3 lit = shade_pixel(g, g.shading_model, mi, p, v, OUTLINE);
    if (OUTLINE) {
        vec4 hull = materials[mi].hull;
        lit = materials[mi].hull_color.rgb * mix(vec3(1.0), lit, hull.z);
    }
    // Opaque and alpha-tested materials' outlines are opaque; BLEND keeps its alpha, and
    // (as UniVRM) a fragment under 1/1024 is dropped, so it writes no depth either.
    bool blend = (MATERIAL_IDS_W & 255u) == 2u;
    if (blend && alpha < 1.0 / 1024.0) {
        discard;
    }
    float a = blend ? clamp(alpha, 0.0, 1.0) : 1.0;
    o_color = vec4(lit * a, a);
#ifdef FORWARD_NORMAL_TARGET
    vec4 t0, t1, t2, t3, t4, t5;
    encode_gbuffer(g, t0, t1, t2, t3, t4, t5);
    o_normal = t1;
#endif
}
