// `glint view` in a real window on an Xvfb server of the test's own: keys and mouse through the
// XTEST extension, screenshots (and the window's own pixels) compared with the gl backend
// rendering the scene as each key defines it — the expected scenes are written out by hand here,
// not derived from the viewer's code.
#include "x11_session.h"

#include "../gl/gl_test_util.h"
#include "../test_util.h"
#include "view/view_state.h"

#include <glint/compare.h>
#include <glint/explain.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace glint {
namespace {

namespace fs = std::filesystem;
using namespace viewtest;

// Two lights (a positional one fixed in the world, a directional one in eye space), a shiny
// material so that the reflection model and the viewer model show, and a tilted torus beside a
// cube so that no turn maps the scene onto itself.
constexpr const char* kScene = R"({
  "image": {"width": 200, "height": 150, "background": [0.1, 0.1, 0.15, 1]},
  "camera": {"eye": [0, 0, 6], "center": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
  "lights": [
    {"position": [2, 3, 4, 1], "frame": "world", "diffuse": [1, 0.9, 0.8, 1]},
    {"position": [-1, 0.5, 1, 0], "diffuse": [0.3, 0.4, 0.9, 1], "specular": [0.5, 0.5, 1, 1]}
  ],
  "materials": {
    "shiny": {"ambient": [0.2, 0.1, 0.1, 1], "diffuse": [0.8, 0.3, 0.2, 1], "specular": [0.9, 0.9, 0.9, 1], "shininess": 30}
  },
  "objects": [
    {"shape": {"type": "torus", "major_radius": 1.2, "minor_radius": 0.45, "wraps": 24, "segments": 16},
     "material": "shiny", "transform": [{"rotate": [40, 1, 0, 0]}]},
    {"shape": {"type": "cube", "size": 0.8}, "material": "shiny",
     "transform": [{"translate": [1.9, 0.6, 0]}, {"rotate": [25, 0, 1, 1]}]}
  ]
})";

Image screenshot(XClient& x, ViewerProcess& viewer) {
  x.key("s");
  const std::string line = viewer.waitLine("glint view: screenshot ", 20s);
  return readPng(line.substr(std::string("glint view: screenshot ").size()));
}

// A rectangle in window pixels, as the viewer's "glint view: picture" and "widget" lines give it.
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

Rect rectOf(const std::string& numbers) {
  Rect r;
  if (std::sscanf(numbers.c_str(), "%d %d %d %d", &r.x, &r.y, &r.w, &r.h) != 4) throw std::runtime_error("not a rectangle: " + numbers);
  return r;
}

Image crop(const Image& img, const Rect& r) {
  Image out;
  out.width = r.w;
  out.height = r.h;
  out.rgba.resize(std::size_t(r.w) * std::size_t(r.h) * 4);
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x)
      if (r.x + x < img.width && r.y + y < img.height) std::memcpy(&out.rgba[(std::size_t(y) * r.w + x) * 4], img.pixel(r.x + x, r.y + y), 4);
  return out;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

::testing::AssertionResult sameBytes(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    return ::testing::AssertionFailure() << a.width << "x" << a.height << " vs " << b.width << "x" << b.height;
  const ImageDiff d = compareImages(a, b, 0);
  if (d.pixelsOver == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << d.pixelsOver << " pixels differ, max " << d.maxAbs << "/255";
}

// RGB only: the window has no alpha.
::testing::AssertionResult sameRgb(Image a, Image b) {
  for (Image* img : {&a, &b})
    for (std::size_t i = 3; i < img->rgba.size(); i += 4) img->rgba[i] = 255;
  return sameBytes(a, b);
}

class ViewerWindow : public ::testing::Test {
protected:
  void SetUp() override {
    dir = testing::freshDir();
    scenePath = dir / "scene.json";
    testing::writeFile(scenePath, kScene);
    shots = dir / "shots";
    fs::create_directories(shots);
    try {
      xvfb = std::make_unique<Xvfb>(640, 480, dir / "xvfb.log");
      x = std::make_unique<XClient>(xvfb->display());
    } catch (const std::exception& e) {
      FAIL() << e.what();
    }
  }

  Scene fileScene() const { return loadScene(scenePath.string()); }

  void start() {
    viewer = std::make_unique<ViewerProcess>(
        xvfb->display(), std::vector<std::string>{scenePath.string(), "--screenshot-dir", shots.string()}, dir / "stderr.txt");
    readUntil("glint view: ready", 60s);
    window = x->findWindow("glint view", 10s);
    // Keyboard focus follows the pointer without a window manager: keep it over the picture
    // (right of the panel).
    x->moveTo(window.x + picture.x + picture.w / 2, window.y + picture.y + picture.h / 2);
    x->sync();
  }

  // Reads the viewer's lines up to one starting with `prefix`, noting the picture's place and
  // the panel's controls on the way.
  std::string readUntil(const std::string& prefix, std::chrono::milliseconds timeout) {
    for (;;) {
      const std::string line = viewer->waitLine("glint view: ", timeout);
      const std::string rest = line.substr(std::string("glint view: ").size());
      if (rest.rfind("picture ", 0) == 0) picture = rectOf(rest.substr(8));
      if (rest.rfind("widget ", 0) == 0) {
        const std::size_t space = rest.find(' ', 7);
        widgets[rest.substr(7, space - 7)] = rectOf(rest.substr(space + 1));
      }
      if (line.rfind(prefix, 0) == 0) return line;
    }
  }

  // A click 8 pixels into a panel control (or any window rectangle), at its middle height.
  void click(const Rect& r) {
    x->moveTo(window.x + r.x + 8, window.y + r.y + r.h / 2);
    std::this_thread::sleep_for(150ms);
    x->button(1, true);
    std::this_thread::sleep_for(80ms);
    x->button(1, false);
    std::this_thread::sleep_for(150ms);
  }

  // A panel control's rectangle in window pixels (waiting for the viewer to draw it).
  Rect widget(const std::string& name) {
    if (!widgets.count(name)) readUntil("glint view: widget " + name + " ", 20s);
    return widgets.at(name);
  }

  // The picture part of the window's pixels once it equals `expected` (the swap may land a
  // moment after the viewer's report); the last capture otherwise.
  Image windowShowing(const Image& expected) {
    Image shown;
    for (int i = 0; i < 100; ++i) {
      shown = crop(x->capture(window), picture);
      if (sameRgb(shown, expected)) break;
      std::this_thread::sleep_for(20ms);
    }
    return shown;
  }

  fs::path dir, scenePath, shots;
  std::unique_ptr<Xvfb> xvfb;
  std::unique_ptr<XClient> x;
  std::unique_ptr<ViewerProcess> viewer;
  XClient::Window window;
  Rect picture;
  std::map<std::string, Rect> widgets;
};

TEST_F(ViewerWindow, ShowsTheGlBackendsImageAndScreenshotsIt) {
  start();
  const Image expected = renderGl(fileScene());
  EXPECT_EQ(picture.w, 200);
  EXPECT_EQ(picture.h, 150);
  EXPECT_EQ(window.width, 340 + 200) << "the panel, then the picture";
  EXPECT_TRUE(sameRgb(windowShowing(expected), expected)) << "the window shows the gl backend's image 1:1";
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), expected));
  EXPECT_TRUE(fs::exists(shots / "glint-view-0001.png"));
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

TEST_F(ViewerWindow, DrawsTheScenesOutlineAsTheGlBackend) {
  // render.outline drawn by the viewer as `glint render --backend gl` draws it, after keys too; the
  // wireframe view leaves it out.
  std::string text = kScene;
  text.replace(text.find("\"camera\""), 0, "\"render\": {\"outline\": {\"width\": 2, \"color\": [1, 1, 0.2]}},\n  ");
  testing::writeFile(scenePath, text);
  start();
  const Scene file = fileScene();
  ASSERT_TRUE(file.render.outline.has_value());
  const Image expected = renderGl(file);
  Scene plain = file;
  plain.render.outline.reset();
  EXPECT_FALSE(sameBytes(expected, renderGl(plain))) << "the outline shows";
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), expected));
  x->key("p");
  Scene phong = file;
  phong.render.shading = Shading::Phong;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(phong))) << "p";
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

TEST_F(ViewerWindow, LightingKeysMatchTheGlBackend) {
  start();
  const Scene file = fileScene();

  // 1: light 1 off; p: per-fragment Phong.
  x->key("1");
  x->key("p");
  Scene expected = file;
  expected.lights[0].enabled = false;
  expected.render.shading = Shading::Phong;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "1 p";

  // b: Phong reflection; l: local viewer; t: two-sided; 1 again: light 1 back on; 2: light 2 off.
  for (const char* k : {"b", "l", "t", "1", "2"}) x->key(k);
  expected.lights[0].enabled = true;
  expected.lights[1].enabled = false;
  expected.render.reflection = Reflection::Phong;
  expected.lightModel.localViewer = true;
  expected.lightModel.twoSide = true;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "b l t 1 2";
  EXPECT_NE(x->windowName(window.id).find("phong reflection, local viewer, two-sided, lights 1 -2"), std::string::npos)
      << x->windowName(window.id);

  // f: flat; f again: smooth (still per-fragment); p: Gouraud.
  x->key("f");
  expected.render.shading = Shading::Flat;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "f";
  x->key("f");
  expected.render.shading = Shading::Phong;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "f f";
  x->key("p");
  expected.render.shading = Shading::Gouraud;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "p";

  // r: back to the file.
  x->key("r");
  const Image original = renderGl(file);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "r";
  EXPECT_TRUE(sameRgb(windowShowing(original), original));
}

TEST_F(ViewerWindow, MouseOrbitZoomAndArrowSpinMatchTheirScenes) {
  start();
  const Scene file = fileScene();
  const int cx = window.x + picture.x + picture.w / 2, cy = window.y + picture.y + picture.h / 2;

  // A drag 180 pixels to the right at 0.5 degrees per pixel: the camera goes a quarter turn
  // left around the target, from (0, 0, 6) to (-6, 0, 0).
  x->moveTo(cx - 90, cy);
  x->button(1, true);
  for (int dx = -80; dx <= 90; dx += 10) x->moveTo(cx + dx, cy);
  x->button(1, false);
  Scene expected = file;
  expected.camera.eye = glm::vec3(-6.0f, 0.0f, 0.0f);
  EXPECT_TRUE(gltest::expectAgree(screenshot(*x, *viewer), renderGl(expected), "orbit", "viewer", "gl"));

  // r, then one wheel notch in: 0.9 of the distance.
  x->moveTo(cx, cy);
  x->key("r");
  x->button(4, true);
  x->button(4, false);
  expected = file;
  expected.camera.eye = glm::vec3(0.0f, 0.0f, 6.0f * 0.9f);
  EXPECT_TRUE(gltest::expectAgree(screenshot(*x, *viewer), renderGl(expected), "zoom", "viewer", "gl"));

  // r, then Right 18 times at 5 degrees: the objects a quarter turn about the up axis.
  x->key("r");
  for (int i = 0; i < 18; ++i) x->key("Right");
  expected = file;
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 1, 0));
  for (Object& o : expected.objects) o.worldFromObject = turn * o.worldFromObject;
  EXPECT_TRUE(gltest::expectAgree(screenshot(*x, *viewer), renderGl(expected), "spin", "viewer", "gl"));

  // Up 18 times on top: then a quarter turn about the camera's right axis, the front going up.
  for (int i = 0; i < 18; ++i) x->key("Up");
  const glm::mat4 tip = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0));
  for (Object& o : expected.objects) o.worldFromObject = turn * tip * glm::inverse(turn) * o.worldFromObject;
  EXPECT_TRUE(gltest::expectAgree(screenshot(*x, *viewer), renderGl(expected), "spin+tip", "viewer", "gl"));
}

TEST_F(ViewerWindow, WireframeAnimationAndHelpChangeTheView) {
  start();
  const Scene file = fileScene();
  const Image filled = renderGl(file);
  const std::uint8_t* bg = filled.pixel(0, 0);
  auto covered = [&](const Image& img) {
    long n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (std::memcmp(img.pixel(x, y), bg, 3) != 0) ++n;
    return n;
  };

  x->key("w");
  const Image wire = screenshot(*x, *viewer);
  EXPECT_GT(covered(wire), 200) << "the edges are drawn";
  EXPECT_LT(covered(wire), covered(filled) * 3 / 4) << "wireframe leaves the triangles' insides empty";
  x->key("w");
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), filled)) << "w twice";

  // h: the help is drawn over the window, never into screenshots.
  x->key("h");
  Image shown = filled;
  for (int i = 0; i < 100 && sameRgb(shown, filled); ++i) {
    std::this_thread::sleep_for(20ms);
    shown = crop(x->capture(window), picture);
  }
  EXPECT_FALSE(sameRgb(shown, filled)) << "the help overlay is on screen";
  writePng((dir / "window_with_help.png").string(), shown);  // for a look by eye
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), filled)) << "the screenshot has no overlay";
  x->key("h");
  EXPECT_TRUE(sameRgb(windowShowing(filled), filled)) << "h again hides it";

  // a: the objects turn while it is on, and stay where they are when it is off.
  x->key("a");
  std::this_thread::sleep_for(500ms);
  x->key("a");
  const Image turned = screenshot(*x, *viewer);
  EXPECT_FALSE(sameBytes(turned, filled)) << "animation turned the objects";
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), turned)) << "and stopped";
}

TEST_F(ViewerWindow, ReloadsTheSceneFileWhenItChanges) {
  start();
  // A changed material and a third light, written as editors do (a new file renamed over it).
  std::string text = kScene;
  const std::string from = "\"diffuse\": [0.8, 0.3, 0.2, 1]", to = "\"diffuse\": [0.2, 0.7, 0.3, 1]";
  text.replace(text.find(from), from.size(), to);
  testing::writeFile(dir / "next.json", text);
  fs::rename(dir / "next.json", scenePath);
  viewer->waitLine("glint view: reloaded ", 20s);
  const Image reloaded = renderGl(fileScene());
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), reloaded));

  // A broken file: one error line on stderr naming the file, the last good scene stays.
  testing::writeFile(dir / "next.json", "{\"image\": {\"width\": -3}}");
  fs::rename(dir / "next.json", scenePath);
  std::string err;
  for (int i = 0; i < 200 && err.find("error") == std::string::npos; ++i) {
    std::this_thread::sleep_for(25ms);
    err = viewer->stderrText();
  }
  EXPECT_NE(err.find("glint: error: "), std::string::npos) << err;
  EXPECT_NE(err.find("scene.json"), std::string::npos) << err;
  EXPECT_NE(err.find("width"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), reloaded)) << "the last good scene is still shown";
  EXPECT_NE(x->windowName(window.id).find("(reload failed)"), std::string::npos) << x->windowName(window.id);

  // Toggles survive a reload; fixed file again.
  x->key("1");
  testing::writeFile(dir / "next.json", kScene);
  fs::rename(dir / "next.json", scenePath);
  viewer->waitLine("glint view: reloaded ", 20s);
  Scene expected = fileScene();
  expected.lights[0].enabled = false;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected)));
  x->key("q");
  EXPECT_EQ(viewer->wait(20s), 0);
}

TEST_F(ViewerWindow, DefaultSceneLargerThanTheScreenIsShownScaled) {
  // No scene file: the embedded default scene, whose image is larger than this 640x480 screen.
  viewer = std::make_unique<ViewerProcess>(xvfb->display(), std::vector<std::string>{"--screenshot-dir", shots.string()},
                                           dir / "stderr.txt");
  readUntil("glint view: ready", 60s);
  window = x->findWindow("glint view - default scene", 10s);
  const Scene scene = defaultScene();
  EXPECT_LE(window.width, 640);
  EXPECT_LE(window.height, 480);
  EXPECT_NEAR(double(picture.w) / picture.h, double(scene.image.width) / scene.image.height, 0.02);
  x->moveTo(window.x + picture.x + picture.w / 2, window.y + picture.y + picture.h / 2);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(scene))) << "screenshots keep the image size";
  x->key("q");
  EXPECT_EQ(viewer->wait(20s), 0);
}

TEST_F(ViewerWindow, ReloadsWhenAModelFileItImportsChanges) {
  // A scene drawing an OBJ beside the file: editing the OBJ alone reloads it.
  const char* tetra = "v 0 1 0\nv -1 -0.6 0.6\nv 1 -0.6 0.6\nv 0 -0.6 -1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";
  const char* square = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";
  testing::writeFile(dir / "model.obj", tetra);
  testing::writeFile(scenePath, R"({
    "image": {"width": 120, "height": 90},
    "lights": [{"position": [1, 2, 3, 0]}],
    "objects": [{"shape": {"type": "mesh", "path": "model.obj", "normals": "face"},
                 "material": {"diffuse": [0.9, 0.6, 0.2, 1]}, "transform": [{"rotate": [20, 1, 1, 0]}]}]
  })");
  start();
  const Image tetrahedron = renderGl(fileScene());
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), tetrahedron));
  testing::writeFile(dir / "next.obj", square);
  fs::rename(dir / "next.obj", dir / "model.obj");
  viewer->waitLine("glint view: reloaded ", 20s);
  const Image quad = renderGl(fileScene());
  EXPECT_FALSE(sameBytes(quad, tetrahedron)) << "the model's change shows";
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), quad));
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0);
}

// A press, a slow drag (the panel reads the mouse once a frame) and a release, in root pixels.
void drag(XClient& x, int fromX, int fromY, int dx, int steps) {
  x.moveTo(fromX, fromY);
  std::this_thread::sleep_for(150ms);
  x.button(1, true);
  std::this_thread::sleep_for(150ms);
  for (int i = 1; i <= steps; ++i) {
    x.moveTo(fromX + dx * i / steps, fromY);
    std::this_thread::sleep_for(40ms);
  }
  std::this_thread::sleep_for(150ms);
  x.button(1, false);
  std::this_thread::sleep_for(300ms);  // the drag's end: one undo step
}

TEST_F(ViewerWindow, PanelDragSavesUndoesAndHides) {
  start();
  const Scene file = fileScene();
  const Image original = renderGl(file);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original));
  writePng((dir / "window_with_panel.png").string(), x->capture(window));  // for a look by eye

  // Light 1's diffuse red (1): its field is the colour editor's first, dragged 60 pixels left.
  const Rect d = widget("light1.diffuse");
  drag(*x, window.x + d.x + 15, window.y + d.y + d.h / 2, -60, 12);
  const Image edited = screenshot(*x, *viewer);
  EXPECT_FALSE(sameBytes(edited, original)) << "the drag changed the light";

  // Ctrl+S: the file gets the new red and nothing else changes; its render is the viewer's.
  x->chord("Control_L", "s");
  viewer->waitLine("glint view: saved ", 20s);
  const Scene saved = fileScene();
  EXPECT_LT(saved.lights[0].diffuse.r, 1.0f);
  EXPECT_GT(saved.lights[0].diffuse.r, 0.5f);
  EXPECT_EQ(saved.lights[0].diffuse.g, 0.9f);
  EXPECT_EQ(saved.lights[0].diffuse.b, 0.8f);
  EXPECT_TRUE(sameBytes(edited, renderGl(saved))) << "the saved file renders as the viewer showed it";
  // The text: the original document with that one value replaced, keys in their order.
  nlohmann::ordered_json want = nlohmann::ordered_json::parse(kScene);
  want["lights"][0]["diffuse"][0] = nlohmann::ordered_json::parse(readText(scenePath))["lights"][0]["diffuse"][0];
  EXPECT_EQ(nlohmann::ordered_json::parse(readText(scenePath)).dump(), want.dump());
  EXPECT_NE(readText(scenePath).find("\"diffuse\": [0.3, 0.4, 0.9, 1]"), std::string::npos) << "arrays stay on one line";

  // Ctrl+Z: back to the original picture; Ctrl+Y: the edit again; Ctrl+Shift+Z after Ctrl+Z too.
  x->chord("Control_L", "z");
  viewer->waitLine("glint view: undo", 20s);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "undo";
  x->chord("Control_L", "y");
  viewer->waitLine("glint view: redo", 20s);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), edited)) << "redo";
  x->chord("Control_L", "z");
  viewer->waitLine("glint view: undo", 20s);

  // Tab: the panel goes, the window is the picture alone (the unedited render again).
  x->key("Tab");
  readUntil("glint view: picture 0 0 200 150", 20s);
  for (int i = 0; i < 100 && (window.width != 200 || window.height != 150); ++i) {
    std::this_thread::sleep_for(20ms);
    window = x->findWindow("glint view", 10s);
  }
  EXPECT_EQ(window.width, 200);
  EXPECT_EQ(window.height, 150);
  EXPECT_TRUE(sameRgb(windowShowing(original), original)) << "the window without the panel";
  // g: the GL calls beside the scene file.
  x->key("g");
  viewer->waitLine("glint view: exported ", 20s);
  const std::string calls = readText(dir / "scene.gl.c");
  EXPECT_NE(calls.find("glLightfv(GL_LIGHT1, GL_DIFFUSE, (GLfloat[]){0.3f, 0.4f, 0.9f, 1.0f});"), std::string::npos) << calls;
  EXPECT_NE(calls.find("glMaterialfv(GL_FRONT_AND_BACK, GL_SHININESS, (GLfloat[]){30.0f});"), std::string::npos) << calls;
  x->key("1");  // the keys still work
  Scene lightOff = file;
  lightOff.lights[0].enabled = false;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(lightOff)));
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

TEST_F(ViewerWindow, TypingIntoThePanelLeavesTheViewersKeysAlone) {
  start();
  const Scene file = fileScene();
  const Rect tab = widget("tab.materials");
  x->moveTo(window.x + tab.x + tab.w / 2, window.y + tab.y + tab.h / 2);
  std::this_thread::sleep_for(150ms);
  x->button(1, true);
  std::this_thread::sleep_for(80ms);
  x->button(1, false);
  const Rect f = widget("material1.shininess");
  // A double click makes the drag field a text field: "1", "2" and Return type 12 into it
  // (not light 1's or light 2's toggle).
  x->moveTo(window.x + f.x + f.w / 3, window.y + f.y + f.h / 2);
  std::this_thread::sleep_for(150ms);
  for (int i = 0; i < 2; ++i) {
    x->button(1, true);
    std::this_thread::sleep_for(40ms);
    x->button(1, false);
    std::this_thread::sleep_for(40ms);
  }
  std::this_thread::sleep_for(200ms);
  x->key("1");
  x->key("2");
  std::this_thread::sleep_for(100ms);
  x->key("Return");
  std::this_thread::sleep_for(300ms);
  Scene expected = file;
  for (Object& o : expected.objects) o.material.shininess = 12.0f;
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(expected))) << "shininess 12, both lights on";
  x->chord("Control_L", "s");
  viewer->waitLine("glint view: saved ", 20s);
  EXPECT_EQ(fileScene().objects[0].material.shininess, 12.0f);
  EXPECT_NE(readText(scenePath).find("\"shininess\": 12"), std::string::npos) << readText(scenePath);
  x->key("q");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

TEST_F(ViewerWindow, LightGizmosShowInTheWindowButNotInScreenshots) {
  start();
  const Image original = renderGl(fileScene());
  click(widget("tab.model"));
  click(widget("model.gizmos"));
  Image shown = original;
  for (int i = 0; i < 100 && sameRgb(shown, original); ++i) {
    std::this_thread::sleep_for(20ms);
    shown = crop(x->capture(window), picture);
  }
  EXPECT_FALSE(sameRgb(shown, original)) << "the gizmos are drawn over the picture";
  writePng((dir / "window_with_gizmos.png").string(), x->capture(window));  // for a look by eye
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "and never into screenshots";
}

// A click on the picture explains the pixel under the pointer (docs/explain.md): the viewer says
// the pixel it drew and the raster backend's, which must be the gl and raster renders' pixels of
// the scene as shown; after a key changes the scene the same pixel is explained again.
TEST_F(ViewerWindow, ClickExplainsThePixelAndFollowsChanges) {
  start();
  Scene expected = fileScene();
  const int px = 59, py = 75;  // on the torus's left side
  x->moveTo(window.x + picture.x + px, window.y + picture.y + py);
  std::this_thread::sleep_for(150ms);
  x->button(1, true);
  std::this_thread::sleep_for(80ms);
  x->button(1, false);
  auto expectExplained = [&](const std::string& line, const Scene& scene, const char* what) {
    int ex = -1, ey = -1, gl[4], ra[4];
    ASSERT_EQ(std::sscanf(line.c_str(), "glint view: explain %d %d gl %d %d %d %d raster %d %d %d %d", &ex, &ey, &gl[0], &gl[1],
                          &gl[2], &gl[3], &ra[0], &ra[1], &ra[2], &ra[3]),
              10)
        << line;
    EXPECT_EQ(ex, px) << what;
    EXPECT_EQ(ey, py) << what;
    const Image glImage = renderGl(scene), rasterImage = rasterize(scene);
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(gl[c], int(glImage.pixel(px, py)[c])) << what << " channel " << c;
      EXPECT_EQ(ra[c], int(rasterImage.pixel(px, py)[c])) << what << " channel " << c;
    }
    EXPECT_NE(std::memcmp(rasterImage.pixel(px, py), rasterImage.pixel(0, 0), 4), 0) << what << ": on the torus, not the background";
  };
  expectExplained(readUntil("glint view: explain ", 20s), expected, "click");
  // The explanation is drawn beside the pixel (in the window, not in screenshots).
  const Image original = renderGl(expected);
  Image shown = original;
  for (int i = 0; i < 100 && sameRgb(shown, original); ++i) {
    std::this_thread::sleep_for(20ms);
    shown = crop(x->capture(window), picture);
  }
  EXPECT_FALSE(sameRgb(shown, original)) << "the explanation shows over the picture";
  writePng((dir / "window_with_explanation.png").string(), x->capture(window));  // for a look by eye
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "and never in screenshots";
  x->key("p");  // per-fragment Phong: the same pixel explained again
  expected.render.shading = Shading::Phong;
  expectExplained(readUntil("glint view: explain ", 20s), expected, "after p");
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

// The teaching views (keys v, n, o): the false colours are termImage's of the scene as shown,
// byte for byte; the normals and the wireframe overlay draw their colours over the picture.
TEST_F(ViewerWindow, TeachingViewsKeys) {
  start();
  const Scene file = fileScene();
  const Image original = renderGl(file);
  x->key("v");
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), termImage(file, TermView::NDotL, 0))) << "v: n.L of light 1";
  x->key("v");
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), termImage(file, TermView::NDotH, 0))) << "v v: n.h";
  for (int i = 0; i < 3; ++i) x->key("v");  // attenuation, spot, off
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "five presses: the picture again";
  auto count = [](const Image& img, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    int n = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += img.rgba[i] == r && img.rgba[i + 1] == g && img.rgba[i + 2] == b;
    return n;
  };
  x->key("n");  // vertex normals, cyan
  const Image normals = screenshot(*x, *viewer);
  EXPECT_GT(count(normals, 0, 255, 255), 100);
  EXPECT_EQ(count(original, 0, 255, 255), 0);
  x->key("n");  // face normals, magenta
  const Image faces = screenshot(*x, *viewer);
  EXPECT_GT(count(faces, 255, 0, 255), 50);
  EXPECT_EQ(count(faces, 0, 255, 255), 0);
  x->key("n");
  x->key("n");  // none
  x->key("o");  // the wireframe over the shaded picture: grey 0.85 edges, the shading between them
  const Image wire = screenshot(*x, *viewer);
  EXPECT_GT(count(wire, 217, 217, 217), 300);
  int shadedKept = 0;
  for (std::size_t i = 0; i < wire.rgba.size(); i += 4) shadedKept += std::memcmp(&wire.rgba[i], &original.rgba[i], 4) == 0;
  EXPECT_GT(shadedKept, int(wire.rgba.size() / 4) / 2) << "most pixels are the shaded picture's";
  writePng((dir / "teaching_wire.png").string(), wire);
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

// Dragging a light's gizmo moves the light in its own frame: light 2 (directional, eye frame) is
// dragged from its marker; the saved file holds dragLight's position for the pointer's end, the
// viewer shows its render, and one undo brings the original back.
TEST_F(ViewerWindow, DraggingAGizmoMovesItsLight) {
  start();
  const Scene file = fileScene();
  const Image original = renderGl(file);
  click(widget("tab.model"));
  click(widget("model.gizmos"));
  const view::PictureRect rect{float(picture.x), float(picture.y), float(picture.w), float(picture.h)};
  const glm::vec2 marker = *view::lightMarker(file, 1, rect);
  const int fromX = window.x + int(std::lround(marker.x)), fromY = window.y + int(std::lround(marker.y));
  x->moveTo(fromX, fromY);
  std::this_thread::sleep_for(150ms);
  x->button(1, true);
  std::this_thread::sleep_for(150ms);
  for (int i = 1; i <= 10; ++i) {
    x->moveTo(fromX + 3 * i, fromY + 2 * i);
    std::this_thread::sleep_for(40ms);
  }
  std::this_thread::sleep_for(150ms);
  x->button(1, false);
  const std::string line = readUntil("glint view: moved light 2 to ", 20s);
  const glm::vec2 end(float(fromX + 30 - window.x), float(fromY + 20 - window.y));
  const Light expected = view::dragLight(file, 1, rect, end);
  glm::vec4 said;
  ASSERT_EQ(std::sscanf(line.c_str(), "glint view: moved light 2 to %f %f %f %f", &said.x, &said.y, &said.z, &said.w), 4) << line;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(said[k], expected.position[k], 1e-5f) << line;
  EXPECT_GT(glm::length(glm::vec3(said) - glm::vec3(file.lights[1].position)), 0.05f) << "the light moved";
  x->moveTo(window.x + picture.x + 5, window.y + picture.y + 5);  // off the gizmos
  x->chord("Control_L", "s");
  viewer->waitLine("glint view: saved ", 20s);
  const Scene saved = fileScene();
  EXPECT_EQ(saved.lights[1].position, said);
  EXPECT_EQ(saved.lights[0].position, file.lights[0].position);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), renderGl(saved))) << "the viewer shows the saved file";
  x->chord("Control_L", "z");
  viewer->waitLine("glint view: undo", 20s);
  EXPECT_TRUE(sameBytes(screenshot(*x, *viewer), original)) << "one undo step for the whole drag";
  x->key("Escape");
  EXPECT_EQ(viewer->wait(20s), 0) << viewer->stderrText();
}

// docs/images/tutor.png: GLINT_TUTOR_SCREENSHOT=PATH writes the window with the panel over
// scenes/light_torus.json, its light 1's diffuse dragged (skipped otherwise).
TEST(ViewerDocs, TutorScreenshot) {
  const char* out = std::getenv("GLINT_TUTOR_SCREENSHOT");
  if (!out) GTEST_SKIP() << "GLINT_TUTOR_SCREENSHOT not set";
  const fs::path dir = testing::freshDir();
  fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "scenes" / "light_torus.json", dir / "light_torus.json");
  Xvfb xvfb(1024, 768, dir / "xvfb.log");
  XClient x(xvfb.display());
  ViewerProcess viewer(xvfb.display(), {(dir / "light_torus.json").string()}, dir / "stderr.txt");
  std::map<std::string, Rect> widgets;
  auto widget = [&](const std::string& name) {
    while (!widgets.count(name)) {
      const std::string line = viewer.waitLine("glint view: widget ", 60s).substr(19);
      const std::size_t space = line.find(' ');
      widgets[line.substr(0, space)] = rectOf(line.substr(space + 1));
    }
    return widgets.at(name);
  };
  const Rect diffuse = widget("light1.diffuse");
  const XClient::Window w = x.findWindow("glint view", 10s);
  auto click = [&](const Rect& r) {
    x.moveTo(w.x + r.x + 8, w.y + r.y + r.h / 2);
    std::this_thread::sleep_for(150ms);
    x.button(1, true);
    std::this_thread::sleep_for(80ms);
    x.button(1, false);
    std::this_thread::sleep_for(150ms);
  };
  click(widget("tab.model"));
  click(widget("model.gizmos"));
  click(widget("tab.lights"));
  drag(x, w.x + diffuse.x + 15, w.y + diffuse.y + diffuse.h / 2, -40, 8);
  std::this_thread::sleep_for(500ms);
  writePng(out, x.capture(w));
}

// docs/images/teaching-views.png's parts and docs/images/explain-viewer.png:
// GLINT_TEACHING_SCREENSHOTS=DIR writes DIR/teaching-{ndotl,ndoth,normals,wire}.png (screenshots
// of scenes/light_torus.json at 400 x 300 after v, v, n and o) and DIR/explain.png (the window at
// the scene's size after a click on the torus) (skipped otherwise).
TEST(ViewerDocs, TeachingScreenshots) {
  const char* out = std::getenv("GLINT_TEACHING_SCREENSHOTS");
  if (!out) GTEST_SKIP() << "GLINT_TEACHING_SCREENSHOTS not set";
  const fs::path dir = testing::freshDir(), outDir = out;
  fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "scenes" / "light_torus.json", dir / "light_torus.json");
  Xvfb xvfb(1280, 800, dir / "xvfb.log");
  XClient x(xvfb.display());
  ViewerProcess viewer(xvfb.display(),
                       {(dir / "light_torus.json").string(), "--width", "400", "--height", "300", "--screenshot-dir", dir.string()},
                       dir / "stderr.txt");
  viewer.waitLine("glint view: ready", 60s);
  const XClient::Window w = x.findWindow("glint view", 10s);
  x.moveTo(w.x + 340 + 200, w.y + 150);
  x.sync();
  auto shot = [&](const char* name) {
    x.key("s");
    const std::string line = viewer.waitLine("glint view: screenshot ", 20s);
    fs::copy_file(line.substr(std::string("glint view: screenshot ").size()), outDir / name, fs::copy_options::overwrite_existing);
  };
  x.key("v");
  shot("teaching-ndotl.png");
  x.key("v");
  shot("teaching-ndoth.png");
  for (int i = 0; i < 3; ++i) x.key("v");
  x.key("n");
  shot("teaching-normals.png");
  for (int i = 0; i < 3; ++i) x.key("n");
  x.key("o");
  shot("teaching-wire.png");
  x.key("q");
  viewer.wait(20s);
  // The explanation at the scene's own size (800 x 600): a click on the torus's left side.
  ViewerProcess big(xvfb.display(), {(dir / "light_torus.json").string()}, dir / "stderr2.txt");
  big.waitLine("glint view: ready", 60s);
  const XClient::Window bw = x.findWindow("glint view", 10s);
  x.moveTo(bw.x + 340 + 270, bw.y + 300);
  std::this_thread::sleep_for(150ms);
  x.button(1, true);
  std::this_thread::sleep_for(80ms);
  x.button(1, false);
  big.waitLine("glint view: explain ", 20s);
  std::this_thread::sleep_for(500ms);
  writePng((outDir / "explain.png").string(), x.capture(bw));
}

TEST(ViewerWithoutGlx, ExitsWithOneErrorLine) {
  // A display without the GLX extension: no OpenGL window can be had.
  const fs::path dir = testing::freshDir();
  testing::writeFile(dir / "scene.json", kScene);
  std::unique_ptr<Xvfb> xvfb;
  try {
    xvfb = std::make_unique<Xvfb>(640, 480, dir / "xvfb.log", std::vector<std::string>{"-extension", "GLX"});
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  ViewerProcess viewer(xvfb->display(), {(dir / "scene.json").string()}, dir / "stderr.txt");
  EXPECT_EQ(viewer.wait(30s), 1);
  const std::string err = viewer.stderrText();
  EXPECT_EQ(err.rfind("glint: error: view: cannot open a window", 0), 0u) << err;
  EXPECT_NE(err.find("GLX"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace glint
