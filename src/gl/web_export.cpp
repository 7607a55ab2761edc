// `glint export-web`: the scene as one self-contained web page drawn with WebGL 2 by the gl
// backend's own GLSL ES 3.00 programs and uniform values (uniforms.json, verbatim), with the
// geometry base64-inlined, so that the page needs no server and no second file.
#include <glint/gl.h>

#include <glint/error.h>

#include "gl/glsl_program.h"
#include "gl/scene_draw.h"
#include "gl/web_page.h"
#include "io/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <system_error>

namespace glint {

namespace {

// RFC 4648 base64 with padding.
std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    const unsigned v = unsigned(bytes[i]) << 16 | (n > 1 ? unsigned(bytes[i + 1]) << 8 : 0u) | (n > 2 ? unsigned(bytes[i + 2]) : 0u);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += n > 1 ? kAlphabet[v >> 6 & 63] : '=';
    out += n > 2 ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// Appends an array's bytes (little-endian floats and uint32, as WebGL reads them on every
// platform glint builds on) and returns its byte offset; sections stay 4-byte aligned.
template <class T>
long append(std::vector<unsigned char>& buffer, const std::vector<T>& data) {
  const long at = long(buffer.size());
  const std::size_t bytes = data.size() * sizeof(T);
  buffer.resize(buffer.size() + (bytes + 3) / 4 * 4, 0);
  if (bytes) std::memcpy(&buffer[std::size_t(at)], data.data(), bytes);
  return at;
}

std::vector<double> columnMajor(const glm::mat4& m) {
  std::vector<double> v;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v.push_back(double(m[c][r]));
  return v;
}

// Inside <script> the text "</script" would end the element and "<!--" change how it is read;
// '<' occurs in the JSON only inside strings, where "\u003c" is the same character.
std::string scriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string replaceOnce(std::string text, const std::string& key, const std::string& value) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) throw Error("", "", "internal: web page template lacks " + key, ErrorKind::Io);
  return text.replace(at, key.size(), value);
}

}  // namespace

std::string exportWebPage(const Scene& input) {
  using json = nlohmann::ordered_json;
  // Alpha: the objects in the first frame's drawOrder (the page does not sort again as it orbits).
  const std::vector<DrawPart> parts = sceneHasAlpha(input) ? drawOrder(input, input.camera.eyeFromWorld()) : std::vector<DrawPart>{};
  const Scene scene = parts.empty() ? input : sceneInDrawOrder(input, input.camera.eyeFromWorld());
  gl::requireForwardLightCount(scene, "export-web");
  const gl::SceneShaders shaders = gl::generateSceneShaders(scene, gl::Dialect::Essl300);
  const View view = sceneView(scene);

  json page;
  json programs = json::array();
  for (const gl::ProgramText& p : shaders.programs)
    programs.push_back({{"name", p.name}, {"vertex", p.vertex}, {"fragment", p.fragment}});
  page["shaders"] = programs;

  // Meshes once each (objects may share one), in the layouts their objects' programs read.
  std::vector<unsigned char> buffer;
  std::map<const Mesh*, std::size_t> meshIndex;
  std::map<const TextureImage*, std::size_t> textureIndex;
  json meshes = json::array(), objectMesh = json::array(), textures = json::array(), objectRuns = json::array();
  // Each texture image once, every level (RGBA8 bytes, row 0 at t = 0, as glTexImage2D takes them).
  auto texture = [&](const TextureImage& image) {
    auto found = textureIndex.find(&image);
    if (found != textureIndex.end()) return found->second;
    json levels = json::array();
    for (const TextureLevel& l : image.levels) levels.push_back({{"width", l.width}, {"height", l.height}, {"offset", append(buffer, l.rgba)}});
    textures.push_back({{"name", image.name}, {"levels", levels}});
    return textureIndex.emplace(&image, textures.size() - 1).first->second;
  };
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const gl::ObjectUniforms& u = shaders.objects[i];
    const Mesh* mesh = o.mesh.get();
    if (!mesh || mesh->indices.size() < 3) {  // as the gl backend: nothing to draw
      objectMesh.push_back(-1);
      objectRuns.push_back(json::array());
      continue;
    }
    const bool lit = shaders.programs[u.program].lit;
    if (lit && mesh->normals.size() != mesh->positions.size())
      throw Error("", "", "object '" + o.name + "': its mesh has " + std::to_string(mesh->normals.size()) + " normals for " +
                              std::to_string(mesh->positions.size()) + " positions");
    auto found = meshIndex.find(mesh);
    if (found == meshIndex.end()) {
      json m;
      m["vertices"] = mesh->positions.size();
      m["count"] = mesh->indices.size() / 3 * 3;
      m["positions"] = append(buffer, mesh->positions);
      m["normals"] = mesh->normals.size() == mesh->positions.size() ? append(buffer, mesh->normals) : -1;
      if (mesh->vertexMaterial.size() == mesh->positions.size()) {
        const std::vector<float> index(mesh->vertexMaterial.begin(), mesh->vertexMaterial.end());
        m["materialIndex"] = append(buffer, index);
      } else {
        m["materialIndex"] = -1;
      }
      m["colors"] = mesh->colors.size() == mesh->positions.size() ? append(buffer, mesh->colors) : -1;
      m["texcoords"] = mesh->texcoords.size() == mesh->positions.size() ? append(buffer, mesh->texcoords) : -1;
      m["tangents"] = mesh->hasTangents() ? append(buffer, mesh->tangents) : -1;
      m["indices"] = append(buffer, mesh->indices);
      found = meshIndex.emplace(mesh, meshes.size()).first;
      meshes.push_back(m);
    }
    objectMesh.push_back(found->second);
    // Textured programs: the runs of one material (by each triangle's provoking, last vertex, as
    // gl::SceneDraw draws them), each with its material index and texture (-1: none).
    json runs = json::array();
    if (shaders.programs[u.program].textured) {
      const std::size_t count = mesh->indices.size() / 3 * 3;
      auto materialAt = [&](std::size_t t) -> std::size_t { return u.meshMaterials ? mesh->vertexMaterial[mesh->indices[t + 2]] : 0; };
      // Mapped programs: the material maps of the run's material (metallic-roughness, normal, occlusion).
      const bool mapped = shaders.programs[u.program].mapped;
      auto mapsOf = [&](std::size_t k) { return mapped ? gl::objectMaterialMaps(o, k) : MaterialMaps{}; };
      for (std::size_t t = 0; t < count; t += 3) {
        const std::size_t m = materialAt(t);
        const Texture* tex = gl::materialTexture(o, m);
        const Texture* emission = gl::materialEmissionTexture(o, m);
        const std::size_t last = runs.empty() ? 0 : runs.back()["material"].get<std::size_t>();
        if (runs.empty() || gl::materialTexture(o, last) != tex || gl::materialEmissionTexture(o, last) != emission ||
            gl::materialEmissionFactor(scene, o, last) != gl::materialEmissionFactor(scene, o, m) || mapsOf(last) != mapsOf(m)) {
          const long ti = tex ? long(texture(*tex->image)) : -1;
          const long ei = emission ? long(texture(*emission->image)) : -1;
          json maps = json::array();
          const MaterialMaps mm = mapsOf(m);
          for (const Texture* x : {mm.metallicRoughness, mm.normal, mm.occlusion}) maps.push_back(x ? long(texture(*x->image)) : -1L);
          runs.push_back({{"first", t}, {"count", 0}, {"material", m}, {"texture", ti}, {"emission", ei}, {"maps", maps}});
        }
        runs.back()["count"] = runs.back()["count"].get<std::size_t>() + 3;
      }
    }
    objectRuns.push_back(runs);
  }
  page["textures"] = textures;
  page["objectRuns"] = objectRuns;
  page["meshes"] = meshes;
  page["objectMesh"] = objectMesh;

  // What the orbit controls need: the projection, the orbit centre and up axis in eye space, and
  // which lights are fixed in the world (they turn with the scene) or in the eye (they stay).
  const Camera& camera = view.camera;
  const glm::mat4 eyeFromWorld = camera.eyeFromWorld();
  const glm::dvec3 toCenter = glm::dvec3(camera.center) - glm::dvec3(camera.eye);
  const glm::vec3 upEye = glm::normalize(glm::vec3(eyeFromWorld * glm::vec4(camera.up, 0.0f)));
  json cam;
  cam["projection"] = camera.projection == Projection::Perspective ? "perspective" : "orthographic";
  cam["clipFromEye"] = columnMajor(camera.clipFromEye(view.width, view.height));
  cam["distance"] = glm::length(toCenter);
  cam["up"] = {upEye.x, upEye.y, upEye.z};
  page["camera"] = cam;
  json worldLights = json::array();
  for (const Light& l : scene.lights)
    if (l.enabled) worldLights.push_back(l.frame == LightFrame::World);
  page["worldLights"] = worldLights;
  // The gl backend applies an exposure other than 1 to lit objects after read-back; the page
  // draws the framebuffer as it is, and says so.
  page["exposureNotApplied"] = scene.image.exposure != 1.0f && shaders.framebufferExposure != scene.image.exposure;

  const std::string data = "{\"uniforms\": " + gl::uniformsJson(shaders, scene, parts.empty() ? nullptr : &parts) + ", \"page\": " + page.dump() + "}";
  std::string html = gl::kWebPageTemplate;
  html = replaceOnce(html, "@TITLE@", "glint: " + std::to_string(view.width) + "x" + std::to_string(view.height));
  html = replaceOnce(html, "@DATA@", scriptSafe(data));
  html = replaceOnce(html, "@BUFFER@", base64(buffer));
  return html;
}

std::filesystem::path writeWebPage(const Scene& scene, const std::filesystem::path& dir) {
  // WebGL 2 has no glPolygonMode: the page draws every polygon filled.
  if (!scene.render.polygonMode.fill())
    printWarning("the web page ignores render.polygon_mode (WebGL has no glPolygonMode)");
  if (scene.render.outline) printWarning("the web page ignores render.outline (a post pass of the raster and gl backends)");
  if (scene.render.shadows == Shadows::Map) printWarning("the web page ignores render.shadows \"map\" (the backends render the depth passes)");
  // Its orbit camera would need the blend objects sorted again each frame: left for later.
  bool blend = false;
  for (const DrawPart& p : sceneHasAlpha(scene) ? drawOrder(scene, scene.camera.eyeFromWorld()) : std::vector<DrawPart>{})
    blend = blend || p.blend;
  if (blend)
    printWarning("the web page keeps the first frame's back-to-front order of blend objects and triangles as it orbits "
                 "(it does not sort them again)");
  const std::string html = exportWebPage(scene);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string(), "", "cannot create the directory: " + ec.message(), ErrorKind::Io);
  const std::filesystem::path path = dir / "index.html";
  writeFileAtomically(path, std::vector<unsigned char>(html.begin(), html.end()));
  return path;
}

}  // namespace glint
