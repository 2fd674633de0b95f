#version 460
#extension GL_EXT_control_flow_attributes : require
// The line pass for a search reach of 3 pixels, loops unrolled; see lines.glsl.
#define LINE_REACH 3
#include "lines.glsl"
