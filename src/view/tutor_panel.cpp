#include "view/tutor_panel.h"

#include <imgui.h>

#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cstdio>
#include <map>

namespace glint::view {

namespace {

// The window tests' view of the controls: each named one's rectangle, printed when it changes.
class Tracer {
public:
  explicit Tracer(bool on) : on_(on) {}
  void operator()(const std::string& name) {
    if (!on_) return;
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const std::array<int, 4> r = {int(a.x), int(a.y), int(b.x - a.x), int(b.y - a.y)};
    auto& seen = rects()[name];
    if (seen == r) return;
    seen = r;
    std::fprintf(stdout, "glint view: widget %s %d %d %d %d\n", name.c_str(), r[0], r[1], r[2], r[3]);
    std::fflush(stdout);
  }

private:
  static std::map<std::string, std::array<int, 4>>& rects() {
    static std::map<std::string, std::array<int, 4>> r;
    return r;
  }
  bool on_;
};

constexpr ImGuiColorEditFlags kColor = ImGuiColorEditFlags_Float;

bool color(const char* label, glm::vec4& c) { return ImGui::ColorEdit4(label, glm::value_ptr(c), kColor); }

void lightControls(Light& l, std::size_t i, Tracer& trace) {
  const std::string n = "light" + std::to_string(i + 1) + ".";
  ImGui::Checkbox("enabled", &l.enabled);
  trace(n + "enabled");
  bool directional = l.position.w == 0.0f;
  ImGui::BeginDisabled(l.radius > 0.0f && !directional);  // an area light cannot be directional
  if (ImGui::Checkbox("directional (w = 0)", &directional)) {
    l.position.w = directional ? 0.0f : 1.0f;
    if (directional && glm::vec3(l.position) == glm::vec3(0.0f)) l.position.z = 1.0f;
  }
  ImGui::EndDisabled();
  ImGui::DragFloat4("position", glm::value_ptr(l.position), 0.05f);
  trace(n + "position");
  int frame = l.frame == LightFrame::World ? 1 : 0;
  if (ImGui::Combo("frame", &frame, "eye\0world\0")) l.frame = frame ? LightFrame::World : LightFrame::Eye;
  color("ambient", l.ambient);
  color("diffuse", l.diffuse);
  trace(n + "diffuse");
  color("specular", l.specular);
  if (!directional) {
    ImGui::DragFloat3("spot direction", glm::value_ptr(l.spotDirection), 0.02f);
    ImGui::DragFloat("spot exponent", &l.spotExponent, 0.25f, 0.0f, 128.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    bool spot = l.spotCutoff != 180.0f;
    if (ImGui::Checkbox("spot (cutoff < 180)", &spot)) l.spotCutoff = spot ? 45.0f : 180.0f;
    if (spot) ImGui::DragFloat("spot cutoff", &l.spotCutoff, 0.25f, 0.0f, 90.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::DragFloat3("attenuation", glm::value_ptr(l.attenuation), 0.005f, 0.0f, 100.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::TextDisabled("constant, linear, quadratic");
    // Light::range: 0 is unbounded; the window max(1 - (d/range)^4, 0)^2 ends the light there.
    ImGui::DragFloat("range", &l.range, 0.05f, 0.0f, 1e6f, l.range > 0.0f ? "%.2f" : "unbounded", ImGuiSliderFlags_AlwaysClamp);
    trace(n + "range");
  }
  // The radiance of GGX and the path backend: diffuse x intensity (over d^2 when positional).
  ImGui::DragFloat("intensity", &l.intensity, 0.05f, 0.0f, 1e6f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  trace(n + "intensity");
}

void materialControls(Material& m, Reflection sceneReflection, const std::string& n, Tracer& trace) {
  if (m.reflection.value_or(sceneReflection) == Reflection::Ggx) {
    // GGX reads the metallic-roughness values (docs/scene-format.md#ggx), not the GL terms.
    ImGui::TextDisabled("GGX (metallic-roughness)");
    PbrMaterial p = m.pbr.value_or(PbrMaterial{});
    bool changed = color("base colour", p.baseColor);
    trace(n + "base_color");
    changed |= ImGui::DragFloat("metallic", &p.metallic, 0.01f, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    trace(n + "metallic");
    changed |= ImGui::DragFloat("roughness", &p.roughness, 0.01f, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    trace(n + "roughness");
    changed |= ImGui::ColorEdit3("emissive", glm::value_ptr(p.emissive), kColor | ImGuiColorEditFlags_HDR);
    changed |= ImGui::DragFloat("ao", &p.ao, 0.01f, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    if (changed) m.pbr = p;
    return;
  }
  color("ambient", m.ambient);
  color("diffuse", m.diffuse);
  trace(n + "diffuse");
  color("specular", m.specular);
  color("emission", m.emission);
  ImGui::DragFloat("shininess", &m.shininess, 0.5f, 0.0f, 128.0f, "%.1f", ImGuiSliderFlags_AlwaysClamp);
  trace(n + "shininess");
}

void textTab(const std::string& text, bool& copy, bool& exportIt, const char* exportLabel, Tracer& trace, const char* name) {
  copy = ImGui::Button("Copy");
  trace(std::string(name) + ".copy");
  ImGui::SameLine();
  exportIt = ImGui::Button(exportLabel);
  trace(std::string(name) + ".export");
  ImGui::BeginChild("text", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
  ImGui::TextUnformatted(text.c_str(), text.c_str() + text.size());
  ImGui::EndChild();
}

}  // namespace

PanelActions drawPanel(Edits& e, const PanelInput& in) {
  PanelActions act;
  Tracer trace(in.traceWidgets);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(float(kPanelWidth), float(in.height)));
  ImGui::Begin("glint tutor", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushItemWidth(-110.0f);
  ImGui::BeginDisabled(!in.saveable);
  act.save = ImGui::Button("Save (Ctrl+S)");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!in.canUndo);
  act.undo = ImGui::Button("Undo");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!in.canRedo);
  act.redo = ImGui::Button("Redo");
  ImGui::EndDisabled();
  if (!in.status.empty()) ImGui::TextWrapped("%s", in.status.c_str());

  if (ImGui::BeginTabBar("tabs")) {
    const bool lightsTab = ImGui::BeginTabItem("Lights");
    trace("tab.lights");
    if (lightsTab) {
      if (e.lights.empty()) ImGui::TextDisabled("the scene has no lights");
      for (std::size_t i = 0; i < e.lights.size(); ++i) {
        ImGui::PushID(int(i));
        const std::string label = "Light " + std::to_string(i + 1) + " (GL_LIGHT" + std::to_string(i) + ")";
        if (ImGui::CollapsingHeader(label.c_str(), i == 0 ? ImGuiTreeNodeFlags_DefaultOpen : 0)) lightControls(e.lights[i], i, trace);
        ImGui::PopID();
      }
      ImGui::EndTabItem();
    }
    const bool materialsTab = ImGui::BeginTabItem("Materials");
    trace("tab.materials");
    if (materialsTab) {
      const auto& slots = *in.slots;
      if (slots.empty()) ImGui::TextDisabled("no object has a material of its own");
      for (std::size_t k = 0; k < slots.size() && k < e.materials.size(); ++k) {
        ImGui::PushID(int(k));
        const MaterialSlot& s = slots[k];
        const char* faces = s.front.empty() ? " - back" : s.back.empty() ? " - front" : "";
        const std::string label = s.label + faces;
        if (ImGui::CollapsingHeader(label.c_str(), k == 0 ? ImGuiTreeNodeFlags_DefaultOpen : 0))
          materialControls(e.materials[k], e.reflection, "material" + std::to_string(k + 1) + ".", trace);
        ImGui::PopID();
      }
      ImGui::EndTabItem();
    }
    const bool sceneTab = ImGui::BeginTabItem("Model");
    trace("tab.model");
    if (sceneTab) {
      if (in.gizmos) ImGui::Checkbox("light gizmos (over the picture)", in.gizmos);
      trace("model.gizmos");
      if (ViewState* v = in.view) {
        ImGui::Separator();
        ImGui::TextDisabled("teaching views (n, o, v)");
        ImGui::Checkbox("vertex normals", &v->vertexNormals);
        trace("model.vertex_normals");
        ImGui::SameLine();
        ImGui::Checkbox("face normals", &v->faceNormals);
        ImGui::Checkbox("wireframe over the picture", &v->wireOverlay);
        trace("model.wire_overlay");
        int term = v->term ? int(*v->term) + 1 : 0;
        if (ImGui::Combo("false colour", &term, "off\0n.L\0n.h\0attenuation\0spot\0"))
          v->term = term == 0 ? std::nullopt : std::optional<TermView>(TermView(term - 1));
        trace("model.false_colour");
        if (in.lights > 1) {
          int light = v->termLight + 1;
          if (ImGui::SliderInt("of light", &light, 1, in.lights, "%d", ImGuiSliderFlags_AlwaysClamp)) v->termLight = light - 1;
        }
      }
      ImGui::Separator();
      ImGui::TextDisabled("light model");
      color("global ambient", e.lightModel.ambient);
      ImGui::Checkbox("local viewer", &e.lightModel.localViewer);
      ImGui::Checkbox("two-sided", &e.lightModel.twoSide);
      bool separate = e.lightModel.colorControl == ColorControl::SeparateSpecular;
      if (ImGui::Checkbox("separate specular colour", &separate))
        e.lightModel.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
      ImGui::Separator();
      ImGui::TextDisabled("shading");
      int shading = int(e.shading);
      if (ImGui::Combo("shading", &shading, "flat\0gouraud\0phong\0")) e.shading = Shading(shading);
      trace("model.shading");
      int reflection = int(e.reflection);
      if (ImGui::Combo("reflection", &reflection, "blinn-phong\0phong\0ggx\0toon\0")) e.reflection = Reflection(reflection);
      ImGui::Separator();
      ImGui::TextDisabled("camera");
      ImGui::DragFloat3("eye", glm::value_ptr(e.camera.eye), 0.05f);
      ImGui::DragFloat3("center", glm::value_ptr(e.camera.center), 0.05f);
      ImGui::DragFloat3("up", glm::value_ptr(e.camera.up), 0.02f);
      if (e.camera.projection == Projection::Perspective)
        ImGui::DragFloat("fovy", &e.camera.fovy, 0.2f, 0.01f, 179.9f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
      ImGui::EndTabItem();
    }
    const bool glTab = ImGui::BeginTabItem("GL calls");
    trace("tab.glcalls");
    if (glTab) {
      textTab(in.glCalls(), act.copyGlCalls, act.exportGlCalls, "Export .gl.c (g)", trace, "glcalls");
      ImGui::EndTabItem();
    }
    const bool glslTab = ImGui::BeginTabItem("GLSL");
    trace("tab.glsl");
    if (glslTab) {
      textTab(in.glsl(), act.copyGlsl, act.exportGlsl, "Export .shaders/", trace, "glsl");
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::PopItemWidth();
  ImGui::End();
  clampEdits(e);
  return act;
}

}  // namespace glint::view
