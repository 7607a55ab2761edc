// mesa_bench: whole frames of a glint scene through Mesa llvmpipe's legacy fixed-function OpenGL,
// the baseline `glint bench` is measured against (docs/PERFORMANCE.md).
//
//   mesa_bench SCENE.json [--frames N] [--width W] [--height H] [--shading flat|gouraud] [--threads N]
//
// The scene's meshes are uploaded once to vertex buffer objects; a frame is glClear, one
// glDrawElements per object (with its modelview, materials and shade model) and glFinish. A second
// run includes glReadPixels in each frame. Both report the median; the last line is
// `ms_per_frame=<median> fps=<1000/median>`, as `glint bench` prints it.
//
// Threads: llvmpipe reads LP_NUM_THREADS from the environment when the context is created (default:
// the number of CPUs). Set it to compare at equal thread counts, e.g.
//   LP_NUM_THREADS=2 mesa_bench scene.json --width 1024 --height 1024
// (--threads N sets LP_NUM_THREADS for this process, for convenience).
#include "mesa_gl.h"

#include <glint/error.h>
#include <glint/io.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

struct Options {
  std::string scene;
  int frames = 50;
  int width = 0, height = 0;  // 0: the scene's
  std::string shading;        // empty: the scene's
  int threads = 0;            // 0: LP_NUM_THREADS as set by the caller
};

const char* kUsage =
    "usage: mesa_bench SCENE.json [--frames N] [--width W] [--height H] [--shading flat|gouraud] [--threads N]\n"
    "Renders SCENE through Mesa llvmpipe fixed-function OpenGL (VBOs) and prints the median frame time.\n"
    "llvmpipe's thread count comes from LP_NUM_THREADS in the environment (--threads N sets it).\n";

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "mesa_bench: error: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

int positiveInt(const char* name, const char* value, int max) {
  char* end = nullptr;
  long v = std::strtol(value, &end, 10);
  if (!*value || *end || v < 1 || v > max)
    usageError(std::string(name) + " needs an integer in [1, " + std::to_string(max) + "], got \"" + value + "\"");
  return int(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--frames") {
      o.frames = positiveInt("--frames", value(), 1000000);
    } else if (a == "--width") {
      o.width = positiveInt("--width", value(), 16384);
    } else if (a == "--height") {
      o.height = positiveInt("--height", value(), 16384);
    } else if (a == "--threads") {
      o.threads = positiveInt("--threads", value(), 1024);
    } else if (a == "--shading") {
      o.shading = value();
      if (o.shading != "flat" && o.shading != "gouraud") usageError("--shading must be flat or gouraud");
    } else if (!a.empty() && a[0] == '-') {
      usageError("unknown option " + a);
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      usageError("more than one scene given");
    }
  }
  if (o.scene.empty()) usageError("no scene given");
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  // llvmpipe reads LP_NUM_THREADS once, when its screen is created with the first context.
  if (opt.threads > 0) setenv("LP_NUM_THREADS", std::to_string(opt.threads).c_str(), 1);

  glint::Scene scene;
  try {
    scene = glint::loadScene(opt.scene);
  } catch (const glint::Error& e) {
    std::fprintf(stderr, "mesa_bench: error: %s\n", e.what());
    return e.kind() == glint::ErrorKind::Io ? 1 : 2;
  }
  if (opt.width) scene.image.width = opt.width;
  if (opt.height) scene.image.height = opt.height;
  if (!opt.shading.empty()) {
    scene.render.shading = opt.shading == "flat" ? glint::Shading::Flat : glint::Shading::Gouraud;
    for (glint::Object& o : scene.objects) o.shading.reset();
  }
  for (const glint::Object& o : scene.objects)
    if ((o.shading ? *o.shading : scene.render.shading) == glint::Shading::Phong) {
      std::fprintf(stderr,
                   "mesa_bench: error: object '%s' uses Phong shading, which fixed-function OpenGL cannot do; "
                   "pass --shading gouraud or --shading flat\n",
                   o.name.c_str());
      return 2;
    }
  if (scene.image.encoding != glint::Encoding::Linear) {
    // GL writes linear values; the encoding does not change the work llvmpipe does per frame.
    std::fprintf(stderr, "mesa_bench: note: the scene's sRGB encoding is ignored (OpenGL writes linear values)\n");
    scene.image.encoding = glint::Encoding::Linear;
  }

  try {
    glint::mesa::MesaContext& ctx = glint::mesa::MesaContext::instance();
    const int maxLights = ctx.maxLights();
    glint::mesa::checkRepresentable(scene, maxLights);
    const int w = scene.image.width, h = scene.image.height;
    ctx.bindFramebuffer(w, h);
    glint::mesa::applySceneState(scene, maxLights);
    glint::mesa::SceneBuffers buffers(scene);  // uploaded once, outside the timed frames
    std::vector<std::uint8_t> pixels(std::size_t(w) * std::size_t(h) * 4);

    const char* lpThreads = std::getenv("LP_NUM_THREADS");
    std::printf("renderer=%s\n", ctx.renderer().c_str());
    std::printf("LP_NUM_THREADS=%s\n", lpThreads ? lpThreads : "(unset: all CPUs)");
    std::size_t lights = 0;
    for (const glint::Light& l : scene.lights) lights += l.enabled ? 1 : 0;
    std::printf("scene=%s size=%dx%d objects=%zu triangles=%zu lights=%zu frames=%d\n", opt.scene.c_str(), w, h,
                scene.objects.size(), scene.triangleCount(), lights, opt.frames);

    using Clock = std::chrono::steady_clock;
    auto frame = [&](bool readBack) {
      glint::mesa::clearFrame();
      buffers.draw(scene);
      if (readBack) ctx.readPixelsRaw(pixels.data());  // waits for rendering to finish
      glint::mesa::finishFrame();
    };
    auto measure = [&](bool readBack) {
      // Warm-up: the first frames compile llvmpipe's vertex and fragment code.
      for (int i = 0; i < 3; ++i) frame(readBack);
      std::vector<double> ms;
      ms.reserve(std::size_t(opt.frames));
      for (int i = 0; i < opt.frames; ++i) {
        const auto t0 = Clock::now();
        frame(readBack);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      return median(ms);
    };
    const double withRead = measure(true);
    const double plain = measure(false);
    std::printf("with_readpixels: ms_per_frame=%.3f fps=%.2f\n", withRead, 1000.0 / withRead);
    std::printf("ms_per_frame=%.3f fps=%.2f\n", plain, 1000.0 / plain);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesa_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
