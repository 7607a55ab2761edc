// `glint view`: a GLFW window drawing the scene through the gl backend's programs (gl::SceneDraw)
// into an FBO of the scene's image size, shown scaled to the window. Keys and mouse change the
// view (view_state.h); the scene file is reloaded when it changes.
#pragma once
#include <glint/io.h>
#include <glint/scene.h>

#include <filesystem>
#include <functional>
#include <string>

namespace glint::view {

struct ViewerOptions {
  std::filesystem::path scenePath;  // watched for changes, with the model files it imports; empty: none
  std::function<Scene(ImportReport*)> load;        // loads (and reloads) the scene, listing its model files
  std::filesystem::path screenshotDir = ".";       // 's' writes glint-view-NNNN.png here
};

// The window holds the tutor panel (tutor_panel.h, Tab hides it) left of the picture.
// Runs until the window is closed (or q / Esc). Prints on stdout, one line each and flushed:
// "glint view: picture X Y W H" (window pixels) whenever the picture's place changes; "saved PATH",
// "undo", "redo", "exported PATH", "copied ..." for the panel's actions; with GLINT_VIEW_TRACE_WIDGETS
// set, "widget NAME X Y W H" for the panel's controls (for the window tests); and
// "glint view: ready" after the first frame is shown, "glint view: screenshot PATH" for each
// screenshot, "glint view: reloaded PATH" after a reload (the scene file or a model file it imports changed); a failed reload prints the error on
// stderr and keeps the previous scene. Throws glint::Error (ErrorKind::Io) when no window with an
// OpenGL 3.3 core context can be opened (with GLFW's reason).
void runViewer(const ViewerOptions& options);

}  // namespace glint::view
