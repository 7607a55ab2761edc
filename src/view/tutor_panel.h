// The tutor's side panel of `glint view`, drawn with Dear ImGui into the current ImGui frame:
// tabs editing the lights, the materials and the rest of the lighting state (tutor.h's Edits),
// and the state as GL calls and as the generated GLSL. The viewer owns ImGui and the window.
#pragma once
#include "view/tutor.h"
#include "view/view_state.h"

#include <functional>
#include <string>

namespace glint::view {

constexpr int kPanelWidth = 340;      // window pixels, at the left of the picture
constexpr int kPanelMinHeight = 420;  // the window is at least this tall while the panel shows

// What the panel's buttons ask of the viewer this frame.
struct PanelActions {
  bool copyGlCalls = false, exportGlCalls = false, copyGlsl = false, exportGlsl = false;
  bool save = false, undo = false, redo = false;
};

struct PanelInput {
  const std::vector<MaterialSlot>* slots = nullptr;
  std::function<std::string()> glCalls;  // asked for only while its tab shows
  std::function<std::string()> glsl;
  bool saveable = false;
  bool canUndo = false, canRedo = false;
  std::string status;  // the last save's or export's outcome, shown at the bottom
  int height = kPanelMinHeight;
  // Prints "glint view: widget NAME X Y W H" (window pixels) for each named control whenever its
  // place changes, for the window tests to find them (GLINT_VIEW_TRACE_WIDGETS=1).
  bool traceWidgets = false;
  bool* gizmos = nullptr;  // the "light gizmos" checkbox's value (window only, never in screenshots)
  ViewState* view = nullptr;  // the teaching views' switches (the keys n, o, v)
  int lights = 0;             // the scene's lights, for the false colour's light
};

// Draws the panel at the window's left edge; edits `e` in place (within clampEdits' ranges).
PanelActions drawPanel(Edits& e, const PanelInput& in);

}  // namespace glint::view
