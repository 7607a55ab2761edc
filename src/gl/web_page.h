// The page `glint export-web` writes: HTML and the WebGL 2 program that reads the scene's data
// (@DATA@: uniforms.json and the page's own part, see docs/glsl.md) and geometry (@BUFFER@, base64).
#pragma once

namespace glint::gl {

extern const char* const kWebPageTemplate;

}  // namespace glint::gl
