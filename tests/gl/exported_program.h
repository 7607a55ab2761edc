// A user's program: renders what `glint shaders` wrote, with nothing from glint but the files.
// It compiles NAME.vert and NAME.frag, sets every uniform from uniforms.json, applies the GL state
// listed there, and draws the objects' meshes (the geometry is the user's own: here taken from
// the scene, as the user would from their model files). docs/glsl.md walks through the same steps.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include "gl/egl_context.h"

#include <filesystem>

namespace glint::gltest {

// Renders into an RGBA8 + depth24 framebuffer of the context `api` (current on return).
// `checkOffsets`: also compare every block member's std140 offset in uniforms.json with the
// GL's GL_UNIFORM_OFFSET (gtest failures on mismatch).
Image renderExported(const std::filesystem::path& dir, const Scene& scene, gl::Api api, bool checkOffsets);

}  // namespace glint::gltest
