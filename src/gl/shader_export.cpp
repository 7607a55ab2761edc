// `glint shaders`: the gl backend's programs as files, for use in other programs.
#include <glint/gl.h>

#include <glint/error.h>

#include "gl/glsl_program.h"
#include "gl/scene_draw.h"
#include "io/atomic_file.h"

#include <system_error>

namespace glint {

std::vector<ShaderFile> exportShaders(const Scene& scene, GlslVersion version) {
  const gl::Dialect dialect = version == GlslVersion::Glsl330   ? gl::Dialect::Glsl330
                              : version == GlslVersion::Essl300 ? gl::Dialect::Essl300
                                                                : gl::Dialect::Essl100;
  // Alpha: the objects in drawOrder (uniforms.json lists them so, with each one's source object,
  // triangle order and blend state).
  const std::vector<DrawPart> parts = sceneHasAlpha(scene) ? drawOrder(scene, scene.camera.eyeFromWorld()) : std::vector<DrawPart>{};
  const Scene drawn = parts.empty() ? scene : sceneInDrawOrder(scene, scene.camera.eyeFromWorld());
  gl::requireForwardLightCount(scene, "glint shaders");
  const gl::SceneShaders shaders = gl::generateSceneShaders(drawn, dialect);
  std::vector<ShaderFile> files;
  for (const gl::ProgramText& p : shaders.programs) {
    files.push_back({p.name + ".vert", p.vertex});
    files.push_back({p.name + ".frag", p.fragment});
  }
  files.push_back({"uniforms.json", gl::uniformsJson(shaders, drawn, parts.empty() ? nullptr : &parts)});
  return files;
}

std::vector<std::filesystem::path> writeShaderFiles(const std::vector<ShaderFile>& files, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string(), "", "cannot create the directory: " + ec.message(), ErrorKind::Io);
  std::vector<std::filesystem::path> written;
  for (const ShaderFile& f : files) {
    const std::filesystem::path path = dir / f.name;
    writeFileAtomically(path, std::vector<unsigned char>(f.text.begin(), f.text.end()));
    written.push_back(path);
  }
  return written;
}

}  // namespace glint
