#include "view/tutor.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>

namespace glint::view {

namespace {

bool sameLight(const Light& a, const Light& b) {
  return a.enabled == b.enabled && a.position == b.position && a.frame == b.frame && a.transform == b.transform &&
         a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular && a.spotDirection == b.spotDirection &&
         a.spotExponent == b.spotExponent && a.spotCutoff == b.spotCutoff && a.attenuation == b.attenuation &&
         a.radius == b.radius && a.intensity == b.intensity && a.range == b.range;
}

// The metallic-roughness values the panel edits (PbrMaterial's defaults when the material has none).
bool samePbr(const Material& a, const Material& b) {
  if (!a.pbr && !b.pbr) return true;
  const PbrMaterial p = a.pbr.value_or(PbrMaterial{}), q = b.pbr.value_or(PbrMaterial{});
  return p.baseColor == q.baseColor && p.metallic == q.metallic && p.roughness == q.roughness && p.emissive == q.emissive &&
         p.ao == q.ao;
}

bool sameMaterial(const Material& a, const Material& b) {
  return a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular && a.emission == b.emission &&
         a.shininess == b.shininess && samePbr(a, b);
}

bool sameModel(const LightModel& a, const LightModel& b) {
  return a.ambient == b.ambient && a.localViewer == b.localViewer && a.twoSide == b.twoSide && a.colorControl == b.colorControl;
}

bool sameCamera(const Camera& a, const Camera& b) {
  return a.eye == b.eye && a.center == b.center && a.up == b.up && a.fovy == b.fovy;
}

// The GL terms the panel edits, copied onto a material that keeps everything else (texture, optics).
void setGlTerms(Material& to, const Material& from) {
  to.ambient = from.ambient;
  to.diffuse = from.diffuse;
  to.specular = from.specular;
  to.emission = from.emission;
  to.shininess = from.shininess;
  // GGX's values, keeping the texture references of the material's own description.
  if (from.pbr) {
    PbrMaterial p = to.pbr.value_or(PbrMaterial{});
    p.baseColor = from.pbr->baseColor;
    p.metallic = from.pbr->metallic;
    p.roughness = from.pbr->roughness;
    p.emissive = from.pbr->emissive;
    p.ao = from.pbr->ao;
    to.pbr = p;
  }
}

std::string escapePointer(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// A float as a JSON number that reads back as the same float and prints as its shortest text
// (a whole number as an integer: 1, not 1.0, as files write them).
Document number(float v) {
  if (v == std::trunc(v) && std::fabs(v) < 1e15f) return Document(std::int64_t(v));
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return Document(std::strtod(std::string(buf, r.ptr).c_str(), nullptr));
}

template <int N>
Document numbers(const glm::vec<N, float>& v) {
  Document a = Document::array();
  for (int i = 0; i < N; ++i) a.push_back(number(v[i]));
  return a;
}

// A colour as [r, g, b, a], or [r, g, b] where the file wrote three and alpha is 1.
Document colorValue(const glm::vec4& c, const Document* old) {
  if (old && old->is_array() && old->size() == 3 && c.a == 1.0f) return numbers<3>(glm::vec3(c));
  return numbers<4>(c);
}

const Document* at(const Document& doc, const std::string& pointer) {
  const Document::json_pointer p(pointer);
  return doc.contains(p) ? &doc.at(p) : nullptr;
}

void put(Document& doc, const std::string& pointer, Document value) { doc[Document::json_pointer(pointer)] = std::move(value); }

void putColor(Document& doc, const std::string& pointer, const glm::vec4& c) { put(doc, pointer, colorValue(c, at(doc, pointer))); }

void patchMaterial(Document& doc, const std::string& p, const Material& was, const Material& now) {
  if (now.ambient != was.ambient) putColor(doc, p + "/ambient", now.ambient);
  if (now.diffuse != was.diffuse) putColor(doc, p + "/diffuse", now.diffuse);
  if (now.specular != was.specular) putColor(doc, p + "/specular", now.specular);
  if (now.emission != was.emission) putColor(doc, p + "/emission", now.emission);
  if (now.shininess != was.shininess) put(doc, p + "/shininess", number(now.shininess));
  if (!samePbr(was, now)) {
    // GGX's keys where the file keeps them: grouped under "pbr", else on the material.
    const Document* group = at(doc, p + "/pbr");
    const std::string q = group && group->is_object() ? p + "/pbr" : p;
    const PbrMaterial a = was.pbr.value_or(PbrMaterial{}), b = now.pbr.value_or(PbrMaterial{});
    if (b.baseColor != a.baseColor) putColor(doc, q + "/base_color", b.baseColor);
    if (b.metallic != a.metallic) put(doc, q + "/metallic", number(b.metallic));
    if (b.roughness != a.roughness) put(doc, q + "/roughness", number(b.roughness));
    if (b.emissive != a.emissive) put(doc, q + "/emissive", numbers<3>(b.emissive));
    if (b.ao != a.ao) put(doc, q + "/ao", number(b.ao));
  }
}

void patchLight(Document& doc, const std::string& p, const Light& was, const Light& now) {
  if (now.enabled != was.enabled) put(doc, p + "/enabled", now.enabled);
  if (now.position != was.position) put(doc, p + "/position", numbers<4>(now.position));
  if (now.frame != was.frame) put(doc, p + "/frame", now.frame == LightFrame::World ? "world" : "eye");
  if (now.ambient != was.ambient) putColor(doc, p + "/ambient", now.ambient);
  if (now.diffuse != was.diffuse) putColor(doc, p + "/diffuse", now.diffuse);
  if (now.specular != was.specular) putColor(doc, p + "/specular", now.specular);
  if (now.spotDirection != was.spotDirection) put(doc, p + "/spot_direction", numbers<3>(now.spotDirection));
  if (now.spotExponent != was.spotExponent) put(doc, p + "/spot_exponent", number(now.spotExponent));
  if (now.spotCutoff != was.spotCutoff) put(doc, p + "/spot_cutoff", number(now.spotCutoff));
  if (now.attenuation != was.attenuation) put(doc, p + "/attenuation", numbers<3>(now.attenuation));
  if (now.intensity != was.intensity) put(doc, p + "/intensity", number(now.intensity));
  if (now.range != was.range) {  // 0 is "unbounded": the key is left out then
    if (now.range > 0.0f)
      put(doc, p + "/range", number(now.range));
    else if (Document* light = &doc[Document::json_pointer(p)]; light->is_object())
      light->erase("range");
  }
}

bool flatArray(const Document& j) {
  return j.is_array() && std::all_of(j.begin(), j.end(), [](const Document& e) { return !e.is_structured(); });
}

void writeText(const Document& j, int indent, std::string& out) {
  const std::string pad(std::size_t(indent + 2), ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    // A short object of scalars and flat arrays on one line, as files write a light or a size.
    if (std::all_of(j.begin(), j.end(), [](const Document& e) { return !e.is_structured() || flatArray(e); })) {
      std::string line = "{";
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        line += (first ? "" : ", ") + Document(it.key()).dump() + ": ";
        first = false;
        writeText(it.value(), indent + 2, line);
      }
      line += "}";
      if (std::size_t(indent) + line.size() <= 100) {
        out += line;
        return;
      }
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + Document(it.key()).dump() + ": ";
      writeText(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(std::size_t(indent), ' ') + "}";
  } else if (j.is_array()) {
    if (flatArray(j)) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ",\n";
      out += pad;
      writeText(j[i], indent + 2, out);
    }
    out += "\n" + std::string(std::size_t(indent), ' ') + "]";
  } else {
    out += j.dump();
  }
}

std::string cFloats(const float* v, int n) {
  std::string s = "(GLfloat[]){";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + cFloat(v[i]);
  return s + "}";
}

std::string lightName(std::size_t i) { return i < 8 ? "GL_LIGHT" + std::to_string(i) : "GL_LIGHT0 + " + std::to_string(i); }

void materialCalls(std::string& out, const char* face, const Material& m, Reflection sceneReflection) {
  const std::string f = face;
  if (m.reflection.value_or(sceneReflection) == Reflection::Ggx) {
    // No GL call sets GGX's values: they are the GLSL tab's uniforms.
    const PbrMaterial p = m.pbr.value_or(PbrMaterial{});
    out += "/* " + f + ": GGX, base colour " + cFloats(glm::value_ptr(p.baseColor), 4) + ", metallic " + cFloat(p.metallic) +
           ", roughness " + cFloat(p.roughness) + ", emissive " + cFloats(glm::value_ptr(p.emissive), 3) + ", ao " +
           cFloat(p.ao) + " (uniforms of the GLSL tab) */\n";
    return;
  }
  if (m.reflection.value_or(sceneReflection) == Reflection::Toon)
    out += "/* " + f + ": toon (n.L quantised, a hard specular step; the GLSL tab's uniforms), on these GL terms: */\n";
  out += "glMaterialfv(" + f + ", GL_AMBIENT, " + cFloats(glm::value_ptr(m.ambient), 4) + ");\n";
  out += "glMaterialfv(" + f + ", GL_DIFFUSE, " + cFloats(glm::value_ptr(m.diffuse), 4) + ");\n";
  out += "glMaterialfv(" + f + ", GL_SPECULAR, " + cFloats(glm::value_ptr(m.specular), 4) + ");\n";
  out += "glMaterialfv(" + f + ", GL_EMISSION, " + cFloats(glm::value_ptr(m.emission), 4) + ");\n";
  out += "glMaterialfv(" + f + ", GL_SHININESS, " + cFloats(&m.shininess, 1) + ");\n";
}

}  // namespace

bool sameEdits(const Edits& a, const Edits& b) {
  if (a.lights.size() != b.lights.size() || a.materials.size() != b.materials.size()) return false;
  for (std::size_t i = 0; i < a.lights.size(); ++i)
    if (!sameLight(a.lights[i], b.lights[i])) return false;
  for (std::size_t i = 0; i < a.materials.size(); ++i)
    if (!sameMaterial(a.materials[i], b.materials[i])) return false;
  return sameModel(a.lightModel, b.lightModel) && a.shading == b.shading && a.reflection == b.reflection &&
         sameCamera(a.camera, b.camera);
}

std::vector<MaterialSlot> materialSlots(const Scene& file, const Document* doc) {
  std::vector<MaterialSlot> slots;
  const Document* objects = doc && doc->is_object() && doc->contains("objects") ? &(*doc)["objects"] : nullptr;
  if (!objects || !objects->is_array()) {
    for (std::size_t o = 0; o < file.objects.size(); ++o) {
      const Object& obj = file.objects[o];
      if (obj.useMeshMaterials) continue;
      slots.push_back({obj.name, "", {o}, obj.backMaterial ? std::vector<std::size_t>{} : std::vector<std::size_t>{o}});
      if (obj.backMaterial) slots.push_back({obj.name + " back", "", {}, {o}});
    }
    return slots;
  }
  std::map<std::string, std::size_t> named;  // pointer -> slot
  auto slotFor = [&](const std::string& pointer, const std::string& label) -> MaterialSlot& {
    auto [it, fresh] = named.try_emplace(pointer, slots.size());
    if (fresh) slots.push_back({label, pointer, {}, {}});
    return slots[it->second];
  };
  for (std::size_t o = 0; o < file.objects.size(); ++o) {
    const Object& obj = file.objects[o];
    if (obj.useMeshMaterials || obj.fileObject < 0 || std::size_t(obj.fileObject) >= objects->size()) continue;
    const Document& oj = (*objects)[std::size_t(obj.fileObject)];
    if (!oj.is_object()) continue;
    const std::string op = "/objects/" + std::to_string(obj.fileObject);
    const bool model = oj.contains("shape") && oj["shape"].is_object() && oj["shape"].contains("path");
    if (model && !oj.contains("material")) continue;  // the model file's own material
    const std::string objLabel = "object " + std::to_string(obj.fileObject) + " (" + obj.name + ")";
    auto ref = [&](const char* key, const std::string& suffix) -> MaterialSlot& {
      if (oj.contains(key) && oj[key].is_string()) {
        const std::string name = oj[key].get<std::string>();
        return slotFor("/materials/" + escapePointer(name), "\"" + name + "\"");
      }
      return slotFor(op + "/" + key, objLabel + suffix);
    };
    MaterialSlot& front = ref("material", "");
    front.front.push_back(o);
    if (!obj.backMaterial) {
      front.back.push_back(o);
    } else {
      MaterialSlot& back = ref("back_material", " back");
      back.back.push_back(o);
    }
  }
  return slots;
}

Edits editsOf(const Scene& file, const std::vector<MaterialSlot>& slots) {
  Edits e;
  e.lights = file.lights;
  for (const MaterialSlot& s : slots) {
    if (!s.front.empty())
      e.materials.push_back(file.objects[s.front[0]].material);
    else if (!s.back.empty())
      e.materials.push_back(file.objects[s.back[0]].back());
    else
      e.materials.push_back(Material{});
  }
  e.lightModel = file.lightModel;
  e.shading = file.render.shading;
  e.reflection = file.render.reflection;
  e.camera = file.camera;
  return e;
}

Scene applyEdits(const Scene& file, const std::vector<MaterialSlot>& slots, const Edits& e) {
  Scene s = file;
  for (std::size_t i = 0; i < s.lights.size() && i < e.lights.size(); ++i) s.lights[i] = e.lights[i];
  for (std::size_t k = 0; k < slots.size() && k < e.materials.size(); ++k) {
    for (std::size_t o : slots[k].front) setGlTerms(s.objects[o].material, e.materials[k]);
    for (std::size_t o : slots[k].back)
      if (s.objects[o].backMaterial) setGlTerms(*s.objects[o].backMaterial, e.materials[k]);
  }
  s.lightModel.ambient = e.lightModel.ambient;
  s.lightModel.localViewer = e.lightModel.localViewer;
  s.lightModel.twoSide = e.lightModel.twoSide;
  s.lightModel.colorControl = e.lightModel.colorControl;
  s.render.shading = e.shading;
  s.render.reflection = e.reflection;
  s.camera.eye = e.camera.eye;
  s.camera.center = e.camera.center;
  s.camera.up = e.camera.up;
  s.camera.fovy = e.camera.fovy;
  return s;
}

void patchDocument(Document& doc, const std::vector<MaterialSlot>& slots, const Edits& was, const Edits& now) {
  for (std::size_t i = 0; i < now.lights.size() && i < was.lights.size(); ++i)
    patchLight(doc, "/lights/" + std::to_string(i), was.lights[i], now.lights[i]);
  for (std::size_t k = 0; k < slots.size() && k < now.materials.size() && k < was.materials.size(); ++k)
    if (!slots[k].pointer.empty()) patchMaterial(doc, slots[k].pointer, was.materials[k], now.materials[k]);
  const LightModel &m0 = was.lightModel, &m1 = now.lightModel;
  if (m1.ambient != m0.ambient) putColor(doc, "/light_model/ambient", m1.ambient);
  if (m1.localViewer != m0.localViewer) put(doc, "/light_model/local_viewer", m1.localViewer);
  if (m1.twoSide != m0.twoSide) put(doc, "/light_model/two_side", m1.twoSide);
  if (m1.colorControl != m0.colorControl)
    put(doc, "/light_model/color_control", m1.colorControl == ColorControl::Single ? "single" : "separate_specular");
  if (now.shading != was.shading) put(doc, "/render/shading", nameOf(now.shading));
  if (now.reflection != was.reflection) put(doc, "/render/reflection", nameOf(now.reflection));
  const Camera &c0 = was.camera, &c1 = now.camera;
  if (!sameCamera(c0, c1)) {
    if (c1.eye != c0.eye) put(doc, "/camera/eye", numbers<3>(c1.eye));
    if (c1.center != c0.center) put(doc, "/camera/center", numbers<3>(c1.center));
    if (c1.up != c0.up) put(doc, "/camera/up", numbers<3>(c1.up));
    if (c1.fovy != c0.fovy) put(doc, "/camera/fovy", number(c1.fovy));
    if (const Document* fit = at(doc, "/camera/fit"); fit && fit->is_boolean() && fit->get<bool>()) {
      // The loader fitted this camera: the file gets the fitted values the panel started from.
      put(doc, "/camera/fit", false);
      put(doc, "/camera/eye", numbers<3>(c1.eye));
      put(doc, "/camera/near", number(c1.near));
      put(doc, "/camera/far", number(c1.far));
    }
  }
}

std::string sceneText(const Document& doc) {
  std::string out;
  writeText(doc, 0, out);
  return out + "\n";
}

std::string cFloat(float v) {
  if (!std::isfinite(v)) return v != v ? "NAN" : v > 0 ? "INFINITY" : "-INFINITY";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

std::string glCallsText(const Scene& scene, const std::string& name) {
  std::string out = "/* " + name + ": the OpenGL 2.1 lighting state, as glint draws it */\n";
  const Shading sh = scene.render.shading;
  out += std::string("glShadeModel(") + (sh == Shading::Flat ? "GL_FLAT" : "GL_SMOOTH") + ");";
  if (sh == Shading::Phong) out += "  /* glint's phong: the same equation per fragment (no fixed-function call) */";
  out += "\n";
  if (scene.render.reflection == Reflection::Phong)
    out += "/* reflection \"phong\": specular from the reflected light vector, not the fixed-function half vector */\n";
  if (scene.render.reflection == Reflection::Ggx)
    out += "/* reflection \"ggx\": Cook-Torrance with metallic-roughness materials, a shader model that no GL call sets\n"
           "   (see the GLSL tab); the calls below are the state GL would hold, which GGX reads only in part */\n";
  if (scene.render.reflection == Reflection::Toon)
    out += "/* reflection \"toon\": the equation below with n.L quantised and a hard specular step, a shader model\n"
           "   that no GL call sets (see the GLSL tab) */\n";
  out += "glEnable(GL_LIGHTING);\n";
  const LightModel& m = scene.lightModel;
  out += "glLightModelfv(GL_LIGHT_MODEL_AMBIENT, " + cFloats(glm::value_ptr(m.ambient), 4) + ");\n";
  out += std::string("glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, ") + (m.localViewer ? "GL_TRUE" : "GL_FALSE") + ");\n";
  out += std::string("glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, ") + (m.twoSide ? "GL_TRUE" : "GL_FALSE") + ");\n";
  out += std::string("glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, ") +
         (m.colorControl == ColorControl::Single ? "GL_SINGLE_COLOR" : "GL_SEPARATE_SPECULAR_COLOR") + ");\n";

  const Camera& c = scene.camera;
  const float aspect = c.aspect.value_or(float(scene.image.width) / float(scene.image.height));
  out += "\n/* camera */\nglMatrixMode(GL_PROJECTION);\nglLoadIdentity();\n";
  if (c.projection == Projection::Perspective)
    out += "gluPerspective(" + cFloat(c.fovy) + ", " + cFloat(aspect) + ", " + cFloat(c.near) + ", " + cFloat(c.far) + ");\n";
  else
    out += "glOrtho(" + cFloat(c.left) + ", " + cFloat(c.right) + ", " + cFloat(c.bottom) + ", " + cFloat(c.top) + ", " +
           cFloat(c.near) + ", " + cFloat(c.far) + ");\n";
  out += "glMatrixMode(GL_MODELVIEW);\nglLoadIdentity();\n";

  // Lights in eye space are set under the identity modelview, before gluLookAt; those in the
  // world after it.
  auto lightCalls = [&](std::size_t i) {
    const Light& l = scene.lights[i];
    const std::string n = lightName(i);
    out += "/* light " + std::to_string(i) + (l.position.w == 0.0f ? ": directional" : l.spotCutoff == 180.0f ? ": point" : ": spot") +
           ", " + (l.frame == LightFrame::World ? "world" : "eye") + " frame */\n";
    out += std::string(l.enabled ? "glEnable(" : "glDisable(") + n + ");\n";
    const bool moved = l.transform != glm::mat4(1.0f);
    if (moved) out += "glPushMatrix();\nglMultMatrixf(" + cFloats(glm::value_ptr(l.transform), 16) + ");\n";
    out += "glLightfv(" + n + ", GL_POSITION, " + cFloats(glm::value_ptr(l.position), 4) + ");\n";
    out += "glLightfv(" + n + ", GL_SPOT_DIRECTION, " + cFloats(glm::value_ptr(l.spotDirection), 3) + ");\n";
    if (moved) out += "glPopMatrix();\n";
    out += "glLightfv(" + n + ", GL_AMBIENT, " + cFloats(glm::value_ptr(l.ambient), 4) + ");\n";
    out += "glLightfv(" + n + ", GL_DIFFUSE, " + cFloats(glm::value_ptr(l.diffuse), 4) + ");\n";
    out += "glLightfv(" + n + ", GL_SPECULAR, " + cFloats(glm::value_ptr(l.specular), 4) + ");\n";
    out += "glLightf(" + n + ", GL_SPOT_EXPONENT, " + cFloat(l.spotExponent) + ");\n";
    out += "glLightf(" + n + ", GL_SPOT_CUTOFF, " + cFloat(l.spotCutoff) + ");\n";
    out += "glLightf(" + n + ", GL_CONSTANT_ATTENUATION, " + cFloat(l.attenuation.x) + ");\n";
    out += "glLightf(" + n + ", GL_LINEAR_ATTENUATION, " + cFloat(l.attenuation.y) + ");\n";
    out += "glLightf(" + n + ", GL_QUADRATIC_ATTENUATION, " + cFloat(l.attenuation.z) + ");\n";
  };
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].frame == LightFrame::Eye) lightCalls(i);
  out += "gluLookAt(" + cFloat(c.eye.x) + ", " + cFloat(c.eye.y) + ", " + cFloat(c.eye.z) + ",\n          " + cFloat(c.center.x) +
         ", " + cFloat(c.center.y) + ", " + cFloat(c.center.z) + ",\n          " + cFloat(c.up.x) + ", " + cFloat(c.up.y) + ", " +
         cFloat(c.up.z) + ");\n";
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].frame == LightFrame::World) lightCalls(i);

  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    out += "\n/* object " + std::to_string(o) + " (" + obj.name + ") */\n";
    if (!obj.lighting) {
      out += "glDisable(GL_LIGHTING);  /* drawn unlit */\n";
      continue;
    }
    if (obj.useMeshMaterials) {
      out += "/* lit with its mesh's own materials, set per group of triangles */\n";
      continue;
    }
    if (obj.backMaterial) {
      materialCalls(out, "GL_FRONT", obj.material, scene.render.reflection);
      materialCalls(out, "GL_BACK", *obj.backMaterial, scene.render.reflection);
    } else {
      materialCalls(out, "GL_FRONT_AND_BACK", obj.material, scene.render.reflection);
    }
  }
  return out;
}

bool History::stepBack(Edits& current) {
  if (undo.empty()) return false;
  redo.push_back(current);
  current = undo.back();
  undo.pop_back();
  return true;
}

bool History::stepForward(Edits& current) {
  if (redo.empty()) return false;
  undo.push_back(current);
  current = redo.back();
  redo.pop_back();
  return true;
}

void clampEdits(Edits& e) {
  for (Light& l : e.lights) {
    l.spotExponent = std::clamp(l.spotExponent, 0.0f, 128.0f);
    if (!(l.spotCutoff >= 0.0f && l.spotCutoff <= 90.0f) && l.spotCutoff != 180.0f) l.spotCutoff = l.spotCutoff > 135.0f ? 180.0f : 90.0f;
    l.spotCutoff = std::max(l.spotCutoff, 0.0f);
    for (int i = 0; i < 3; ++i) l.attenuation[i] = std::max(l.attenuation[i], 0.0f);
    if (l.attenuation == glm::vec3(0.0f)) l.attenuation.x = 1e-3f;
    if (l.position.w == 0.0f && glm::vec3(l.position) == glm::vec3(0.0f)) l.position.z = 1e-3f;
    if (l.spotDirection == glm::vec3(0.0f)) l.spotDirection.z = -1e-3f;
  }
  for (Material& m : e.materials) {
    m.shininess = std::clamp(m.shininess, 0.0f, 128.0f);
    if (m.pbr) {
      m.pbr->baseColor = glm::clamp(m.pbr->baseColor, glm::vec4(0.0f), glm::vec4(1.0f));
      m.pbr->metallic = std::clamp(m.pbr->metallic, 0.0f, 1.0f);
      m.pbr->roughness = std::clamp(m.pbr->roughness, 0.0f, 1.0f);
      m.pbr->emissive = glm::max(m.pbr->emissive, glm::vec3(0.0f));
      m.pbr->ao = std::clamp(m.pbr->ao, 0.0f, 1.0f);
    }
  }
  for (Light& l : e.lights) {
    l.intensity = std::max(l.intensity, 0.0f);
    // A range is positive, on a positional light; anything else is "unbounded" (0).
    if (!(l.range > 0.0f) || l.position.w == 0.0f) l.range = 0.0f;
  }
  if (!(e.camera.fovy > 0.0f && e.camera.fovy < 180.0f)) e.camera.fovy = std::clamp(e.camera.fovy, 0.01f, 179.9f);
}

}  // namespace glint::view
