#version 460
// Hull outline vertex stage: the mesh extruded along its normal, as MToon's outline pass
// does (UniVRM vrmc_materials_mtoon_geometry_vertex.hlsl). worldCoordinates: the width in
// metres along the unit world normal. screenCoordinates: a clip-space offset along the
// projected normal that is `width` of the image height on screen (up to the distance where
// the frustum is 2 m tall; farther away it thins with distance, as in UniVRM), faded where
// the normal faces the camera. Both scale by the outline-width texture (G). The outline is
// pushed back a little in depth so it never covers its own surface. Rust twin:
// crates/toon/src/twin/forward.rs (hull_clip_position).
#include "scene_vertex.glsl"

layout(binding = 2, std430) readonly buffer Materials {
    MaterialParams materials[];
};

#define SUMI_NO_DERIVATIVES
#include "material_sampling.glsl"

// The metallic-roughness slot, which holds an MToon material's outline-width texture.
layout(binding = 4) uniform sampler2D t_metallic_roughness;

layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec4 v_tangent;
layout(location = 2) out vec2 v_uv0;
layout(location = 3) out vec2 v_uv1;
layout(location = 4) out vec4 v_color;

// Depth added to the outline, in NDC units (UniVRM: polygon offset 1, 1; three-vrm 1e-6 w).
const float OUTLINE_DEPTH_BIAS = 1e-6;

void main() {
    InstanceData inst = instances[draw.instance];
    uint mi = draw.material;
    uvec4 ids = materials[mi].ids;
    vec4 hull = materials[mi].hull;
    vec3 n = normalize(mat3(inst.normal) * a_normal);
    float width = hull.y;
    if (hull.w > 0.5) {
        vec2 uv = material_uv(mi, ids, SLOT_MTOON_OUTLINE_WIDTH_MULTIPLY, a_uv0, a_uv1);
        width *= textureLod(t_metallic_roughness, uv, 0.0).g;
    }
    vec4 world = inst.world * vec4(a_position, 1.0);
    vec4 clip;
    if (hull.x > 0.5 && hull.x < 1.5) {
        clip = frame.view_proj * vec4(world.xyz + n * width, 1.0);
    } else {
        clip = frame.view_proj * world;
        vec3 nv = normalize(mat3(frame.view) * n);
        vec2 nc = (mat3(frame.proj) * nv).xy;
        float len = length(nc);
        vec2 dir = len > 1e-12 ? nc / len : vec2(0.0);
        float focal = abs(frame.proj[1][1]);
        vec2 offset = dir * 2.0 * width * min(clip.w, focal);
        offset.x *= frame.viewport.y * frame.viewport.z;
        offset *= clamp(1.0 - nv.z * nv.z, 0.0, 1.0);
        clip.xy += offset;
    }
    clip.z += OUTLINE_DEPTH_BIAS * clip.w;
    gl_Position = clip;
    v_normal = n;
    v_tangent = vec4(mat3(inst.world) * a_tangent.xyz, a_tangent.w);
    v_uv0 = a_uv0;
    v_uv1 = a_uv1;
    v_color = a_color;
}
