// The glint command: argument parsing and wiring only.
#include <glint/compare.h>
#include <glint/error.h>
#include <glint/explain.h>
#ifdef GLINT_HAVE_GL
#include <glint/gl.h>
#endif
#include <glint/io.h>
#include <glint/texture.h>
#include <glint/radiosity.h>
#include <glint/renderer.h>

#include "app/progress.h"
#include "core/parallel.h"
#include "shading/lighting_batch.h"
#ifdef GLINT_HAVE_GL
#include "view/viewer.h"
#endif

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

namespace {

using namespace glint;
using Clock = std::chrono::steady_clock;

constexpr int kExitFailure = 1;  // render or I/O failure
constexpr int kExitUsage = 2;    // usage or scene errors

struct SceneOverrides {
  std::string shading, backend, simd;
  int width = 0, height = 0;
  bool fit = false;
  bool legacyMaterials = false;
};

void addShadingOption(CLI::App* cmd, std::string& shading) {
  cmd->add_option("--shading", shading, "Shade every object flat, gouraud or phong")->check(CLI::IsMember(namesOf(kShadingNames)));
}

void addBackendOption(CLI::App* cmd, SceneOverrides& o, const std::string& help) {
  cmd->add_option("--backend", o.backend, help)->check(CLI::IsMember(namesOf(kBackendNames)));
}

void addLegacyMaterialsFlag(CLI::App* cmd, bool& legacy) {
  cmd->add_flag("--legacy-materials", legacy,
                "Light glTF materials with the Blinn-Phong terms derived from their metallic-roughness instead of "
                "Cook-Torrance GGX (as \"gltf\": {\"materials\": \"blinn-phong\"})");
}

void addOverrides(CLI::App* cmd, SceneOverrides& o) {
  addShadingOption(cmd, o.shading);
  cmd->add_option("--simd", o.simd,
                  "Instruction set of the raster backend's 16-lane lighting and (avx512) its coverage and spans: sse2, "
                  "avx2, avx2-fma or avx512 (default: the best this CPU has; the fused avx2-fma and avx512 move last "
                  "bits of the lighting, by at most 1/255 in an image)")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (SimdPath p : kSimdPaths) names.push_back(simdName(p));
        return names;
      }()));
  cmd->add_option("--width", o.width, "Image width in pixels (1..16384)")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", o.height, "Image height in pixels (1..16384)")->check(CLI::Range(1, 16384));
  cmd->add_flag("--fit", o.fit,
                "Move the camera along its view direction until the scene's bounding sphere fills 95% of the "
                "view (as \"camera\": {\"fit\": true}); keeps direction, up, fovy and aspect, sets near and far");
  addLegacyMaterialsFlag(cmd, o.legacyMaterials);
}

// The progress line's task while a scene loads: "loading scene.json: object 3 of 12 (bunny.obj)".
LoadProgress loadingTask(Progress* progress, const std::string& path) {
  if (!progress) return {};
  const std::string name = path.empty() ? "the default scene" : std::filesystem::path(path).filename().string();
  progress->task("loading " + name);
  return [progress, name](std::size_t index, std::size_t count, const std::string& what) {
    progress->task("loading " + name + ": object " + std::to_string(index + 1) + " of " + std::to_string(count) + " (" +
                   what + ")");
  };
}

// The task while a renderer is made: the ray backends build their BVH, radiosity solves.
std::string preparingTask(Backend backend) {
  if (backend == Backend::Radiosity) return "solving radiosity";
  if (backend == Backend::Trace || backend == Backend::Path) return "building the BVH";
  return std::string("preparing the ") + nameOf(backend) + " backend";
}

Scene loadWithOverrides(const std::string& path, const SceneOverrides& o, ImportReport* imports = nullptr,
                        Progress* progress = nullptr) {
  const LoadProgress loading = loadingTask(progress, path);
  SceneLoadOptions load;
  load.legacyMaterials = o.legacyMaterials;
  Scene scene = path.empty() ? defaultScene() : loadScene(path, imports, loading, load);
  if (!o.shading.empty()) {
    scene.render.shading = *valueNamed(kShadingNames, o.shading);
    for (auto& obj : scene.objects) obj.shading.reset();
  }
  if (!o.backend.empty()) scene.render.backend = *valueNamed(kBackendNames, o.backend);
  if (!o.simd.empty()) setSimdPath(*parseSimd(o.simd));
  if (o.width) scene.image.width = o.width;
  if (o.height) scene.image.height = o.height;
  // A fitted camera depends on the image's aspect: fit again for the final size.
  if (o.fit || (scene.camera.fit && (o.width || o.height))) {
    try {
      fitSceneCamera(scene);
    } catch (const Error& e) {
      throw Error(path.empty() ? "(default scene)" : path, "", (o.fit ? "--fit: " : "/camera/fit: ") + e.message());
    }
  }
  return scene;
}

// "I/N" of --tile as typed: two runs of digits around one slash (the range checks need the image
// height: stripRows).
Strip parseTile(const std::string& text) {
  const std::string prefix = "--tile " + text + ": ";
  const std::size_t slash = text.find('/');
  const auto digits = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (slash == std::string::npos || !digits(text.substr(0, slash)) || !digits(text.substr(slash + 1)))
    throw Error("", "", prefix + "expected I/N, strip I of N (two positive integers, e.g. --tile 2/8)");
  const auto number = [&](const std::string& s, const char* name) {
    int value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size())
      throw Error("", "", prefix + name + " is too large (an image has at most 16384 rows)");
    return value;
  };
  return {number(text.substr(0, slash), "I"), number(text.substr(slash + 1), "N")};
}

struct RenderFlags {
  bool tiled = false;  // --tile given
  std::string tile;    // its "I/N"
  bool quiet = false;
  int threads = 0;
  std::string solution;  // --solution: a radiosity solution to draw instead of solving
  std::string term;      // --term: a teaching view instead of the picture
  int termLight = 0;     // --term-light
};

// glint radiosity's status lines on stderr, unless --quiet.
void addStatus(RenderOptions& options, bool quiet) {
  if (quiet) return;
  options.status = [](const std::string& line) { std::fprintf(stderr, "glint: %s\n", line.c_str()); };
}

// Errors that the scene's settings cause after loading (the radiosity backend's) name the scene file.
template <class Fn>
auto namingScene(const std::string& scenePath, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const glint::Error& e) {
    if (!e.file().empty() || e.where().empty()) throw;
    throw glint::Error(scenePath.empty() ? "(default scene)" : scenePath, e.where(), e.message(), e.kind());
  }
}

int cmdRadiosity(const std::string& scenePath, const std::string& out, int threads, bool quiet) {
  // On a terminal the status lines go above a progress line; elsewhere they are plain lines.
  Progress progress(progressWanted(quiet));
  Scene scene = loadScene(scenePath, nullptr, loadingTask(&progress, scenePath));
  RenderOptions options;
  options.threads = threads;
  if (progressWanted(quiet)) {
    progress.task("solving");
    options.status = [&progress](const std::string& line) { progress.message("glint: " + line); };
  } else {
    addStatus(options, quiet);
  }
  const RadiositySolution solution = namingScene(scenePath, [&] { return solveRadiosity(scene, options); });
  progress.task("writing " + std::filesystem::path(out).filename().string());
  writeRadiositySolution(solution, out);
  return 0;
}

int cmdRender(const std::string& scenePath, const std::string& out, const SceneOverrides& o, const RenderFlags& flags) {
  // The whole image is strip 1 of 1.
  const bool tiled = flags.tiled;
  const Strip strip = tiled ? parseTile(flags.tile) : Strip{1, 1};
  // The output's format, refused before anything is loaded or rendered.
  const std::optional<ImageFormat> format = imageFormatOf(out);
  if (!format)
    throw Error(out, "", "unknown image format \"" + std::filesystem::path(out).extension().string() +
                             "\": -o writes .png, .exr, .jpg or .jpeg, .ppm or .pfm (a name without an extension is a PNG)");
  if (tiled && *format != ImageFormat::Png && *format != ImageFormat::Exr)
    throw Error(out, "", "--tile writes PNG or OpenEXR strips (for glint merge), not " +
                             std::filesystem::path(out).extension().string());
  if (!flags.term.empty()) {
    if (tiled || !flags.solution.empty() || isFloatFormat(*format) || (!o.backend.empty() && o.backend != "raster"))
      throw Error(out, "", "--term draws a teaching view with the raster backend into an 8-bit image: not with --tile, "
                           "--solution, --backend other than raster, or a float format");
  }
  Progress progress(progressWanted(flags.quiet));
  Scene scene = loadWithOverrides(scenePath, o, nullptr, &progress);
  if (flags.term == "light_count") {  // the cells' light lists, not one light's term
    progress.task("rendering light_count");
    const LightCountView v = namingScene(scenePath, [&] { return lightCountImage(scene); });
    progress.stop();
    if (*format == ImageFormat::Jpeg) writeJpeg(out, v.image);
    else if (*format == ImageFormat::Ppm) writePpm(out, v.image);
    else writePng(out, v.image);
    std::printf("light_count: %u lights at most in a %d-pixel cell (white), %.1f on average over the cells that show the scene\n",
                v.most, RasterRenderer::kCullCell, v.mean);
    return 0;
  }
  if (!flags.term.empty()) {
    progress.task("rendering " + flags.term);
    const Image image = namingScene(scenePath, [&] {
      try {
        return termImage(scene, *valueNamed(kTermViewNames, flags.term), flags.termLight);
      } catch (const Error& e) {
        throw Error("", "", "--term-light " + std::to_string(flags.termLight) + ": " + e.message());
      }
    });
    progress.stop();
    if (*format == ImageFormat::Jpeg) writeJpeg(out, image);
    else if (*format == ImageFormat::Ppm) writePpm(out, image);
    else writePng(out, image);
    return 0;
  }
  std::pair<int, int> rows{0, scene.image.height};
  if (tiled) rows = stripRows(scene.image.height, strip.index, strip.count);
  const StripPlacement placement{strip.index, strip.count, rows.first, scene.image.width,
                                 scene.image.height};
  RenderOptions options;
  options.threads = flags.threads;
  options.progress = [&progress](double f) { progress.update(f); };
  // The solver's status lines, like the bar, only on a terminal.
  options.status = [&progress](const std::string& line) { progress.message("glint: " + line); };
  progress.task(flags.solution.empty() ? preparingTask(scene.render.backend) : "reading " + flags.solution);
  std::unique_ptr<Renderer> renderer = namingScene(scenePath, [&] {
    if (flags.solution.empty()) return makeRenderer(scene, options);
    if (!o.backend.empty() && scene.render.backend != Backend::Radiosity)
      throw Error("", "", "--solution draws a radiosity solution: it goes with --backend radiosity or none, not --backend " + o.backend);
    return makeRadiosityRenderer(scene, readRadiositySolution(flags.solution), options);
  });
  progress.task("rendering");
  if (isFloatFormat(*format)) {
    Film film;
    if (tiled) renderer->renderRows(film, rows.first, rows.second);
    else renderer->render(film);
    progress.stop();
    if (tiled) writeExrStrip(out, film, scene.image, placement);
    else if (*format == ImageFormat::Pfm) writePfm(out, film, scene.image);
    else writeExr(out, film, scene.image);
  } else {
    Image image;
    if (tiled) renderer->renderRows(image, rows.first, rows.second);
    else renderer->render(image);
    progress.stop();
    if (tiled) writePngStrip(out, image, placement);
    else if (*format == ImageFormat::Jpeg) writeJpeg(out, image);
    else if (*format == ImageFormat::Ppm) writePpm(out, image);
    else writePng(out, image);
  }
  return 0;
}

int cmdMerge(const std::string& out, const std::vector<std::string>& parts, bool quiet) {
  Progress progress(progressWanted(quiet));
  progress.task("merging " + std::to_string(parts.size()) + " strips into " + std::filesystem::path(out).filename().string());
  mergeStrips(out, std::vector<std::filesystem::path>(parts.begin(), parts.end()));
  return 0;
}

// "[-1, 0, 1] .. [3, 4, 5]" (world space, %g), or "empty".
std::string boundsText(const Bounds& b) {
  if (b.empty()) return "empty";
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%g, %g, %g] .. [%g, %g, %g]", b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
  return buf;
}

int cmdInfo(const std::string& scenePath, bool quiet) {
  ImportReport imports;
  Progress progress(progressWanted(quiet));
  Scene scene = loadScene(scenePath, &imports, loadingTask(&progress, scenePath));
  progress.stop();
  std::printf("scene: %s\n", scenePath.c_str());
  std::printf("image: %dx%d, %s\n", scene.image.width, scene.image.height,
              scene.image.encoding == Encoding::Srgb ? "srgb" : "linear");
  std::printf("objects: %zu\n", scene.objects.size());
  for (const auto& obj : scene.objects) {
    // The reflection models its materials use (Material::reflection, else render.reflection).
    std::vector<Reflection> models;
    auto use = [&](const Material& m) {
      const Reflection r = m.reflection.value_or(scene.render.reflection);
      if (std::find(models.begin(), models.end(), r) == models.end()) models.push_back(r);
    };
    if (obj.useMeshMaterials && obj.mesh->hasMaterials())
      for (const Material& m : obj.mesh->materials) use(m);
    else
      use(obj.material);
    if (obj.backMaterial && !(obj.useMeshMaterials && obj.mesh->hasMaterials())) use(*obj.backMaterial);
    std::string reflection;
    for (Reflection r : models) reflection += (reflection.empty() ? "" : " and ") + std::string(nameOf(r));
    std::printf("  %s: %zu triangles (%zu zero-area dropped), %zu vertices, %s shading, %s\n", obj.name.c_str(),
                obj.mesh->triangleCount(), obj.mesh->droppedTriangles, obj.mesh->positions.size(),
                nameOf(obj.shading ? *obj.shading : scene.render.shading),
                obj.lighting ? (reflection + " reflection").c_str() : "unlit");
    std::printf("    bounds: %s\n", boundsText(objectBounds(obj)).c_str());
    // Colour material, where it or vertex colours are in play (docs/scene-format.md#colour-material).
    const ColorMaterial cm = colorMaterialOf(obj, scene.lightModel);
    if (obj.mesh->hasColors() || cm.enabled()) {
      const std::string face = cm.face == Face::FrontAndBack ? "" : std::string(" (") + nameOf(cm.face) + ")";
      char constant[96];
      std::snprintf(constant, sizeof constant, "constant [%g, %g, %g, %g]", obj.color.r, obj.color.g, obj.color.b, obj.color.a);
      std::printf("    colour material: %s%s; colour: %s\n", nameOf(cm.mode), face.c_str(),
                  obj.mesh->hasColors() ? "the mesh's vertex colours" : constant);
    }
  }
  std::printf("bounds: %s\n", boundsText(sceneBounds(scene)).c_str());
  std::printf("triangles: %zu\n", scene.triangleCount());
  // Textures: each image once, in the order objects first use it, with the GL state it is used with.
  std::vector<const TextureImage*> images;
  std::vector<std::string> uses;
  for (const auto& obj : scene.objects) {
    std::vector<const Material*> mats{&obj.material};
    if (obj.useMeshMaterials && obj.mesh)
      for (const Material& m : obj.mesh->materials) mats.push_back(&m);
    for (const Material* m : mats)
      for (auto [slot, role] : {std::pair{&m->texture, ""}, std::pair{&m->emissionTexture, "emission"},
                                std::pair{&m->metallicRoughnessTexture, "metallic-roughness map"},
                                std::pair{&m->normalTexture, "normal map"}, std::pair{&m->occlusionTexture, "occlusion map"}}) {
        if (!*slot || !(*slot)->image) continue;
        const Texture& t = **slot;
        const bool base = *role == '\0';
        auto it = std::find(images.begin(), images.end(), t.image.get());
        if (it == images.end()) {
          images.push_back(t.image.get());
          uses.emplace_back();
          it = images.end() - 1;
        }
        std::string& u = uses[std::size_t(it - images.begin())];
        // A GGX material under Phong shading reads its texture as the base colour map (material maps).
        const bool mapped = obj.lighting && obj.shading.value_or(scene.render.shading) == Shading::Phong &&
                            m->reflection.value_or(scene.render.reflection) == Reflection::Ggx;
        const std::string what = !base ? std::string(role) : mapped ? std::string("base colour map") : std::string(nameOf(t.env));
        const std::string use = obj.name + " (" + what + ", " + nameOf(t.minFilter) + "/" + nameOf(t.magFilter) + ", " +
                                nameOf(t.wrapS) + (t.wrapS == t.wrapT ? "" : std::string("/") + nameOf(t.wrapT)) +
                                (obj.mesh && obj.mesh->hasTexcoords() ? "" : ", no texture coordinates: sampled at (0, 0)") + ")";
        if (u.find(use) == std::string::npos) u += (u.empty() ? "" : "; ") + use;
      }
  }
  std::printf("textures: %zu\n", images.size());
  for (std::size_t i = 0; i < images.size(); ++i)
    std::printf("  %s: %dx%d, %zu mipmap levels; used by %s\n", images[i]->name.c_str(), images[i]->width(), images[i]->height(),
                images[i]->levels.size(), uses[i].c_str());
  std::size_t enabled = std::count_if(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.enabled; });
  std::printf("lights: %zu (%zu enabled)\n", scene.lights.size(), enabled);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    const char* kind = l.position.w == 0.0f ? "directional" : "positional";
    std::printf("  %zu: %s%s, %s frame%s\n", i, kind, l.spotCutoff != 180.0f ? " spot" : "",
                l.frame == LightFrame::Eye ? "eye" : "world", l.enabled ? "" : ", disabled");
  }
  std::printf("materials: %zu\n", scene.materials.size());
  for (const auto& [name, m] : scene.materials) std::printf("  %s\n", name.c_str());
  std::printf("imported: %zu model files\n", imports.files.size());
  auto list = [](const char* what, const std::vector<std::string>& names) {
    std::string line;
    for (const std::string& n : names) line += (line.empty() ? "" : ", ") + n;
    std::printf("    %s (%zu)%s%s\n", what, names.size(), names.empty() ? "" : ": ", line.c_str());
  };
  for (const ImportReport::File& f : imports.files) {
    std::printf("  %s (%s)\n", f.path.c_str(), f.entry.c_str());
    list("meshes", f.meshes);
    list("materials", f.materials);
    list("lights", f.lights);
    list("cameras", f.cameras);
    if (!f.extensionsHonoured.empty()) list("extensions honoured", f.extensionsHonoured);
    if (!f.extensionsIgnored.empty()) list("extensions ignored", f.extensionsIgnored);
  }
  if (!imports.camera.empty()) std::printf("camera: %s\n", imports.camera.c_str());
  return 0;
}

int cmdBench(const std::string& scenePath, int frames, int threads, const SceneOverrides& o, bool quiet) {
  Progress progress(progressWanted(quiet));
  Scene scene = loadWithOverrides(scenePath, o, nullptr, &progress);
  RenderOptions options;
  options.threads = threads;
  progress.task(preparingTask(scene.render.backend));
  std::unique_ptr<Renderer> renderer = makeRenderer(scene, options);
  auto renderFrame = [&](Image& img) { renderer->render(img); };
  Image image;
  progress.task("warming up");
  renderFrame(image);  // warm-up: allocates the buffers
  // The frames are counted, not followed: the renderers' own progress stays off while timing.
  progress.task("timing " + std::to_string(frames) + " frames");
  std::vector<double> ms;
  for (int f = 0; f < frames; ++f) {
    auto t0 = Clock::now();
    renderFrame(image);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    progress.update(double(f + 1) / double(frames));
  }
  progress.stop();
  std::printf("%s\n", renderer->description().c_str());
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  double median = sorted.size() % 2 ? sorted[sorted.size() / 2] : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  // The threads that worked: --threads, else render.raster.threads (raster), else every core; the gl
  // backend issues its calls from one.
  const Backend backend = scene.render.backend;
  const int used = backend == Backend::Gl
                       ? 1
                       : resolveThreadCount(threads ? threads : backend == Backend::Raster ? scene.render.raster.threads : 0);
  std::printf("scene=%s size=%dx%d triangles=%zu threads=%d frames=%d min_ms=%.3f max_ms=%.3f simd=%s\n",
              scenePath.empty() ? "<default>" : scenePath.c_str(), scene.image.width, scene.image.height,
              scene.triangleCount(), used, frames, sorted.front(), sorted.back(), simdName(simdPath()));
  std::printf("ms_per_frame=%.3f fps=%.2f\n", median, 1000.0 / median);
  return 0;
}

int cmdShaders(const std::string& scenePath, const std::string& shading, const std::string& glsl, const std::string& dir,
               bool legacyMaterials, bool quiet) {
  SceneOverrides o;
  o.shading = shading;
  o.legacyMaterials = legacyMaterials;
  Progress progress(progressWanted(quiet));
  Scene scene = loadWithOverrides(scenePath, o, nullptr, &progress);
  progress.stop();
#ifndef GLINT_HAVE_GL
  (void)glsl;
  (void)dir;
  throw Error("", "", "glint shaders is not built into this glint (it was configured with -DGLINT_GL=OFF)", ErrorKind::Io);
#else
  const GlslVersion version = glsl == "300es" ? GlslVersion::Essl300 : glsl == "100" ? GlslVersion::Essl100 : GlslVersion::Glsl330;
  // render.outline is a post pass of the raster and gl backends over their finished frames.
  if (scene.render.outline) printWarning("the exported shaders draw the scene without render.outline (a post pass of the raster and gl backends)");
  if (scene.render.shadows == Shadows::Map)
    printWarning("the exported shaders draw the scene without render.shadows \"map\" (the backends render the depth passes)");
  for (const auto& path : writeShaderFiles(exportShaders(scene, version), dir)) std::printf("%s\n", path.string().c_str());
  return 0;
#endif
}

// glint export-web: the scene as one WebGL 2 page (src/gl/web_export.cpp).
int cmdExportWeb(const std::string& scenePath, const std::string& dir, bool legacyMaterials, bool quiet) {
  Progress progress(progressWanted(quiet));
  SceneOverrides o;
  o.legacyMaterials = legacyMaterials;
  Scene scene = loadWithOverrides(scenePath, o, nullptr, &progress);
#ifndef GLINT_HAVE_GL
  (void)dir;
  throw Error("", "", "glint export-web is not built into this glint (it was configured with -DGLINT_GL=OFF)", ErrorKind::Io);
#else
  progress.task("writing " + (std::filesystem::path(dir) / "index.html").string());
  const std::filesystem::path page = writeWebPage(scene, dir);
  progress.stop();
  std::printf("%s\n", page.string().c_str());
  return 0;
#endif
}

int cmdView(const std::string& scenePath, const SceneOverrides& o, const std::string& screenshotDir) {
#ifndef GLINT_HAVE_GL
  (void)scenePath;
  (void)o;
  (void)screenshotDir;
  throw Error("", "", "glint view is not built into this glint (it was configured with -DGLINT_GL=OFF)", ErrorKind::Io);
#else
  view::ViewerOptions options;
  options.scenePath = scenePath;
  options.load = [scenePath, o](ImportReport* imports) { return loadWithOverrides(scenePath, o, imports); };
  options.screenshotDir = screenshotDir;
  view::runViewer(options);
  return 0;
#endif
}

// glint compare's limits: the image pair matches when at most maxFraction of the pixels have a
// channel off by more than tolerance levels and (when given) the mean |difference| is at most maxMean.
struct CompareLimits {
  int tolerance = 0;
  double maxFraction = 0.0;
  std::optional<double> maxMean;
};
// --preset mesa: the Mesa differential suite's limits (tests/mesa/differential_test.cpp, also what
// tests/gl holds the gl backend to against raster): 3/255, 1% of pixels, mean 0.5/255.
constexpr CompareLimits kMesaLimits{3, 0.01, 0.5};

// glint explain: the pixel's fragments and lighting terms (docs/explain.md).
int cmdExplain(const std::string& scenePath, int x, int y, const SceneOverrides& o, bool json) {
  Scene scene = loadWithOverrides(scenePath, o);
  Backend backend = scene.render.backend;
  if (o.backend.empty() && backend != Backend::Raster && backend != Backend::Gl) {
    std::fprintf(stderr, "glint: note: %s renders with the %s backend; explaining the raster backend's pixel\n", scenePath.c_str(),
                 nameOf(backend));
    backend = Backend::Raster;
  }
  PixelExplanation e;
  try {
    e = explainPixel(scene, x, y, backend);
  } catch (const Error& err) {
    if (!err.file().empty()) throw;
    throw Error(scenePath, "", err.message());
  }
  const std::string text = json ? explanationJson(scene, e) : explanationText(scene, e);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

int cmdCompare(const std::string& a, const std::string& b, const CompareLimits& limits, bool quiet) {
  Progress progress(progressWanted(quiet));
  progress.task("reading " + std::filesystem::path(a).filename().string());
  Image ia = readPng(a);
  progress.task("reading " + std::filesystem::path(b).filename().string());
  Image ib = readPng(b);
  progress.task("comparing");
  if (ia.width != ib.width || ia.height != ib.height) {
    progress.stop();
    std::fprintf(stderr, "glint: error: %s is %dx%d but %s is %dx%d\n", a.c_str(), ia.width, ia.height, b.c_str(),
                 ib.width, ib.height);
    return kExitFailure;
  }
  ImageDiff d = compareImages(ia, ib, limits.tolerance);
  progress.stop();
  char mean[32] = "none";
  if (limits.maxMean) std::snprintf(mean, sizeof mean, "%g", *limits.maxMean);
  std::printf("mean_abs=%.4f max_abs=%d psnr=%s fraction_over=%.6f pixels_over=%ld tolerance=%d max_fraction=%g max_mean=%s\n",
              d.meanAbs, d.maxAbs, std::isinf(d.psnr) ? "inf" : std::to_string(d.psnr).c_str(), d.fractionOver,
              d.pixelsOver, limits.tolerance, limits.maxFraction,
              mean);
  if (d.fractionOver > limits.maxFraction || (limits.maxMean && d.meanAbs > *limits.maxMean)) {
    std::printf("images differ\n");
    return kExitFailure;
  }
  std::printf("images match\n");
  return 0;
}

// The length of the valid UTF-8 sequence at text[i], or 0 (RFC 3629: no overlongs, surrogates or
// code points past U+10FFFF).
std::size_t utf8Length(const std::string& text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  const unsigned char d = b(i + 1);
  if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d >= 0xA0) || (c == 0xF0 && d < 0x90) || (c == 0xF4 && d >= 0x90)) return 0;
  return n;
}

// Errors are one line: control characters and bytes that are not UTF-8 from user text (keys,
// names, paths) are escaped, and a message quoting megabytes of input is cut.
std::string oneLine(const std::string& text) {
  constexpr std::size_t kMaxChars = 2000;
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= kMaxChars) {
      out += "... (" + std::to_string(text.size() - i) + " more bytes)";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      if (const std::size_t n = utf8Length(text, i)) {
        out.append(text, i, n);
        i += n;
        continue;
      }
    }
    ++i;
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f || c >= 0x80) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out;
}

void printError(const std::string& message) { std::fprintf(stderr, "glint: error: %s\n", oneLine(message).c_str()); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"glint: OpenGL's classic lighting and shading, rendered exactly"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "glint 0.1.0");

  std::string scenePath, out = "glint.png";
  SceneOverrides overrides;
  RenderFlags renderFlags;
  auto* render = app.add_subcommand("render", "Render a scene (default: the embedded demo scene) to a PNG or OpenEXR");
  render->add_option("SCENE", scenePath, "Scene file (JSON); omit for the embedded default scene");
  render->add_option("-o,--output", out,
                     "Output image, its format by extension: .png, .exr (float), .jpg/.jpeg (quality 95), .ppm (P6), .pfm "
                     "(float); no extension: PNG (default glint.png)");
  addOverrides(render, overrides);
  render->add_option("--threads", renderFlags.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  auto* tileOption = render->add_option("--tile", renderFlags.tile,
                     "Render only strip I of N horizontal strips (1 <= I <= N <= height) into a strip file for glint merge");
  render->add_flag("-q,--quiet", renderFlags.quiet, "No progress bar or progress lines (warnings and errors are still printed)");
  render->add_option("--term", renderFlags.term,
                     "Draw a teaching view instead: n_dot_l, n_dot_h, attenuation or spot of one light per fragment, "
                     "in false colour, or light_count: how many lights light culling kept per 16-pixel cell "
                     "(docs/explain.md#teaching-views)")
      ->check(CLI::IsMember([] {
        auto names = namesOf(kTermViewNames);
        names.push_back("light_count");
        return names;
      }()));
  render->add_option("--term-light", renderFlags.termLight, "The light of --term: its index in the scene's lights (default 0)");
  render->add_option("--solution", renderFlags.solution,
                     "Draw this radiosity solution (from glint radiosity) with the scene's camera instead of solving");
  addBackendOption(render, overrides,
                   "raster (the software rasterizer), gl (OpenGL 3.3 through EGL), trace (Whitted ray tracing), path "
                   "(path tracing) or radiosity; default: the scene's render.backend");

  std::string radiosityPath, radiosityOut;
  int radiosityThreads = 0;
  bool radiosityQuiet = false;
  auto* radiosityCmd = app.add_subcommand("radiosity", "Solve a scene's radiosity (render.radiosity) and save the solution");
  radiosityCmd->add_option("SCENE", radiosityPath, "Scene file (JSON)")->required();
  radiosityCmd->add_option("-o,--output", radiosityOut, "Solution file: .json or .bin")->required();
  radiosityCmd->add_option("--threads", radiosityThreads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  radiosityCmd->add_flag("-q,--quiet", radiosityQuiet, "No progress lines");

  // -q for the commands below: their progress line (on a terminal, past a second) stays off.
  bool quiet = false;
  const auto addQuiet = [&quiet](CLI::App* cmd) { cmd->add_flag("-q,--quiet", quiet, "No progress line (warnings and errors are still printed)"); };
  std::string infoPath;
  auto* info = app.add_subcommand("info", "Validate a scene and list its objects, triangles, lights and materials");
  info->add_option("SCENE", infoPath, "Scene file (JSON)")->required();
  addQuiet(info);

  std::string benchPath;
  int frames = 20, benchThreads = 0;
  SceneOverrides benchOverrides;
  auto* bench = app.add_subcommand("bench", "Render N frames after a warm-up and report the median frame time");
  bench->add_option("SCENE", benchPath, "Scene file (JSON); omit for the default scene");
  bench->add_option("--frames", frames, "Frames to time (default 20)")->check(CLI::Range(1, 100000));
  bench->add_option("--threads", benchThreads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  addOverrides(bench, benchOverrides);
  addBackendOption(bench, benchOverrides, "raster or gl (a gl frame is draws + glFinish + glReadPixels)");
  addQuiet(bench);

  std::string shadersPath, shadersShading, shadersGlsl = "330", shadersDir = ".";
  auto* shaders = app.add_subcommand("shaders", "Write GLSL shaders and uniforms.json reproducing the scene's lighting");
  shaders->add_option("SCENE", shadersPath, "Scene file (JSON); omit for the embedded default scene");
  addShadingOption(shaders, shadersShading);
  shaders->add_option("--glsl", shadersGlsl, "GLSL version: 330 (default), 300es or 100")
      ->check(CLI::IsMember({"330", "300es", "100"}));
  shaders->add_option("-o,--output", shadersDir, "Output directory (default: the current one)");
  bool shadersLegacy = false, webLegacy = false;
  addLegacyMaterialsFlag(shaders, shadersLegacy);
  addQuiet(shaders);

  // export-web: a WebGL 2 page of the scene.
  std::string webPath, webDir;
  auto* exportWeb = app.add_subcommand("export-web", "Write DIR/index.html: the scene drawn with WebGL 2 by the gl backend's GLSL ES programs, with orbit controls");
  exportWeb->add_option("SCENE", webPath, "Scene file (JSON)")->required();
  exportWeb->add_option("-o,--output", webDir, "Output directory")->required();
  addLegacyMaterialsFlag(exportWeb, webLegacy);
  addQuiet(exportWeb);

  std::string viewPath, viewShots = ".";
  SceneOverrides viewOverrides;
  auto* viewCmd = app.add_subcommand("view", "Open a window on the scene (OpenGL); h in the window lists the keys");
  viewCmd->add_option("SCENE", viewPath, "Scene file (JSON), reloaded when it changes; omit for the default scene");
  addOverrides(viewCmd, viewOverrides);
  viewCmd->add_option("--screenshot-dir", viewShots, "Where s writes glint-view-NNNN.png (default: the current directory)");

  std::string mergeOut;
  std::vector<std::string> mergeParts;
  auto* merge = app.add_subcommand("merge", "Assemble the strips of glint render --tile into the whole image");
  merge->add_option("OUT", mergeOut, "The whole image: .png from PNG strips, .exr from OpenEXR strips")->required();
  merge->add_option("PARTS", mergeParts, "Every strip, in any order")->required();
  addQuiet(merge);

  std::string explainPath;
  int explainX = 0, explainY = 0;
  bool explainJsonOut = false;
  SceneOverrides explainOverrides;
  auto* explain = app.add_subcommand("explain", "Print the fragments and the lighting equation's terms that made pixel (X, Y)");
  explain->add_option("SCENE", explainPath, "Scene file (JSON)")->required();
  explain->add_option("X", explainX, "Column, 0 at the left")->required();
  explain->add_option("Y", explainY, "Row, 0 at the top (as the PNG stores it)")->required();
  addOverrides(explain, explainOverrides);
  addBackendOption(explain, explainOverrides, "raster or gl: whose rendered pixel to report (default: the scene's, if one of them)");
  explain->add_flag("--json", explainJsonOut, "One JSON object (docs/explain.md); its rgba8 is the pixel");

  std::string cmpA, cmpB, cmpPreset;
  CompareLimits limits;
  auto* compare = app.add_subcommand("compare", "Compare two PNGs; exit 1 when they differ beyond the limits");
  compare->add_option("A", cmpA, "First image")->required();
  compare->add_option("B", cmpB, "Second image")->required();
  auto* toleranceOption =
      compare->add_option("--tolerance", limits.tolerance, "Largest channel difference (0..255 levels) that still counts as equal (default 0)")
          ->check(CLI::Range(0, 255));
  auto* fractionOption =
      compare->add_option("--max-fraction", limits.maxFraction, "Fraction of pixels allowed over the tolerance (default 0)")
          ->check(CLI::Range(0.0, 1.0));
  double maxMean = 0.0;
  auto* meanOption =
      compare->add_option("--max-mean", maxMean, "Largest mean |difference| over all channels, in levels (default: no limit)")
          ->check(CLI::Range(0.0, 255.0));
  compare->add_option("--preset", cmpPreset,
                      "mesa: the Mesa differential suite's limits, --tolerance 3 --max-fraction 0.01 --max-mean 0.5 "
                      "(options given beside it win)")
      ->check(CLI::IsMember({"mesa"}));
  addQuiet(compare);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    printError(std::string(e.what()) + " (see glint --help)");
    return kExitUsage;
  }

  renderFlags.tiled = tileOption->count() > 0;
  try {
    if (*render) return cmdRender(scenePath, out, overrides, renderFlags);
    if (*merge) return cmdMerge(mergeOut, mergeParts, quiet);
    if (*radiosityCmd) return cmdRadiosity(radiosityPath, radiosityOut, radiosityThreads, radiosityQuiet);
    if (*info) return cmdInfo(infoPath, quiet);
    if (*bench) return cmdBench(benchPath, frames, benchThreads, benchOverrides, quiet);
    if (*shaders) return cmdShaders(shadersPath, shadersShading, shadersGlsl, shadersDir, shadersLegacy, quiet);
    if (*exportWeb) return cmdExportWeb(webPath, webDir, webLegacy, quiet);
    if (*viewCmd) return cmdView(viewPath, viewOverrides, viewShots);
    if (*explain) return cmdExplain(explainPath, explainX, explainY, explainOverrides, explainJsonOut);
    if (*compare) {
      CompareLimits l = cmpPreset == "mesa" ? kMesaLimits : CompareLimits{};
      if (toleranceOption->count()) l.tolerance = limits.tolerance;
      if (fractionOption->count()) l.maxFraction = limits.maxFraction;
      if (meanOption->count()) l.maxMean = maxMean;
      return cmdCompare(cmpA, cmpB, l, quiet);
    }
  } catch (const glint::Error& e) {
    printError(e.text());
    return e.kind() == ErrorKind::Io ? kExitFailure : kExitUsage;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "glint: error: out of memory\n");
    return kExitFailure;
  } catch (const std::exception& e) {
    printError(e.what());
    return kExitFailure;
  }
  return kExitUsage;
}
