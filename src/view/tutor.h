// The lighting tutor's model (issue 16 §1, after Nate Robins' lightposition and lightmaterial
// tutors): the part of a scene the side panel of `glint view` edits, its undo history, the scene
// file patched with the edits, and the edited state as the OpenGL calls that set it. Pure data
// and functions (no window, no GL, no ImGui), unit-tested in tests/view/tutor_test.cpp.
#pragma once
#include <glint/scene.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace glint::view {

using Document = nlohmann::ordered_json;

// A material the panel edits: one place in the scene file (a named material shared by every
// object naming it, or an object's inline "material" / "back_material", possibly absent: the
// default material) and the scene objects whose front or back faces it lights.
struct MaterialSlot {
  std::string label;    // "shiny", "object 2 (torus)", "object 2 (torus) back"
  std::string pointer;  // JSON pointer into the file: /materials/shiny, /objects/2/back_material; empty: none
  std::vector<std::size_t> front, back;  // indices into Scene::objects
};

// Every value the panel edits. The lights are whole copies (the panel changes only the GL terms,
// the frame and enabled); the materials follow MaterialSlot's order.
struct Edits {
  std::vector<Light> lights;
  std::vector<Material> materials;
  LightModel lightModel;
  Shading shading = Shading::Gouraud;
  Reflection reflection = Reflection::BlinnPhong;
  Camera camera;
};

bool sameEdits(const Edits& a, const Edits& b);

// The editable materials of `file` (as loaded from `doc`; no document: one slot per object, not
// saveable). Objects lit by their mesh's own materials, and model files' objects without a
// "material" of the file's, have none.
std::vector<MaterialSlot> materialSlots(const Scene& file, const Document* doc);

// The scene's values of everything the panel edits.
Edits editsOf(const Scene& file, const std::vector<MaterialSlot>& slots);

// `file` with `e` applied: what the viewer draws (before its view toggles) and what loading the
// saved file gives.
Scene applyEdits(const Scene& file, const std::vector<MaterialSlot>& slots, const Edits& e);

// Writes into `doc` each value of `now` that differs from `was` (the values as loaded), at its
// place in the scene format; nothing else of the document changes. A camera with "fit" loses it
// once its eye, centre, up or fovy is edited (fitting would move it again).
void patchDocument(Document& doc, const std::vector<MaterialSlot>& slots, const Edits& was, const Edits& now);

// The document as a scene file: two-space indentation, arrays of numbers (and other scalars) on
// one line, keys in the document's order, a final newline.
std::string sceneText(const Document& doc);

// A float as C source: the shortest text that reads back as the same float, with a decimal
// point and an f suffix ("0.8f", "1.0f", "-2.5e-05f").
std::string cFloat(float v);

// The scene's lighting state as the OpenGL 2.1 calls that set it, in C: glShadeModel,
// glLightModel*, the camera (gluPerspective / glOrtho, gluLookAt), each light's glLightfv /
// glLightf (position set in its frame), and each lit object's glMaterialfv (GL_FRONT_AND_BACK,
// or GL_FRONT and GL_BACK when it has a back material). `name` goes into the header comment.
std::string glCallsText(const Scene& scene, const std::string& name);

// Undo and redo, one entry per finished edit (a whole drag).
struct History {
  std::vector<Edits> undo, redo;
  void record(const Edits& before) {
    undo.push_back(before);
    redo.clear();
  }
  // Steps `current` back (forward); false when there is nothing to step to.
  bool stepBack(Edits& current);
  bool stepForward(Edits& current);
};

// Edits within the scene format's ranges: colours' components as given (the format takes any
// value for lights and materials), shininess and spot exponent in [0, 128], spot cutoff in
// [0, 90] or 180, attenuation >= 0 and not all zero, a directional light's direction non-zero,
// a spot direction non-zero, fovy in (0, 180).
void clampEdits(Edits& e);

}  // namespace glint::view
