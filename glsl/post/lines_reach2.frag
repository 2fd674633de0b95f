#version 460
#extension GL_EXT_control_flow_attributes : require
// The line pass for a search reach of 2 pixels, loops unrolled; see lines.glsl.
#define LINE_REACH 2
#include "lines.glsl"
