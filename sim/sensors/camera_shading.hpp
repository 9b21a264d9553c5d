#pragma once
// The GL programs the camera's passes draw with (CameraRenderer, Shading::kProgram), in place of
// the fixed-function pipeline that MuJoCo 2.2 sets up (it binds no program of its own; its
// lights, materials, colours and textures reach a program through GLSL's compatibility state).
// Every triangle of the render model lies on one surface, so its three vertices carry the same
// texel: the vertex shader fetches it, and nothing is left for a CPU renderer to set up per
// triangle or sample per pixel but a colour (camera_bench's payload second: 11 % less CPU than the
// fixed pipeline; 25 % less with the Truth in the same pass). The geoms without a texture of their
// own, the agents, take the white kPlainTexture (the only texture 1 texel wide); the camera draws
// no other geom without a texture.
// - The colour: the fixed pipeline's lighting, as MuJoCo configures it (a local viewer, one
//   colour, the colour tracking ambient and diffuse, one-sided), per vertex and clamped as there,
//   times the texel: interpolated over the triangle, that is the fixed pipeline's interpolated
//   colour times the texel it samples at each pixel. The lights are unrolled (MuJoCo's GL lights
//   0.., `directional` saying which are; the others positional, spotlights where their cutoff is
//   under 180 deg), each read at a constant index (a dynamic one costs llvmpipe a gather per lane).
// - With `ids`, the same pass writes the Truth into the framebuffer's second colour buffer, flat:
//   the surface's texel of the Truth texture (on texture unit 1; its layout is the colour
//   texture's), or the agents' flat colour. One pass makes a frame and its Truth.

#include <array>
#include <vector>

namespace sylva::sim {

// Compiles and links the program for MuJoCo's GL lights 0.. (`directional`: which are; the others
// positional), writing the surface ids too with `ids`, the agents' as `agent_id`; its samplers
// are texture units 0 (the geom's texture) and 1 (the Truth texture). Needs a current GL context;
// throws std::runtime_error with the GL's log when it cannot compile or link.
unsigned CompileCameraProgram(bool ids, const std::vector<bool>& directional,
                              const std::array<float, 4>& agent_id);

}  // namespace sylva::sim
