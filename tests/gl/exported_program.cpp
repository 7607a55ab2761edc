#include "exported_program.h"

#include "gl/gl_api.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace glint::gltest {

namespace {

using json = nlohmann::json;

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

GLuint compileStage(GLenum type, const std::string& text, const std::string& file) {
  const GLuint s = glCreateShader(type);
  const char* src = text.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    ADD_FAILURE() << file << ": " << log;
  }
  return s;
}

std::vector<float> floats(const json& value) {
  std::vector<float> v;
  for (const auto& x : value) v.push_back(x.get<float>());
  return v;
}

// A plain uniform (GLSL ES 1.00 everything; otherwise the matrices).
void setUniform(GLuint program, const json& u) {
  const GLint loc = glGetUniformLocation(program, u["name"].get<std::string>().c_str());
  if (loc < 0) return;  // unused by this program
  const std::vector<float> v = floats(u["value"]);
  const std::string type = u["type"];
  if (type == "mat4") glUniformMatrix4fv(loc, 1, GL_FALSE, v.data());
  else if (type == "mat3") glUniformMatrix3fv(loc, 1, GL_FALSE, v.data());
  else glUniform4fv(loc, 1, v.data());
}

// uniforms.json's texture parameter names as GL enums.
GLint filterEnum(const std::string& f) {
  if (f == "nearest") return GL_NEAREST;
  if (f == "linear") return GL_LINEAR;
  if (f == "nearest_mipmap_nearest") return GL_NEAREST_MIPMAP_NEAREST;
  if (f == "linear_mipmap_nearest") return GL_LINEAR_MIPMAP_NEAREST;
  if (f == "nearest_mipmap_linear") return GL_NEAREST_MIPMAP_LINEAR;
  return GL_LINEAR_MIPMAP_LINEAR;
}
GLint wrapEnum(const std::string& w) {
  return w == "clamp_to_edge" ? GL_CLAMP_TO_EDGE : w == "mirrored_repeat" ? GL_MIRRORED_REPEAT : GL_REPEAT;
}

// The image of an object's material `material` (uniforms.json names it; the texels are the scene's).
const Material& drawnMaterial(const Object& o, std::size_t material) {
  const bool mesh = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
  return mesh && material < o.mesh->materials.size() ? o.mesh->materials[material] : o.material;
}
const TextureImage* imageOf(const Object& o, std::size_t material) {
  const Material& m = drawnMaterial(o, material);
  return m.texture && m.texture->image ? m.texture->image.get() : nullptr;
}
// Its material maps' images (metallic-roughness, normal, occlusion), each or null.
const TextureImage* mapImageOf(const Object& o, std::size_t material, int which) {
  const Material& m = drawnMaterial(o, material);
  const std::optional<Texture>& t = which == 0 ? m.metallicRoughnessTexture : which == 1 ? m.normalTexture : m.occlusionTexture;
  return t && t->image ? t->image.get() : nullptr;
}
// Its emission texture's image (Material::emissionTexture), or null.
const TextureImage* emissionImageOf(const Object& o, std::size_t material) {
  const Material& m = drawnMaterial(o, material);
  return m.emissionTexture && m.emissionTexture->image ? m.emissionTexture->image.get() : nullptr;
}

struct Program {
  GLuint id = 0;
  std::map<std::string, std::size_t> blockSize;  // block name -> std140 size
  std::map<std::string, GLuint> blockBinding;
};

}  // namespace

Image renderExported(const std::filesystem::path& dir, const Scene& scene, gl::Api api, bool checkOffsets) {
  const json j = json::parse(readText(dir / "uniforms.json"));
  const bool es2 = j["glsl"] == "100";
  const int width = j["image"]["width"], height = j["image"]["height"];

  // 1. Programs: compile, bind attribute locations (GLSL ES 1.00 has no layout qualifiers), link,
  //    and connect each uniform block to its binding point.
  std::map<std::string, Program> programs;
  for (const auto& p : j["programs"]) {
    Program prog;
    prog.id = glCreateProgram();
    const GLuint vs = compileStage(GL_VERTEX_SHADER, readText(dir / p["vertex"].get<std::string>()), p["vertex"]);
    const GLuint fs = compileStage(GL_FRAGMENT_SHADER, readText(dir / p["fragment"].get<std::string>()), p["fragment"]);
    glAttachShader(prog.id, vs);
    glAttachShader(prog.id, fs);
    for (const auto& [name, a] : j["attributes"].items()) glBindAttribLocation(prog.id, a["location"].get<GLuint>(), name.c_str());
    glLinkProgram(prog.id);
    GLint ok = 0;
    glGetProgramiv(prog.id, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      glGetProgramInfoLog(prog.id, sizeof log, nullptr, log);
      ADD_FAILURE() << "link " << p["name"] << ": " << log;
    }
    for (const auto& b : p["blocks"]) {
      const std::string name = b["name"];
      const GLuint index = glGetUniformBlockIndex(prog.id, name.c_str());
      if (index == GL_INVALID_INDEX) continue;
      glUniformBlockBinding(prog.id, index, b["binding"].get<GLuint>());
      prog.blockSize[name] = b["size"];
      prog.blockBinding[name] = b["binding"];
      GLint size = 0;
      glGetActiveUniformBlockiv(prog.id, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
      EXPECT_EQ(std::size_t(size), b["size"].get<std::size_t>()) << p["name"] << " block " << name;
    }
    programs[p["name"]] = prog;
  }

  // std140 offsets as the GL lays them out, against uniforms.json.
  auto checkOffset = [&](const Program& prog, const json& u) {
    if (!checkOffsets || !u.contains("block") || !prog.blockSize.count(u["block"])) return;
    const std::string name = u["name"];
    const char* names[] = {name.c_str()};
    GLuint index = GL_INVALID_INDEX;
    glGetUniformIndices(prog.id, 1, names, &index);
    if (index == GL_INVALID_INDEX) return;
    GLint offset = -1;
    glGetActiveUniformsiv(prog.id, 1, &index, GL_UNIFORM_OFFSET, &offset);
    EXPECT_EQ(std::size_t(offset), u["offset"].get<std::size_t>()) << name;
  };
  // Block members go into a buffer image at their offsets; plain uniforms straight to the program.
  auto fill = [](std::vector<std::uint8_t>& block, const json& u) {
    const std::vector<float> v = floats(u["value"]);
    std::memcpy(&block[u["offset"].get<std::size_t>()], v.data(), v.size() * sizeof(float));
  };

  // 2. The lights: one Lights block for every program (or plain uniforms in each program).
  GLuint lightsUbo = 0, materialsUbo = 0;
  std::size_t lightsSize = 0;
  GLuint lightsBinding = 0;
  for (const auto& [name, prog] : programs)
    if (prog.blockSize.count("Lights")) {
      lightsSize = prog.blockSize.at("Lights");
      lightsBinding = prog.blockBinding.at("Lights");
    }
  std::vector<std::uint8_t> lights(lightsSize, 0);
  for (const auto& u : j["uniforms"]) {
    if (u.contains("block")) fill(lights, u);
    for (const auto& [name, prog] : programs) {
      checkOffset(prog, u);
      if (!u.contains("block")) {
        glUseProgram(prog.id);
        setUniform(prog.id, u);
      }
    }
  }
  if (lightsSize) {
    glGenBuffers(1, &lightsUbo);
    glBindBuffer(GL_UNIFORM_BUFFER, lightsUbo);
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(lights.size()), lights.data(), GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, lightsBinding, lightsUbo);
  }
  if (!es2) glGenBuffers(1, &materialsUbo);

  // 3. The GL state uniforms.json lists.
  gl::Framebuffer fbo(width, height);
  fbo.bind();
  const auto& st = j["state"];
  glViewport(st["viewport"][0], st["viewport"][1], st["viewport"][2], st["viewport"][3]);
  const std::vector<float> clear = floats(st["clear_color"]);
  glClearColor(clear[0], clear[1], clear[2], clear[3]);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_DITHER);
  glFrontFace(GL_CCW);
  if (st["cull_face"] == "none") {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(st["cull_face"] == "GL_BACK" ? GL_BACK : GL_FRONT);
  }
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  GLuint vao = 0;
  if (api == gl::Api::GlCore33) {  // a core profile draws only with a vertex array object bound
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
  }

  // 4. Each object: its program, matrices and materials, then its mesh.
  GLuint buffers[7];
  glGenBuffers(7, buffers);
  // Textures: every level of each image, once (GLSL ES 1.00 / OpenGL ES 2.0: internal format
  // GL_RGBA and no GL_TEXTURE_MAX_LEVEL, the levels being complete down to 1x1).
  std::map<const TextureImage*, GLuint> textures;
  auto textureId = [&](const TextureImage& image) {
    GLuint& id = textures[&image];
    if (id) return id;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (std::size_t k = 0; k < image.levels.size(); ++k) {
      const TextureLevel& l = image.levels[k];
      glTexImage2D(GL_TEXTURE_2D, GLint(k), es2 ? GL_RGBA : GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   l.rgba.data());
    }
    if (!es2) glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(image.levels.size()) - 1);
    return id;
  };
  // Alpha scenes: each listed object is its source object's mesh with the listed triangle order.
  std::vector<Object> listed;
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const json& o = j["objects"][i];
    Object obj = scene.objects.at(o.contains("source_object") ? o["source_object"].get<std::size_t>() : i);
    if (o.contains("triangle_order") && obj.mesh) {
      auto m = std::make_shared<Mesh>(*obj.mesh);
      m->indices.clear();
      for (std::uint32_t t : o["triangle_order"].get<std::vector<std::uint32_t>>())
        m->indices.insert(m->indices.end(), &obj.mesh->indices[3 * t], &obj.mesh->indices[3 * t] + 3);
      obj.mesh = m;
    }
    listed.push_back(std::move(obj));
  }
  auto drawObjects = [&] {
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const json& o = j["objects"][i];
    const Mesh* mesh = listed.at(i).mesh.get();
    if (!mesh || mesh->indices.empty()) continue;
    const bool blend = o.contains("alpha") && o["alpha"]["mode"] == "blend";
    if (blend) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    } else {
      glDisable(GL_BLEND);
    }
    glDepthMask(blend ? GL_FALSE : GL_TRUE);
    auto setCutoff = [&](GLuint program, std::size_t material) {
      if (o.contains("alpha")) glUniform1f(glGetUniformLocation(program, "alphaCutoff"), o["alpha"]["cutoffs"].at(material).get<float>());
    };
    const Program& prog = programs.at(o["program"]);
    glUseProgram(prog.id);
    std::vector<std::uint8_t> materials(prog.blockSize.count("Materials") ? prog.blockSize.at("Materials") : 0, 0);
    for (const auto& u : o["uniforms"]) {
      checkOffset(prog, u);
      if (u.contains("block")) fill(materials, u);
      else setUniform(prog.id, u);
    }
    if (!materials.empty()) {
      glBindBuffer(GL_UNIFORM_BUFFER, materialsUbo);
      glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(materials.size()), materials.data(), GL_STREAM_DRAW);
      glBindBufferBase(GL_UNIFORM_BUFFER, prog.blockBinding.at("Materials"), materialsUbo);
    }
    const auto& attr = j["attributes"];
    // One vertex array of floats: `data` (a vector of float or glm vectors) into buffer b, read by
    // attribute `loc` with `components` floats per vertex.
    auto arrayAttribute = [&](GLuint loc, int b, const auto& data, GLint components) {
      glBindBuffer(GL_ARRAY_BUFFER, buffers[b]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(data[0])), data.data(), GL_STREAM_DRAW);
      glVertexAttribPointer(loc, components, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(loc);
    };
    arrayAttribute(attr["position"]["location"], 0, mesh->positions, 3);
    arrayAttribute(attr["normal"]["location"], 1, mesh->normals, 3);
    if (attr.contains("materialIndex")) {
      const GLuint loc = attr["materialIndex"]["location"];
      if (o["mesh_materials"]) {
        arrayAttribute(loc, 2, std::vector<float>(mesh->vertexMaterial.begin(), mesh->vertexMaterial.end()), 1);
      } else {
        glDisableVertexAttribArray(loc);
        glVertexAttrib1f(loc, 0.0f);
      }
    }
    if (attr.contains("color")) {
      // Unlit and colour-material programs: Mesh::colors, or the object's constant colour with the array disabled.
      const GLuint loc = attr["color"]["location"];
      if (o.value("mesh_colors", false)) {
        arrayAttribute(loc, 4, mesh->colors, 4);
      } else {
        glDisableVertexAttribArray(loc);
        if (o.contains("color")) {
          const std::vector<float> c = o["color"].get<std::vector<float>>();
          glVertexAttrib4fv(loc, c.data());
        }
      }
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[3]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh->indices.size() * sizeof(std::uint32_t)), mesh->indices.data(),
                 GL_STREAM_DRAW);
    const GLsizei count = GLsizei(mesh->indices.size() / 3 * 3);
    if (!o.contains("textures")) {
      if (o["mesh_materials"] && o.contains("alpha")) {  // per material run, each its alpha cutoff
        GLsizei first = 0;
        for (GLsizei k = 3; k <= count; k += 3) {
          const std::size_t m = mesh->vertexMaterial[mesh->indices[std::size_t(first) + 2]];
          if (k == count || mesh->vertexMaterial[mesh->indices[std::size_t(k) + 2]] != m) {
            setCutoff(prog.id, m);
            glDrawElements(GL_TRIANGLES, k - first, GL_UNSIGNED_INT, reinterpret_cast<const void*>(std::uintptr_t(first) * sizeof(std::uint32_t)));
            first = k;
          }
        }
        continue;
      }
      setCutoff(prog.id, 0);
      glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
      continue;
    }
    // Textured: texcoords (or (0, 0)), then per material run (by each triangle's provoking, last vertex)
    // its texture bound with the listed parameters and textureEnv set.
    const GLuint tc = attr["texcoord"]["location"];
    if (!mesh->texcoords.empty()) {
      arrayAttribute(tc, 5, mesh->texcoords, 2);
    } else {
      glDisableVertexAttribArray(tc);
      glVertexAttrib2f(tc, 0.0f, 0.0f);
    }
    glUniform1i(glGetUniformLocation(prog.id, "tex"), 0);
    glUniform1i(glGetUniformLocation(prog.id, "emissionTex"), 1);
    glUniform1i(glGetUniformLocation(prog.id, "metallicRoughnessTex"), 2);
    glUniform1i(glGetUniformLocation(prog.id, "normalTex"), 3);
    glUniform1i(glGetUniformLocation(prog.id, "occlusionTex"), 4);
    if (attr.contains("tangent")) {  // mapped programs: Mesh::tangents, or (0, 0, 0, 1)
      const GLuint tl = attr["tangent"]["location"];
      if (mesh->hasTangents()) {
        arrayAttribute(tl, 6, mesh->tangents, 4);
      } else {
        glDisableVertexAttribArray(tl);
        glVertexAttrib4f(tl, 0.0f, 0.0f, 0.0f, 1.0f);
      }
    }
    const GLint envLoc = glGetUniformLocation(prog.id, "textureEnv");
    // The bound texture's filters and wraps as uniforms.json lists them.
    auto sampling = [](const json& e) {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filterEnum(e["min_filter"]));
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filterEnum(e["mag_filter"]));
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrapEnum(e["wrap_s"]));
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrapEnum(e["wrap_t"]));
    };
    auto drawRun = [&](GLsizei first, GLsizei n, std::size_t material) {
      const json& t = o["textures"].at(material);
      const TextureImage* image = imageOf(listed.at(i), material);
      setCutoff(prog.id, material);
      if (t.contains("image") && image) {
        glBindTexture(GL_TEXTURE_2D, textureId(*image));
        sampling(t);
      }
      glUniform1f(envLoc, t["textureEnv"].get<float>());
      // The emission texture on unit 1 with its factor (uniforms.json's "emission" and "emissionFactor").
      const TextureImage* emission = emissionImageOf(listed.at(i), material);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, t.contains("emission") && emission ? textureId(*emission) : 0);
      if (t.contains("emission") && emission) {
        sampling(t["emission"]);
      }
      // The material maps on units 2 to 4 with mapFlags and mapScales (uniforms.json's "maps").
      if (t.contains("maps")) {
        const json& m = t["maps"];
        const char* keys[3] = {"metallic_roughness", "normal", "occlusion"};
        for (int k = 0; k < 3; ++k) {
          const TextureImage* map = mapImageOf(listed.at(i), material, k);
          glActiveTexture(GLenum(GL_TEXTURE2 + k));
          glBindTexture(GL_TEXTURE_2D, m.contains(keys[k]) && map ? textureId(*map) : 0);
          if (m.contains(keys[k]) && map) sampling(m[keys[k]]);
        }
        glUniform4fv(glGetUniformLocation(prog.id, "mapFlags"), 1, floats(m["mapFlags"]).data());
        glUniform2fv(glGetUniformLocation(prog.id, "mapScales"), 1, floats(m["mapScales"]).data());
      }
      glActiveTexture(GL_TEXTURE0);
      const std::vector<float> factor = t.contains("emissionFactor") ? floats(t["emissionFactor"]) : std::vector<float>{0, 0, 0};
      glUniform3fv(glGetUniformLocation(prog.id, "emissionFactor"), 1, factor.data());
      const std::vector<float> matrix = t.contains("textureMatrix") ? floats(t["textureMatrix"])
                                                                   : std::vector<float>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
      glUniformMatrix4fv(glGetUniformLocation(prog.id, "textureMatrix"), 1, GL_FALSE, matrix.data());
      glDrawElements(GL_TRIANGLES, n, GL_UNSIGNED_INT, reinterpret_cast<const void*>(std::uintptr_t(first) * sizeof(std::uint32_t)));
    };
    if (o["mesh_materials"]) {
      GLsizei first = 0;
      for (GLsizei k = 3; k <= count; k += 3) {
        const std::size_t m = mesh->vertexMaterial[mesh->indices[std::size_t(first) + 2]];
        if (k == count || mesh->vertexMaterial[mesh->indices[std::size_t(k) + 2]] != m) {
          drawRun(first, k - first, m);
          first = k;
        }
      }
    } else {
      drawRun(0, count, 0);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  };
  // state.polygon_mode (present when not fill): glPolygonMode on desktop GL, one pass when both
  // faces share a mode, else a pass per face culling the other, as the gl backend draws it (a
  // core profile takes GL_FRONT_AND_BACK only). OpenGL ES has no glPolygonMode: filled.
  if (st.contains("polygon_mode") && api == gl::Api::GlCore33) {
    auto mode = [](const json& m) { return m == "line" ? GL_LINE : m == "point" ? GL_POINT : GL_FILL; };
    const json& pm = st["polygon_mode"];
    const std::string cull = st["cull_face"];
    auto pass = [&](const json& m, GLenum culled) {
      glPolygonMode(GL_FRONT_AND_BACK, mode(m));
      glEnable(GL_CULL_FACE);
      glCullFace(culled);
      drawObjects();
    };
    if (pm["front"] == pm["back"]) {
      glPolygonMode(GL_FRONT_AND_BACK, mode(pm["front"]));
      drawObjects();
    } else {
      if (cull != "GL_FRONT") pass(pm["front"], GL_BACK);
      if (cull != "GL_BACK") pass(pm["back"], GL_FRONT);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  } else {
    drawObjects();
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  Image out;
  fbo.read(out);
  glDeleteBuffers(7, buffers);
  for (auto& [image, id] : textures) glDeleteTextures(1, &id);
  if (vao) glDeleteVertexArrays(1, &vao);
  if (lightsUbo) glDeleteBuffers(1, &lightsUbo);
  if (materialsUbo) glDeleteBuffers(1, &materialsUbo);
  for (auto& [name, prog] : programs) glDeleteProgram(prog.id);
  return out;
}

}  // namespace glint::gltest
