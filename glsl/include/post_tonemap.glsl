// Display curves and the sRGB transfer function. Rust twin: crates/post/src/output.rs.
#ifndef SUMI_POST_TONEMAP
#define SUMI_POST_TONEMAP
#include "post_types.glsl"

// Stephen Hill's fit of the ACES RRT + sRGB ODT (linear sRGB in, linear sRGB out).
// GLSL matrices are column-major: these are the transposes of the published rows.
const mat3 ACES_INPUT = mat3(
    0.59719, 0.07600, 0.02840,
    0.35458, 0.90834, 0.13383,
    0.04823, 0.01566, 0.83777);
const mat3 ACES_OUTPUT = mat3(
    1.60475, -0.10208, -0.00327,
    -0.53108, 1.10813, -0.07276,
    -0.07367, -0.00605, 1.07602);

vec3 aces_fitted(vec3 c) {
    vec3 v = ACES_INPUT * c;
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.432951) + 0.238081;
    return ACES_OUTPUT * (a / b);
}

// AgX (Troy Sobotka's "base" look) in the minimal form: inset matrix, log2 encoding over
// [-12.47393, 4.026069] EV, the 6th-order polynomial fit of the sigmoid, outset matrix and
// the 2.2 power back to linear.
const mat3 AGX_INSET = mat3(
    0.842479062253094, 0.0423282422610123, 0.0423756549057051,
    0.0784335999999992, 0.878468636469772, 0.0784336,
    0.0792237451477643, 0.0791661274605434, 0.879142973793104);
const mat3 AGX_OUTSET = mat3(
    1.19687900512017, -0.0528968517574562, -0.0529716355144438,
    -0.0980208811401368, 1.15190312990417, -0.0980434501171241,
    -0.0990297440797205, -0.0989611768448433, 1.15107367264116);
const float AGX_MIN_EV = -12.47393;
const float AGX_MAX_EV = 4.026069;

vec3 agx_contrast(vec3 x) {
    vec3 x2 = x * x;
    vec3 x4 = x2 * x2;
    return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2
        + 0.1191 * x - 0.00232;
}

vec3 agx(vec3 c) {
    vec3 v = AGX_INSET * c;
    v = clamp(log2(max(v, vec3(1e-10))), AGX_MIN_EV, AGX_MAX_EV);
    v = (v - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
    v = agx_contrast(v);
    v = AGX_OUTSET * v;
    return pow(max(v, vec3(0.0)), vec3(2.2));
}

vec3 tonemap(vec3 c, uint mode) {
    if (mode == TONEMAP_ACES_FITTED) {
        return aces_fitted(c);
    }
    if (mode == TONEMAP_AGX) {
        return agx(c);
    }
    return c;
}

// The sRGB transfer function (IEC 61966-2-1) of a 0..1 linear value.
vec3 srgb_encode(vec3 c) {
    vec3 lo = c * 12.92;
    vec3 hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(hi, lo, lessThanEqual(c, vec3(0.0031308)));
}

#endif
