// Helpers shared by the post passes. The including shader declares the frame uniforms as
// `frame` (FrameUniforms, scene_types.glsl) before including this file.
// Rust twin: crates/post/src/twin/mod.rs.
#ifndef SUMI_POST_COMMON
#define SUMI_POST_COMMON
#include "scene_types.glsl"

// Distance along the view axis (positive in front of the camera) of a depth-buffer value,
// for perspective and orthographic projections: solves
// d = (P[2][2] z + P[3][2]) / (P[2][3] z + P[3][3]) for the view-space z.
float linear_depth(float d) {
    float z = (frame.proj[3][2] - d * frame.proj[3][3]) / (d * frame.proj[2][3] - frame.proj[2][2]);
    return -z;
}

// The world position of pixel `p` (integer coordinates) at depth-buffer value `d`.
vec3 world_position(ivec2 p, float d) {
    vec2 ndc = (vec2(p) + 0.5) * frame.viewport.zw * 2.0 - 1.0;
    vec4 w = frame.inv_view_proj * vec4(ndc, d, 1.0);
    return w.xyz / w.w;
}

// Pixels per world unit, across the view, at a point whose clip-space w is `clip_w`.
float pixels_per_unit(float clip_w) {
    return 0.5 * frame.viewport.y * abs(frame.proj[1][1]) / max(clip_w, 1e-6);
}

// A material's outline width in output pixels at depth-buffer value `d`: `w` >= 0 is in
// pixels at 1080p; `w` < 0 is -metres (MToon worldCoordinates), projected at the pixel.
float outline_pixels(float w, float d) {
    if (w >= 0.0) {
        return w * frame.params.z;
    }
    float clip_w = frame.proj[2][3] != 0.0 ? linear_depth(d) : 1.0;
    return -w * pixels_per_unit(clip_w);
}

#endif
