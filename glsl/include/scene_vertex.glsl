// Vertex inputs, frame uniforms and the instance table shared by the scene's vertex shaders.
// Vertex layout: crates/gbuffer/src/scene/geometry.rs (Vertex, 72 bytes).
#ifndef SUMI_SCENE_VERTEX
#define SUMI_SCENE_VERTEX
#include "scene_types.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_uv1;
layout(location = 5) in vec4 a_color;

layout(binding = 0, std140) uniform Frame {
    FrameUniforms frame;
};

layout(binding = 1, std430) readonly buffer Instances {
    InstanceData instances[];
};

layout(push_constant) uniform Draw {
    uint instance;
    uint material;
} draw;

// The same clip position in every pass that draws the scene, bit for bit (the base pass
// tests against the depth prepass's values): one expression, `precise` so no compiler fuses
// it differently in one shader than in another. (Mesa warns on `invariant gl_Position`.)
vec4 scene_clip_position(mat4 world) {
    precise vec4 clip = frame.view_proj * (world * vec4(a_position, 1.0));
    return clip;
}

#endif
