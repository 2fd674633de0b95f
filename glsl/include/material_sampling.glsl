// Reading a material's textures through its slot bits and KHR_texture_transform rows. The
// including shader declares `materials[]` (the material table); fields are read one by one
// (never the whole row) because each load is a gather on CPU rasterisers.
// Slots: crates/gbuffer/src/gpu_types.rs (TEXTURE_SLOTS).
#ifndef SUMI_MATERIAL_SAMPLING
#define SUMI_MATERIAL_SAMPLING
#include "scene_types.glsl"

bool material_has(uvec4 ids, uint slot) {
    return ((ids.y >> slot) & 1u) != 0u;
}

// The texture-space coordinate of `slot`: its UV set, then its transform (skipped when the
// material's identity bit for the slot says so).
vec2 material_uv(uint material, uvec4 ids, uint slot, vec2 uv0, vec2 uv1) {
    vec2 uv = ((ids.z >> slot) & 1u) != 0u ? uv1 : uv0;
    if (((ids.w >> (8u + slot)) & 1u) == 0u) {
        return uv;
    }
    vec3 h = vec3(uv, 1.0);
    return vec2(dot(materials[material].uv_transform[slot * 2u].xyz, h),
                dot(materials[material].uv_transform[slot * 2u + 1u].xyz, h));
}

#ifndef SUMI_NO_DERIVATIVES // defined by vertex shaders, which have no dFdx
// Screen-space UV gradients of both sets, taken once in uniform control flow: texture reads
// that may follow a masking branch or a discard use them (textureGrad), because implicit
// derivatives in non-uniform control flow are undefined and give wrong mip levels along
// triangle edges on CPU rasterisers (material_surface.glsl: alpha-tested variants, and the
// shaders whose material row is not specialised).
struct UvGradients {
    vec2 dx0;
    vec2 dy0;
    vec2 dx1;
    vec2 dy1;
};

UvGradients uv_gradients(vec2 uv0, vec2 uv1) {
    return UvGradients(dFdx(uv0), dFdy(uv0), dFdx(uv1), dFdy(uv1));
}

// The gradients of `slot`'s texture coordinate: its set's, through the transform's linear part.
void material_gradients(uint material, uvec4 ids, uint slot, UvGradients g, out vec2 dx, out vec2 dy) {
    bool set1 = ((ids.z >> slot) & 1u) != 0u;
    dx = set1 ? g.dx1 : g.dx0;
    dy = set1 ? g.dy1 : g.dy0;
    if (((ids.w >> (8u + slot)) & 1u) != 0u) {
        vec2 r0 = materials[material].uv_transform[slot * 2u].xy;
        vec2 r1 = materials[material].uv_transform[slot * 2u + 1u].xy;
        dx = vec2(dot(r0, dx), dot(r1, dx));
        dy = vec2(dot(r0, dy), dot(r1, dy));
    }
}

// Samples `slot` of material `material` at its coordinate with implicit derivatives. Only
// where no lane of the quad can have been masked off before the call (no branch that depends
// on the fragment, no discard): a CPU rasteriser leaves a masked lane's coordinate stale, and
// the derivative across the quad is wrong then. Cheaper than `material_sample` on llvmpipe,
// which selects the mip level once per quad for implicit derivatives.
vec4 material_sample_implicit(sampler2D tex, uint material, uvec4 ids, uint slot, vec2 uv0, vec2 uv1) {
    return texture(tex, material_uv(material, ids, slot, uv0, uv1));
}

// Samples `slot` of material `material` at its coordinate with explicit gradients.
vec4 material_sample(sampler2D tex, uint material, uvec4 ids, uint slot, vec2 uv0, vec2 uv1, UvGradients g) {
    vec2 dx, dy;
    material_gradients(material, ids, slot, g, dx, dy);
    return textureGrad(tex, material_uv(material, ids, slot, uv0, uv1), dx, dy);
}
#endif

#endif
