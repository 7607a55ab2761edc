// What the interactive viewer changes in a scene: the user's toggles of the lighting state, the
// camera orbit and zoom, and the objects' spin, applied to the scene as loaded from its file.
// Pure data and functions (no window, no GL), so every key's meaning is testable on its own.
#pragma once
#include <glint/explain.h>
#include <glint/scene.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace glint::view {

constexpr int kToggleLights = 8;          // keys 1..8: lights 0..7
constexpr float kDegreesPerPixel = 0.5f;  // orbit: mouse drag
constexpr float kZoomPerNotch = 0.9f;     // scroll: distance to the target times this per notch (in)
constexpr float kSpinStep = 5.0f;         // arrow keys: degrees per press
constexpr float kSpinRate = 30.0f;        // 'a': degrees per second about the camera's up axis

// Every toggle is an override of the file's value; unset means "as the file says". Overrides
// survive a live reload of the file; reset() drops them all.
struct ViewState {
  std::array<std::optional<bool>, kToggleLights> lightEnabled;
  std::optional<bool> flat;         // 'f': flat, else smooth
  std::optional<bool> perFragment;  // 'p': smooth is Phong (per fragment), else Gouraud
  std::optional<Reflection> reflection;  // 'b'
  std::optional<bool> localViewer;       // 'l'
  std::optional<bool> twoSide;           // 't'
  bool wireframe = false;                // 'w'
  bool animate = false;                  // 'a'
  bool help = false;                     // 'h'
  // The teaching views (drawn into the picture, screenshots included): normals as short lines
  // ('n' cycles vertex normals, face normals, both, none), the wireframe over the shaded picture
  // ('o'), and a term of one light per pixel in false colour instead of the picture ('v' cycles
  // n.L, n.h, attenuation, spot, none; termLight is the index into the scene's lights).
  bool vertexNormals = false, faceNormals = false, wireOverlay = false;
  std::optional<TermView> term;
  int termLight = 0;
  // The camera orbits its target (Camera::center): yaw about the camera's up vector, then pitch
  // (elevation, degrees, positive: from above) about its right vector; zoom scales the distance
  // (the orthographic window for an orthographic camera).
  float orbitYaw = 0.0f, orbitPitch = 0.0f, zoom = 1.0f;
  // Objects spin about the target: yaw about the file camera's up vector, pitch about its right
  // vector (arrow keys, 'a').
  float spinYaw = 0.0f, spinPitch = 0.0f;
};

// The scene the viewer draws: `file` with every override, orbit and spin of `v` applied.
Scene applyView(const Scene& file, const ViewState& v);

// Key actions; each changes `v` as its key does, judged against the file's values.
void toggleLight(ViewState& v, const Scene& file, int index);  // index >= lights: no change
void toggleFlat(ViewState& v, const Scene& file);
void togglePerFragment(ViewState& v, const Scene& file);  // also leaves flat shading
void toggleReflection(ViewState& v, const Scene& file);
void toggleLocalViewer(ViewState& v, const Scene& file);
void toggleTwoSide(ViewState& v, const Scene& file);
void reset(ViewState& v);

// Orbit by a mouse drag of (dx, dy) window pixels from the state `start` (taken at the press):
// dragging right turns the scene right (the camera moves left), dragging down shows it from
// above. Pitch is kept within 89 degrees of the poles of the camera's up axis.
void orbit(ViewState& v, const ViewState& start, const Scene& file, double dx, double dy);
void zoom(ViewState& v, double notches);  // scroll: positive is in (closer); 0.05x .. 20x

void cycleNormals(ViewState& v);  // 'n'
void cycleTerm(ViewState& v);     // 'v'

// The teaching views' lines in world space, two points per segment: each vertex's normal from the
// vertex (the object's normal matrix applied, unit length, times `length`), each triangle's face
// normal from its centroid (the counter-clockwise front's side), and each triangle's three edges.
struct TeachingLines {
  std::vector<glm::vec3> vertexNormals, faceNormals, edges;
};
TeachingLines teachingLines(const Scene& scene, bool vertexNormals, bool faceNormals, bool edges, float length);
// The normals' length: 4% of the scene's bounding sphere's radius (1 without triangles).
float normalLength(const Scene& scene);

// The light gizmos (drawn over the picture; a marker dragged moves its light). `PictureRect` is
// where the picture is in the window: left, top, width, height in pixels, y down.
struct PictureRect {
  float x = 0, y = 0, w = 1, h = 1;
};
// Where light `index`'s marker is: a positional light's eye position projected (nullopt when it is
// not in front of the eye), a directional light's at the picture's centre plus (d.x, -d.y) times
// 40% of the smaller side, d its unit direction in eye space (so the centre is a light from the
// eye's direction; the rim, from the side).
std::optional<glm::vec2> lightMarker(const Scene& drawn, std::size_t index, const PictureRect& r);
// Light `index` moved so that its marker is at `pointer`, in its own frame (eye or world, through
// its transform): a positional light keeps its eye-space depth (and its w); a directional one
// takes the direction under the pointer on that disc (clamped to its rim), on the side of the
// eye it was on. A light whose marker is not shown is returned as it is.
Light dragLight(const Scene& drawn, std::size_t index, const PictureRect& r, glm::vec2 pointer);

// The shading every object gets once 'f' or 'p' has been pressed (the file's otherwise).
Shading effectiveShading(const ViewState& v, const Scene& file);

// One line for the window title and the help overlay: "gouraud, blinn-phong, infinite viewer,
// one-sided, lights 1 2 -3".
std::string describe(const ViewState& v, const Scene& file);

// The help overlay's text, one key per line.
const char* helpText();

}  // namespace glint::view
