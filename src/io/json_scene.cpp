// The scene format (docs/scene-format.md): strict JSON, every field optional with OpenGL's default,
// every error naming the file and the JSON path. The sections are read here; values by
// json_reader, shapes by json_shapes, model files by json_models.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>
#include <glint/texture.h>

#include "core/text.h"
#include "io/json_models.h"
#include "io/json_reader.h"
#include "io/input_file.h"
#include "io/json_shapes.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace glint {

namespace {

using namespace json_io;

constexpr int kMaxImageSize = 16384;
constexpr float kMaxProjectionScale = 1e30f;    // the largest entry a projection matrix may have
constexpr float kMaxCameraCoordinate = 1e18f;   // as for models: squares stay within a float
constexpr std::uintmax_t kMaxSceneFileBytes = 64u << 20;

class SceneReader : public JsonReader {
public:
  SceneReader(std::string file, std::filesystem::path baseDir, ImportReport* report, LoadProgress progress,
              SceneLoadOptions options = {})
      : JsonReader(std::move(file)), baseDir_(baseDir), models_(*this, std::move(baseDir), report), report_(report),
        progress_(std::move(progress)), options_(options) {}

  // --- sections -----------------------------------------------------------------------------
  void image(const json& j, const std::string& path, ImageSettings& im) const {
    allowKeys(j, path, {"width", "height", "background", "encoding", "exposure", "exr"});
    if (j.contains("width")) im.width = integer(j["width"], path + "/width", 1, kMaxImageSize);
    if (j.contains("height")) im.height = integer(j["height"], path + "/height", 1, kMaxImageSize);
    if (j.contains("background")) im.background = color(j["background"], path + "/background");
    if (j.contains("encoding"))
      im.encoding = choice<Encoding>(j["encoding"], path + "/encoding", {{"linear", Encoding::Linear}, {"srgb", Encoding::Srgb}});
    if (j.contains("exposure")) im.exposure = positive(j["exposure"], path + "/exposure");
    if (j.contains("exr")) im.exr = choice<ExrPixels>(j["exr"], path + "/exr", {{"half", ExrPixels::Half}, {"float", ExrPixels::Float}});
  }

  void camera(const json& j, const std::string& path, Camera& c) const {
    requireObject(j, path);
    if (j.contains("projection"))
      c.projection = choice<Projection>(j["projection"], path + "/projection",
                                        {{"perspective", Projection::Perspective}, {"orthographic", Projection::Orthographic}});
    if (c.projection == Projection::Perspective)
      allowKeys(j, path, {"eye", "center", "up", "projection", "fovy", "aspect", "near", "far", "fit"});
    else
      allowKeys(j, path, {"eye", "center", "up", "projection", "left", "right", "bottom", "top", "near", "far", "fit"});
    if (j.contains("fit")) c.fit = boolean(j["fit"], path + "/fit");
    if (c.fit)
      for (const char* key : {"near", "far"})
        if (j.contains(key))
          fail(path + "/" + key, std::string("\"fit\": true sets ") + key + " from the scene's bounds; remove one of them");
    if (j.contains("eye")) c.eye = point(j["eye"], path + "/eye");
    if (j.contains("center")) c.center = point(j["center"], path + "/center");
    if (j.contains("up")) c.up = vec3(j["up"], path + "/up");
    if (c.center == c.eye) fail(path + "/center", "the camera's center must differ from its eye");
    if (!upIsUsable(c)) fail(path + "/up", "the up vector must not be zero or parallel to the viewing direction");
    if (c.projection == Projection::Perspective) {
      if (j.contains("fovy")) {
        c.fovy = finiteFloat(j["fovy"], path + "/fovy");
        if (!(c.fovy > 0.0f && c.fovy < 180.0f)) fail(path + "/fovy", fmtNumber(c.fovy) + " must be in (0, 180) degrees");
      }
      // gluPerspective's f = cot(fovy / 2) and f / aspect must be finite (not a degenerate projection).
      const float f = 1.0f / std::tan(glm::radians(c.fovy) / 2.0f);
      if (!(f < kMaxProjectionScale))
        fail(path + "/fovy", fmtNumber(c.fovy) + " degrees is too narrow: the projection overflows (at least 1e-3 works)");
      if (j.contains("aspect")) {
        c.aspect = positive(j["aspect"], path + "/aspect");
        if (!(f / *c.aspect < kMaxProjectionScale && f * *c.aspect < kMaxProjectionScale))
          fail(path + "/aspect", fmtNumber(*c.aspect) + " makes the projection overflow");
      }
      if (j.contains("near")) c.near = finiteFloat(j["near"], path + "/near");
      if (j.contains("far")) c.far = finiteFloat(j["far"], path + "/far");
      if (!(c.near > 0.0f)) fail(path + "/near", fmtNumber(c.near) + " must be greater than 0 for a perspective camera");
      if (!(c.far > c.near)) fail(path + "/far", fmtNumber(c.far) + " must be greater than near (" + fmtNumber(c.near) + ")");
      // Window depth is 1 - ~2 near / distance: past 2^24 times near it rounds to the clear depth.
      if (double(c.far) / double(c.near) > double(1 << 24))
        warn(path + "/far", "far / near = " + fmtShort(double(c.far) / double(c.near)) + ": beyond about " +
                                fmtShort(double(c.near) * double(1 << 24)) +
                                " (1.68e+07 times near) every depth rounds to the clear depth and nothing is drawn there");
    } else {
      if (j.contains("left")) c.left = finiteFloat(j["left"], path + "/left");
      if (j.contains("right")) c.right = finiteFloat(j["right"], path + "/right");
      if (j.contains("bottom")) c.bottom = finiteFloat(j["bottom"], path + "/bottom");
      if (j.contains("top")) c.top = finiteFloat(j["top"], path + "/top");
      if (j.contains("near")) c.near = finiteFloat(j["near"], path + "/near");
      if (j.contains("far")) c.far = finiteFloat(j["far"], path + "/far");
      if (c.left == c.right) fail(path + "/right", "left and right must differ (glOrtho)");
      if (c.bottom == c.top) fail(path + "/top", "bottom and top must differ (glOrtho)");
      if (c.near == c.far) fail(path + "/far", "near and far must differ (glOrtho)");
      // glOrtho's 2 / (right - left) and the like must be finite and non-zero.
      auto span = [&](float lo, float hi, const char* key) {
        const float d = hi - lo;
        if (!(std::fabs(d) < 3e38f) || !(std::fabs(2.0f / d) < kMaxProjectionScale) || 2.0f / d == 0.0f)
          fail(path + "/" + key, "the planes are too close or too far apart: the projection is degenerate");
      };
      span(c.left, c.right, "right");
      span(c.bottom, c.top, "top");
      span(c.near, c.far, "far");
    }
  }

  // A camera position: a vec3 within kMaxCameraCoordinate.
  glm::vec3 point(const json& j, const std::string& path) const {
    const glm::vec3 p = vec3(j, path);
    for (int i = 0; i < 3; ++i)
      if (std::fabs(p[i]) > kMaxCameraCoordinate)
        fail(path + "/" + std::to_string(i), fmtNumber(p[i]) + " is out of range (camera coordinates are at most 1e18 in magnitude)");
    return p;
  }

  // Once per scene, on stderr: "glint: warning: FILE: PATH: MESSAGE".
  void warn(const std::string& path, const std::string& message) const {
    printWarning(file() + ": " + path + ": " + message);
  }

  void render(const json& j, const std::string& path, RenderSettings& r) const {
    allowKeys(j, path, {"backend", "shading", "reflection", "cull", "normalize", "polygon_mode", "sort_transparent", "outline", "shadows", "shadow_map", "light_culling", "raster", "gl", "trace", "path", "radiosity"});
    if (j.contains("backend")) r.backend = choice(j["backend"], path + "/backend", kBackendNames);
    if (j.contains("shading")) r.shading = shading(j["shading"], path + "/shading");
    if (j.contains("reflection")) r.reflection = choice(j["reflection"], path + "/reflection", kReflectionNames);
    if (j.contains("cull"))
      r.cull = choice<Cull>(j["cull"], path + "/cull", {{"none", Cull::None}, {"back", Cull::Back}, {"front", Cull::Front}});
    if (j.contains("normalize")) r.normalize = choice(j["normalize"], path + "/normalize", kNormalizeNames);
    if (j.contains("polygon_mode")) r.polygonMode = polygonModes(j["polygon_mode"], path + "/polygon_mode");
    if (j.contains("sort_transparent")) r.sortTransparent = boolean(j["sort_transparent"], path + "/sort_transparent");
    if (j.contains("outline")) r.outline = outline(j["outline"], path + "/outline");
    if (j.contains("light_culling")) r.lightCulling = boolean(j["light_culling"], path + "/light_culling");
    if (j.contains("shadows"))
      r.shadows = choice<Shadows>(j["shadows"], path + "/shadows", {{"none", Shadows::None}, {"map", Shadows::Map}});
    if (j.contains("shadow_map")) {
      const std::string p = path + "/shadow_map";
      const json& m = j["shadow_map"];
      requireObject(m, p);
      allowKeys(m, p, {"resolution", "bias", "slope_bias", "pcf"});
      if (m.contains("resolution")) r.shadowMap.resolution = integer(m["resolution"], p + "/resolution", 16, 8192);
      if (m.contains("bias")) r.shadowMap.bias = numberIn(m["bias"], p + "/bias", 0, 100);
      if (m.contains("slope_bias")) r.shadowMap.slopeBias = numberIn(m["slope_bias"], p + "/slope_bias", 0, 100);
      if (m.contains("pcf")) {
        r.shadowMap.pcf = integer(m["pcf"], p + "/pcf", 1, 5);
        if (r.shadowMap.pcf % 2 == 0) fail(p + "/pcf", std::to_string(r.shadowMap.pcf) + " must be 1, 3 or 5 (an odd kernel centred on the texel)");
      }
    }
    // Each backend's own section.
    if (j.contains("raster")) {
      const std::string p = path + "/raster";
      allowKeys(j["raster"], p, {"threads"});
      if (j["raster"].contains("threads")) r.raster.threads = integer(j["raster"]["threads"], p + "/threads", 0, 1024);
    }
    if (j.contains("gl")) {
      const std::string p = path + "/gl";
      allowKeys(j["gl"], p, {"display", "lighting"});
      if (j["gl"].contains("display"))
        r.gl.display = choice<GlDisplay>(j["gl"]["display"], p + "/display", {{"best", GlDisplay::Best}, {"mesa", GlDisplay::Mesa}});
      if (j["gl"].contains("lighting"))
        r.gl.lighting = choice<GlLighting>(j["gl"]["lighting"], p + "/lighting",
                                           {{"forward", GlLighting::Forward}, {"clustered", GlLighting::Clustered}, {"deferred", GlLighting::Deferred}});
    }
    if (j.contains("trace")) {
      const std::string p = path + "/trace";
      const json& t = j["trace"];
      allowKeys(t, p, {"samples", "max_depth", "light_samples", "shadows"});
      if (t.contains("samples")) r.trace.samples = integer(t["samples"], p + "/samples", 1, 65536);
      if (t.contains("max_depth")) r.trace.maxDepth = integer(t["max_depth"], p + "/max_depth", 0, 64);
      if (t.contains("light_samples")) r.trace.lightSamples = integer(t["light_samples"], p + "/light_samples", 1, 4096);
      if (t.contains("shadows")) r.trace.shadows = boolean(t["shadows"], p + "/shadows");
    }
    if (j.contains("path")) {
      const std::string p = path + "/path";
      const json& t = j["path"];
      allowKeys(t, p, {"samples", "max_depth"});
      if (t.contains("samples")) r.path.samples = integer(t["samples"], p + "/samples", 1, 1 << 20);
      if (t.contains("max_depth")) r.path.maxDepth = integer(t["max_depth"], p + "/max_depth", 1, 1024);
    }
    if (j.contains("radiosity")) radiosity(j["radiosity"], path + "/radiosity", r.radiosity);
  }

  // render.outline (docs/scene-format.md#outline): each mode takes only its own parameters.
  Outline outline(const json& j, const std::string& path) const {
    requireObject(j, path);
    allowKeys(j, path, {"mode", "width", "color", "depth_threshold", "crease_angle", "threshold"});
    Outline o;
    if (j.contains("mode"))
      o.mode = choice<OutlineMode>(j["mode"], path + "/mode", {{"image", OutlineMode::Image}, {"object", OutlineMode::Object}});
    const bool image = o.mode == OutlineMode::Image;
    for (const char* key : {"width", "depth_threshold", "crease_angle"})
      if (!image && j.contains(key)) fail(path + "/" + key, "applies to mode \"image\" (mode \"object\" takes threshold)");
    if (image && j.contains("threshold"))
      fail(path + "/threshold", "applies to mode \"object\" (mode \"image\" takes width, depth_threshold and crease_angle)");
    if (j.contains("width")) o.width = numberIn(j["width"], path + "/width", 1, kMaxOutlineWidth);
    if (j.contains("color")) {
      o.color = color(j["color"], path + "/color");
      for (int k = 0; k < 4; ++k)
        if (!(o.color[k] >= 0.0f && o.color[k] <= 1.0f))
          fail(path + "/color/" + std::to_string(k), fmtNumber(o.color[k]) + " is outside [0, 1]");
    }
    if (j.contains("depth_threshold")) {
      o.depthThreshold = numberIn(j["depth_threshold"], path + "/depth_threshold", 0, 1000);
      if (!(o.depthThreshold > 0.0f)) fail(path + "/depth_threshold", "must be positive (a relative jump in eye depth)");
    }
    if (j.contains("crease_angle")) o.creaseAngle = numberIn(j["crease_angle"], path + "/crease_angle", 0, 180);
    if (j.contains("threshold")) o.threshold = numberIn(j["threshold"], path + "/threshold", 0, 1);
    return o;
  }

  // glPolygonMode: one mode for both faces ("line"), or {"front": ..., "back": ...}, each fill by default.
  PolygonModes polygonModes(const json& j, const std::string& path) const {
    PolygonModes m;
    if (j.is_string()) {
      m.front = m.back = choice(j, path, kPolygonModeNames);
      return m;
    }
    if (!j.is_object())
      fail(path, std::string("expected a string (\"fill\", \"line\" or \"point\") or an object with front and back, got ") +
                     typeName(j));
    allowKeys(j, path, {"front", "back"});
    if (j.contains("front")) m.front = choice(j["front"], path + "/front", kPolygonModeNames);
    if (j.contains("back")) m.back = choice(j["back"], path + "/back", kPolygonModeNames);
    return m;
  }

  void radiosity(const json& t, const std::string& p, RadiositySettings& r) const {
    allowKeys(t, p, {"patch_size", "refine", "refine_levels", "form_factors", "samples", "hemicube_resolution", "solver",
                     "tolerance", "max_iterations", "epsilon", "max_depth", "light_samples", "show_mesh", "display"});
    if (t.contains("patch_size")) r.patchSize = positive(t["patch_size"], p + "/patch_size");
    if (t.contains("refine")) {
      r.refine = finiteFloat(t["refine"], p + "/refine");
      if (!(r.refine >= 0.0f)) fail(p + "/refine", fmtNumber(r.refine) + " must be 0 (off) or positive");
    }
    if (t.contains("refine_levels")) r.refineLevels = integer(t["refine_levels"], p + "/refine_levels", 0, 8);
    if (t.contains("form_factors")) r.formFactors = choice(t["form_factors"], p + "/form_factors", kFormFactorNames);
    if (t.contains("samples")) r.samples = integer(t["samples"], p + "/samples", 1, 4096);
    if (t.contains("hemicube_resolution"))
      r.hemicubeResolution = integer(t["hemicube_resolution"], p + "/hemicube_resolution", 8, 4096);
    if (r.hemicubeResolution % 2 != 0)
      fail(p + "/hemicube_resolution", std::to_string(r.hemicubeResolution) + " must be even (the side faces are half as high)");
    if (t.contains("solver")) r.solver = choice(t["solver"], p + "/solver", kRadiositySolverNames);
    if (t.contains("tolerance")) {
      r.tolerance = positive(t["tolerance"], p + "/tolerance");
      if (!(r.tolerance < 1.0f)) fail(p + "/tolerance", fmtNumber(r.tolerance) + " must be below 1 (a share of the emitted power)");
    }
    if (t.contains("max_iterations")) r.maxIterations = integer(t["max_iterations"], p + "/max_iterations", 1, 100000000);
    if (t.contains("epsilon")) r.epsilon = positive(t["epsilon"], p + "/epsilon");
    if (t.contains("max_depth")) r.maxDepth = integer(t["max_depth"], p + "/max_depth", 0, 12);
    if (t.contains("light_samples")) r.lightSamples = integer(t["light_samples"], p + "/light_samples", 1, 4096);
    if (t.contains("show_mesh")) r.showMesh = boolean(t["show_mesh"], p + "/show_mesh");
    if (t.contains("display")) {
      r.display = choice<Backend>(t["display"], p + "/display", {{"raster", Backend::Raster}, {"gl", Backend::Gl}});
    }
  }

  Shading shading(const json& j, const std::string& path) const {
    return choice(j, path, kShadingNames);
  }

  void lightModel(const json& j, const std::string& path, LightModel& m) const {
    allowKeys(j, path, {"ambient", "local_viewer", "two_side", "color_control", "color_material"});
    if (j.contains("color_material")) m.colorMaterial = colorMaterial(j["color_material"], path + "/color_material");
    if (j.contains("ambient")) m.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("local_viewer")) m.localViewer = boolean(j["local_viewer"], path + "/local_viewer");
    if (j.contains("two_side")) m.twoSide = boolean(j["two_side"], path + "/two_side");
    if (j.contains("color_control"))
      m.colorControl = choice<ColorControl>(j["color_control"], path + "/color_control",
                                            {{"single", ColorControl::Single}, {"separate_specular", ColorControl::SeparateSpecular}});
  }

  // glColorMaterial (§2.14.3): a mode name (face front_and_back, GL's default), or
  // {"mode": NAME, "face": "front" | "back" | "front_and_back"}; "none" disables it.
  ColorMaterial colorMaterial(const json& j, const std::string& path) const {
    ColorMaterial cm;
    if (j.is_string()) {
      cm.mode = choice(j, path, kColorMaterialNames);
      return cm;
    }
    if (!j.is_object()) fail(path, std::string("expected a mode name or an object {\"mode\", \"face\"}, got ") + typeName(j));
    allowKeys(j, path, {"mode", "face"});
    if (!j.contains("mode")) fail(path + "/mode", "missing: the colour material's mode");
    cm.mode = choice(j["mode"], path + "/mode", kColorMaterialNames);
    if (j.contains("face")) cm.face = choice(j["face"], path + "/face", kFaceNames);
    return cm;
  }

  // glFog (OpenGL 2.1 §3.10): present, even empty, enables fog with GL's defaults.
  Fog fog(const json& j, const std::string& path) const {
    allowKeys(j, path, {"mode", "start", "end", "density", "color"});
    Fog f;
    if (j.contains("mode")) f.mode = choice(j["mode"], path + "/mode", kFogModeNames);
    if (j.contains("start")) f.start = finiteFloat(j["start"], path + "/start");
    if (j.contains("end")) f.end = finiteFloat(j["end"], path + "/end");
    if (j.contains("density")) {
      f.density = finiteFloat(j["density"], path + "/density");
      if (!(f.density >= 0.0f)) fail(path + "/density", fmtNumber(f.density) + " must be at least 0 (glFog: GL_INVALID_VALUE)");
    }
    if (j.contains("color")) {
      f.color = color(j["color"], path + "/color");
      for (int k = 0; k < 4; ++k)
        if (!(f.color[k] >= 0.0f && f.color[k] <= 1.0f))
          fail(path + "/color", "component " + std::to_string(k) + " is " + fmtNumber(f.color[k]) +
                                    ": fog colour components must be in [0, 1] (glFog would clamp it)");
    }
    if (f.mode == FogMode::Linear && f.start == f.end)
      fail(path + "/end", "linear fog needs end different from start (both are " + fmtNumber(f.start) +
                              "): the factor (end - c) / (end - start) divides by zero");
    return f;
  }

  Material material(const json& j, const std::string& path) const {
    allowKeys(j, path,
              {"ambient", "diffuse", "specular", "emission", "shininess", "reflective", "transmissive", "ior", "pbr", "texture", "emission_texture", "alpha_mode", "alpha_cutoff",
               "reflection", "base_color", "metallic", "roughness", "emissive", "ao", "normal_scale", "occlusion_strength",
               "metallic_roughness_texture", "normal_texture", "occlusion_texture", "toon"});
    Material m;
    if (j.contains("ambient")) m.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("diffuse")) m.diffuse = color(j["diffuse"], path + "/diffuse");
    if (j.contains("specular")) m.specular = color(j["specular"], path + "/specular");
    if (j.contains("emission")) m.emission = color(j["emission"], path + "/emission");
    if (j.contains("shininess")) m.shininess = numberIn(j["shininess"], path + "/shininess", 0, 128);
    if (j.contains("reflective")) m.reflective = unitColor(j["reflective"], path + "/reflective");
    if (j.contains("transmissive")) m.transmissive = unitColor(j["transmissive"], path + "/transmissive");
    if (j.contains("ior")) m.ior = numberIn(j["ior"], path + "/ior", 1, 10);
    if (j.contains("reflection")) m.reflection = choice(j["reflection"], path + "/reflection", kReflectionNames);
    // The metallic-roughness keys, on the material itself or grouped under "pbr" (not both).
    const bool flat = j.contains("base_color") || j.contains("metallic") || j.contains("roughness") ||
                      j.contains("emissive") || j.contains("ao") || j.contains("normal_scale") || j.contains("occlusion_strength");
    if (j.contains("pbr")) {
      if (flat) fail(path + "/pbr", "give the metallic-roughness keys (base_color, metallic, roughness, emissive, ao, normal_scale, "
                                    "occlusion_strength) either here or on the material, not both");
      m.pbr = pbr(j["pbr"], path + "/pbr");
    } else if (flat || m.reflection == Reflection::Ggx) {
      m.pbr = pbr(j, path, true);
    }
    if (j.contains("toon")) m.toon = toon(j["toon"], path + "/toon");
    if (j.contains("texture")) m.texture = texture(j["texture"], path + "/texture");
    if (j.contains("emission_texture")) {
      const json& e = j["emission_texture"];
      if (e.is_object() && e.contains("env")) fail(path + "/emission_texture/env", "an emission texture is added, it has no env");
      if (e.is_object() && e.contains("transform"))
        fail(path + "/emission_texture/transform",
             "an emission texture is sampled where \"texture\" is: give the transform to \"texture\"");
      m.emissionTexture = texture(e, path + "/emission_texture");
      auto& linear = linearTextures_[m.emissionTexture->image.get()];
      if (!linear) linear = linearizedImage(*m.emissionTexture->image);
      m.emissionTexture->image = linear;
    }
    // The metallic-roughness maps (docs/scene-format.md#material-maps): linear data, sampled where
    // "texture" is.
    for (auto [key, slot] : {std::pair{"metallic_roughness_texture", &Material::metallicRoughnessTexture},
                             std::pair{"normal_texture", &Material::normalTexture}, std::pair{"occlusion_texture", &Material::occlusionTexture}}) {
      if (!j.contains(key)) continue;
      const json& e = j[key];
      const std::string kp = path + "/" + key;
      if (e.is_object() && e.contains("env")) fail(kp + "/env", "a material map is an input of the GGX model, it has no env");
      if (e.is_object() && e.contains("transform"))
        fail(kp + "/transform", "a material map is sampled where \"texture\" is: give the transform to \"texture\"");
      m.*slot = texture(e, kp);
    }
    if (j.contains("alpha_mode")) m.alphaMode = choice(j["alpha_mode"], path + "/alpha_mode", kAlphaModeNames);
    if (j.contains("alpha_cutoff")) {
      m.alphaCutoff = numberIn(j["alpha_cutoff"], path + "/alpha_cutoff", 0, 1);
      if (m.alphaMode != AlphaMode::Mask)
        fail(path + "/alpha_cutoff", std::string("applies to \"alpha_mode\": \"mask\" only (this material's is \"") +
                                         nameOf(m.alphaMode) + "\")");
    }
    return m;
  }

  // material.texture: an image file's name, or {path, env, filter, mag_filter, wrap, transform}
  // (docs/scene-format.md#texture). Each file is read once per scene.
  Texture texture(const json& j, const std::string& path) const {
    Texture t;
    const json* file = &j;
    std::string filePath = path;
    if (j.is_object()) {
      allowKeys(j, path, {"path", "env", "filter", "mag_filter", "wrap", "transform"});
      if (j.contains("transform")) t.matrix = transform(j["transform"], path + "/transform");
      if (!j.contains("path")) fail(path + "/path", "missing: the texture's image file");
      file = &j["path"];
      filePath = path + "/path";
      if (j.contains("env")) t.env = choice(j["env"], path + "/env", kTextureEnvNames);
      if (j.contains("filter")) t.minFilter = choice(j["filter"], path + "/filter", kTextureFilterNames);
      if (j.contains("mag_filter")) {
        t.magFilter = choice(j["mag_filter"], path + "/mag_filter", kTextureFilterNames);
        if (t.magFilter != TextureFilter::Nearest && t.magFilter != TextureFilter::Linear)
          fail(path + "/mag_filter", std::string("\"") + nameOf(t.magFilter) +
                                         "\" is a minification filter: magnification is \"nearest\" or \"linear\"");
      }
      if (j.contains("wrap")) {
        const json& w = j["wrap"];
        if (w.is_array()) {
          if (w.size() != 2) fail(path + "/wrap", "expected one wrap mode or two, [s, t]");
          t.wrapS = choice(w[0], path + "/wrap/0", kTextureWrapNames);
          t.wrapT = choice(w[1], path + "/wrap/1", kTextureWrapNames);
        } else {
          t.wrapS = t.wrapT = choice(w, path + "/wrap", kTextureWrapNames);
        }
      }
    } else if (!j.is_string()) {
      fail(path, std::string("expected an image file's name or a texture object, got ") + typeName(j));
    }
    const std::string name = string(*file, filePath);
    if (name.empty()) fail(filePath, "the texture's image file name is empty");
    const std::filesystem::path resolved = baseDir_ / name;
    auto it = textures_.find(resolved.string());
    if (it == textures_.end()) {
      try {
        it = textures_.emplace(resolved.string(), loadTextureImage(resolved)).first;
      } catch (const Error& e) {
        fail(filePath, e.message() + " (" + resolved.string() + ")");
      }
    }
    t.image = it->second;
    return t;
  }

  // Toon shading's parameters (docs/scene-format.md#toon).
  ToonMaterial toon(const json& j, const std::string& path) const {
    requireObject(j, path);
    allowKeys(j, path, {"bands", "specular_threshold", "colors", "threshold"});
    ToonMaterial t;
    if (j.contains("bands")) {
      t.bands = floats(j["bands"], path + "/bands", 1, kMaxToonBands);
      for (std::size_t i = 0; i < t.bands.size(); ++i) {
        const std::string at = path + "/bands/" + std::to_string(i);
        if (!(t.bands[i] > 0.0f && t.bands[i] <= 1.0f)) fail(at, "a band threshold on n.L is in (0, 1]");
        if (i > 0 && !(t.bands[i] > t.bands[i - 1])) fail(at, "the band thresholds ascend");
      }
    }
    if (j.contains("specular_threshold"))
      t.specularThreshold = numberIn(j["specular_threshold"], path + "/specular_threshold", 0, 2);
    if (j.contains("colors")) {
      const json& c = j["colors"];
      if (!c.is_array() || c.size() != 2) fail(path + "/colors", "expected two colours: below and at or above the threshold");
      t.twoColor = true;
      for (int k = 0; k < 2; ++k) t.colors[k] = glm::vec3(color(c[std::size_t(k)], path + "/colors/" + std::to_string(k)));
      if (j.contains("bands")) fail(path + "/bands", "give bands or colors, not both");
    }
    if (j.contains("threshold")) {
      if (!t.twoColor) fail(path + "/threshold", "the threshold goes with colors (two-colour toon shading)");
      t.threshold = numberIn(j["threshold"], path + "/threshold", -1, 1);
    }
    return t;
  }

  // glTF's metallic-roughness factors, for the physically based backends (docs/scene-format.md#pbr).
  // `inMaterial`: the keys sit on the material object itself (whose other keys material() checks).
  PbrMaterial pbr(const json& j, const std::string& path, bool inMaterial = false) const {
    if (!inMaterial) allowKeys(j, path, {"base_color", "metallic", "roughness", "emissive", "ao", "normal_scale", "occlusion_strength"});
    PbrMaterial p;
    if (j.contains("base_color")) {
      const std::string bp = path + "/base_color";
      const std::vector<float> v = floats(j["base_color"], bp, 3, 4);
      for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i] < 0.0f || v[i] > 1.0f) fail(bp + "/" + std::to_string(i), fmtNumber(v[i]) + " is outside [0, 1]");
      p.baseColor = {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
    }
    if (j.contains("metallic")) p.metallic = numberIn(j["metallic"], path + "/metallic", 0, 1);
    if (j.contains("roughness")) p.roughness = numberIn(j["roughness"], path + "/roughness", 0, 1);
    if (j.contains("emissive")) {
      p.emissive = vec3(j["emissive"], path + "/emissive");
      for (int i = 0; i < 3; ++i)
        if (p.emissive[i] < 0.0f) fail(path + "/emissive/" + std::to_string(i), fmtNumber(p.emissive[i]) + " is negative");
    }
    if (j.contains("ao")) p.ao = numberIn(j["ao"], path + "/ao", 0, 1);
    if (j.contains("normal_scale")) p.normalScale = numberIn(j["normal_scale"], path + "/normal_scale", -1000, 1000);
    if (j.contains("occlusion_strength")) p.occlusionStrength = numberIn(j["occlusion_strength"], path + "/occlusion_strength", 0, 1);
    return p;
  }

  Light light(const json& j, const std::string& path) const {
    allowKeys(j, path, {"enabled", "position", "frame", "transform", "ambient", "diffuse", "specular", "spot_direction",
                        "spot_exponent", "spot_cutoff", "attenuation", "radius", "intensity", "shadow", "range"});
    Light l;
    if (j.contains("enabled")) l.enabled = boolean(j["enabled"], path + "/enabled");
    if (j.contains("position")) l.position = vec4(j["position"], path + "/position");
    if (l.position.w == 0.0f && glm::vec3(l.position) == glm::vec3(0.0f))
      fail(path + "/position", "a directional light (w = 0) needs a non-zero direction");
    if (j.contains("frame"))
      l.frame = choice<LightFrame>(j["frame"], path + "/frame", {{"eye", LightFrame::Eye}, {"world", LightFrame::World}});
    if (j.contains("transform")) l.transform = transform(j["transform"], path + "/transform");
    if (j.contains("ambient")) l.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("diffuse")) l.diffuse = color(j["diffuse"], path + "/diffuse");
    if (j.contains("specular")) l.specular = color(j["specular"], path + "/specular");
    if (j.contains("spot_direction")) {
      l.spotDirection = vec3(j["spot_direction"], path + "/spot_direction");
      if (l.spotDirection == glm::vec3(0.0f)) fail(path + "/spot_direction", "the spot direction must not be zero");
    }
    if (j.contains("spot_exponent")) l.spotExponent = numberIn(j["spot_exponent"], path + "/spot_exponent", 0, 128);
    if (j.contains("spot_cutoff")) {
      // glLight: GL_INVALID_VALUE unless the cutoff is in [0, 90] or exactly 180.
      double c = number(j["spot_cutoff"], path + "/spot_cutoff");
      if (!((c >= 0.0 && c <= 90.0) || c == 180.0))
        fail(path + "/spot_cutoff", fmtNumber(c) + " is outside [0, 90] and is not 180");
      l.spotCutoff = float(c);
    }
    if (j.contains("attenuation")) {
      const std::string p = path + "/attenuation";
      auto a = floats(j["attenuation"], p, 3, 3);
      for (int i = 0; i < 3; ++i)
        if (a[std::size_t(i)] < 0.0f) fail(p + "/" + std::to_string(i), fmtNumber(a[std::size_t(i)]) + " is negative");
      if (a[0] == 0.0f && a[1] == 0.0f && a[2] == 0.0f) fail(p, "the attenuation factors must not all be zero");
      l.attenuation = {a[0], a[1], a[2]};
    }
    if (j.contains("intensity")) l.intensity = numberIn(j["intensity"], path + "/intensity", 0, 1e30);
    if (j.contains("shadow")) l.shadow = boolean(j["shadow"], path + "/shadow");
    if (j.contains("radius")) {
      l.radius = numberIn(j["radius"], path + "/radius", 0, 1e30);
      if (l.position.w == 0.0f && l.radius > 0.0f)
        fail(path + "/radius", "a directional light (w = 0) has no size: radius applies to point and spot lights");
    }
    if (j.contains("range")) {
      l.range = positive(j["range"], path + "/range");
      if (l.position.w == 0.0f)
        fail(path + "/range", "a directional light (w = 0) is at no distance: range applies to point and spot lights");
    }
    return l;
  }

  Material materialRef(const json& j, const std::string& path, const std::map<std::string, Material>& defined) const {
    if (j.is_string()) {
      auto it = defined.find(j.get<std::string>());
      if (it == defined.end()) fail(path, "material \"" + j.get<std::string>() + "\" is not defined in /materials");
      return it->second;
    }
    if (j.is_object()) return material(j, path);
    fail(path, std::string("expected a material name or an inline material object, got ") + typeName(j));
  }

  // An object as the file gives it, checked; its shape is built in a second pass, once the whole
  // scene's procedural triangles are counted.
  struct ObjectSpec {
    Object object;
    std::string path;
    std::optional<ShapeSpec> shape;  // a procedural shape
    std::optional<ModelRef> model;   // or a model file
  };

  ObjectSpec objectSpec(const json& oj, const std::string& p, std::size_t i, const Scene& s) const {
    allowKeys(oj, p, {"name", "shape", "material", "back_material", "shading", "color_material", "color", "transform"});
    ObjectSpec spec;
    spec.path = p;
    Object& obj = spec.object;
    obj.name = oj.contains("name") ? string(oj["name"], p + "/name") : "object " + std::to_string(i);
    if (!oj.contains("shape")) fail(p + "/shape", "missing: every object needs a shape");
    if (oj.contains("material")) obj.material = materialRef(oj["material"], p + "/material", s.materials);
    if (oj.contains("back_material")) {
      obj.backMaterial = materialRef(oj["back_material"], p + "/back_material", s.materials);
      if (obj.backMaterial->texture || obj.backMaterial->emissionTexture || obj.backMaterial->metallicRoughnessTexture ||
          obj.backMaterial->normalTexture || obj.backMaterial->occlusionTexture)
        fail(p + "/back_material", "a back material cannot have a texture, emission_texture or material map: GL binds one texture "
                                   "for both faces (give it to \"material\"; the back face shows it too)");
      if (obj.backMaterial->alphaMode != AlphaMode::Opaque)
        fail(p + "/back_material", "a back material cannot have an alpha_mode: GL has one alpha test and blend state for both "
                                   "faces (give it to \"material\"; the back face follows it)");
    }
    if (oj.contains("shading")) obj.shading = shading(oj["shading"], p + "/shading");
    if (oj.contains("color_material")) obj.colorMaterial = colorMaterial(oj["color_material"], p + "/color_material");
    if (oj.contains("color")) obj.color = color(oj["color"], p + "/color");
    if (oj.contains("transform")) obj.worldFromObject = transform(oj["transform"], p + "/transform");
    if (isModelShape(oj["shape"]))
      spec.model = models_.read(oj["shape"], p + "/shape");
    else
      spec.shape = readShape(*this, oj["shape"], p + "/shape");
    return spec;
  }

  void objects(const json& o, Scene& s) {
    if (!o.is_array()) fail("/objects", std::string("expected an array of objects, got ") + typeName(o));
    if (o.size() > kMaxObjects) fail("/objects", std::to_string(o.size()) + " objects is more than the limit of " + std::to_string(kMaxObjects));
    std::vector<ObjectSpec> specs;
    specs.reserve(o.size());
    for (std::size_t i = 0; i < o.size(); ++i) specs.push_back(objectSpec(o[i], "/objects/" + std::to_string(i), i, s));
    // The procedural shapes' triangles are counted before any is built, so an absurd scene fails
    // at once rather than after building its first shapes.
    std::uint64_t planned = 0;
    for (const ObjectSpec& spec : specs)
      if (spec.shape) planned += shapeTriangles(*spec.shape);
    if (planned > kMaxTriangles)
      fail("/objects", "the scene's shapes need " + std::to_string(planned) + " triangles, more than the limit of " +
                           std::to_string(kMaxTriangles));
    std::uint64_t budget = kMaxTriangles;
    std::map<std::string, BuiltShape> built;  // identical procedural shapes are built once and shared
    for (std::size_t i = 0; i < specs.size(); ++i) {
      ObjectSpec& spec = specs[i];
      if (progress_) progress_(i, specs.size(), spec.model ? spec.model->full.filename().string() : spec.object.name);
      const json& oj = o[i];
      Object& obj = spec.object;
      const std::string shapePath = spec.path + "/shape";
      if (spec.model && spec.model->zUp) obj.worldFromObject = obj.worldFromObject * yUpFromZUp();
      obj.fileObject = int(i);
      if (spec.model && spec.model->gltf) {
        gltfObjects_ = true;
        // glTF's materials are meant per pixel (their maps are per-fragment inputs): under the GGX
        // mapping its objects are shaded Phong unless the file says otherwise (docs/scene-format.md#gltf).
        if (!gltfLegacy_ && !shadingGiven_ && !obj.shading) obj.shading = Shading::Phong;
        const std::size_t first = s.objects.size();
        models_.addGltf(s, obj, oj.contains("material"), *spec.model, shapePath, budget);
        for (std::size_t k = first; k < s.objects.size(); ++k) s.objects[k].fileObject = int(i);
        continue;
      }
      if (spec.model) {
        obj.mesh = models_.loadObj(*spec.model, shapePath, budget);
        spend(*this, obj.mesh->triangleCount(), shapePath, budget);
      } else {
        spend(*this, shapeTriangles(*spec.shape), shapePath, budget);
        auto [it, fresh] = built.try_emplace(spec.shape->key());
        if (fresh) it->second = buildShape(*spec.shape);
        obj.sphere = it->second.sphere;
        obj.mesh = it->second.mesh;
      }
      obj.useMeshMaterials = useMeshMaterials(*this, oj, spec.path, *obj.mesh);
      s.objects.push_back(std::move(obj));
    }
  }

  // Vertex colours light nothing without colour material: said once per mesh (a model's objects
  // share theirs), naming the first object that draws it, unless the object chose "none" itself.
  void colorsUnused(const Scene& s) const {
    std::set<const Mesh*> told;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& o = s.objects[i];
      // An object's own "color_material", "none" included, says it knows.
      if (!o.lighting || !o.mesh || !o.mesh->hasColors() || o.colorMaterial || colorMaterialOf(o, s.lightModel).enabled()) continue;
      if (!told.insert(o.mesh.get()).second) continue;
      warn("/objects", "object \"" + o.name + "\": its mesh has vertex colours, which are not drawn "
           "without colour material (give the object or light_model \"color_material\", e.g. \"ambient_and_diffuse\")");
    }
  }

  // Meshes drawn with a normal map get tangents (generateTangents) when their file gave none; a
  // mesh is copied once however many objects draw it.
  void addTangents(Scene& s) const {
    std::map<const Mesh*, std::shared_ptr<const Mesh>> done;
    for (Object& o : s.objects) {
      if (!o.mesh || o.mesh->hasTangents()) continue;
      bool normalMap = false;
      if (o.useMeshMaterials && o.mesh->hasMaterials())
        for (const Material& m : o.mesh->materials) normalMap = normalMap || m.normalTexture;
      else
        normalMap = bool(o.material.normalTexture);
      if (!normalMap) continue;
      auto [it, fresh] = done.try_emplace(o.mesh.get());
      if (fresh) {
        if (!o.mesh->hasTexcoords()) {
          warn("/objects", "object \"" + o.name + "\": its mesh has no texture coordinates, so its normal map is not drawn");
          it->second = o.mesh;
        } else {
          auto copy = std::make_shared<Mesh>(*o.mesh);
          generateTangents(*copy);
          it->second = copy;
        }
      }
      o.mesh = it->second;
    }
  }

  Scene scene(const json& root) {
    allowKeys(root, "", {"image", "camera", "render", "light_model", "fog", "materials", "lights", "objects", "gltf"});
    Scene s;
    bool legacy = options_.legacyMaterials;
    if (root.contains("gltf")) {
      const json& g = root["gltf"];
      allowKeys(g, "/gltf", {"materials"});
      if (g.contains("materials"))
        legacy = choice<bool>(g["materials"], "/gltf/materials", {{"ggx", false}, {"blinn-phong", true}}) || legacy;
    }
    models_.setLegacyMaterials(legacy);
    gltfLegacy_ = legacy;
    shadingGiven_ = root.contains("render") && root["render"].is_object() && root["render"].contains("shading");
    if (root.contains("image")) image(root["image"], "/image", s.image);
    if (root.contains("camera")) camera(root["camera"], "/camera", s.camera);
    if (root.contains("render")) render(root["render"], "/render", s.render);
    if (root.contains("light_model")) lightModel(root["light_model"], "/light_model", s.lightModel);
    if (root.contains("fog")) s.fog = fog(root["fog"], "/fog");
    if (root.contains("materials")) {
      const json& m = root["materials"];
      requireObject(m, "/materials");
      for (auto it = m.begin(); it != m.end(); ++it) s.materials[it.key()] = material(it.value(), "/materials/" + escapeKey(it.key()));
    }
    if (root.contains("lights")) {
      const json& l = root["lights"];
      if (!l.is_array()) fail("/lights", std::string("expected an array of lights, got ") + typeName(l));
      if (l.size() > kMaxLights) fail("/lights", std::to_string(l.size()) + " lights is more than the limit of " + std::to_string(kMaxLights));
      for (std::size_t i = 0; i < l.size(); ++i) s.lights.push_back(light(l[i], "/lights/" + std::to_string(i)));
    }
    // Shadow maps' memory: every shadowing light's views (a cube has six), enabled or not.
    if (s.render.shadows == Shadows::Map) {
      std::uint64_t views = 0;
      for (const Light& l : s.lights)
        if (l.shadow) views += l.position.w == 0.0f || l.spotCutoff <= 80.0f ? 1 : 6;
      const std::uint64_t side = std::uint64_t(s.render.shadowMap.resolution);
      if (views * side * side > kMaxShadowTexels)
        fail("/render/shadow_map/resolution", std::to_string(views) + " shadow-map views of " + std::to_string(side) + " x " +
                                                  std::to_string(side) + " texels are " + std::to_string(views * side * side * 4 >> 20) +
                                                  " MiB of depth, over the limit of " + std::to_string(kMaxShadowTexels * 4 >> 20) +
                                                  " MiB: a lower resolution or fewer shadowing lights");
    }
    if (root.contains("objects")) objects(root["objects"], s);
    colorsUnused(s);
    addTangents(s);
    // GGX computes linear radiance: a scene that lights anything with it writes sRGB unless the
    // file says otherwise (docs/scene-format.md#image).
    // So does a glTF model under the GGX mapping, whose colours are linear (its unlit materials too).
    if (!(root.contains("image") && root["image"].contains("encoding")) && (litWithGgx(s) || (gltfObjects_ && !legacy)))
      s.image.encoding = Encoding::Srgb;
    if (!root.contains("camera") && models_.camera()) {
      s.camera = *models_.camera();
      if (report_) report_->camera = models_.cameraSource();
    }
    if (s.camera.fit) {
      try {
        fitSceneCamera(s);
      } catch (const Error& e) {
        fail("/camera/fit", e.message());
      }
    }
    return s;
  }

private:
  std::filesystem::path baseDir_;
  mutable std::map<std::string, std::shared_ptr<const TextureImage>> textures_;  // by resolved path
  // Emission textures' linear copies (linearizedImage), by the image they decode.
  mutable std::map<const TextureImage*, std::shared_ptr<const TextureImage>> linearTextures_;
  ModelImporter models_;
  bool gltfObjects_ = false;  // some object is a glTF model
  bool gltfLegacy_ = false;   // glTF materials on the Blinn-Phong mapping
  bool shadingGiven_ = false;  // the file gives render.shading
  ImportReport* report_;
  LoadProgress progress_;
  SceneLoadOptions options_;

  // Whether any lit object has a material whose reflection, or else the scene's, is GGX.
  static bool litWithGgx(const Scene& s) {
    auto ggx = [&](const Material& m) { return m.reflection.value_or(s.render.reflection) == Reflection::Ggx; };
    for (const Object& o : s.objects) {
      if (!o.lighting) continue;
      if (o.useMeshMaterials && o.mesh && o.mesh->hasMaterials()) {
        for (const Material& m : o.mesh->materials)
          if (ggx(m)) return true;
      } else if (ggx(o.material)) {
        return true;
      }
    }
    return false;
  }
};

}  // namespace

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report, const LoadProgress& progress, const SceneLoadOptions& options) {
  json root = parseStrict(text, file);
  SceneReader reader(file, baseDir, report, progress, options);
  return reader.scene(root);
}

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report, const LoadProgress& progress) {
  return parseScene(text, file, baseDir, report, progress, {});
}

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report) {
  return parseScene(text, file, baseDir, report, {});
}

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir) {
  return parseScene(text, file, baseDir, nullptr);
}

Scene loadScene(const std::filesystem::path& path) { return loadScene(path, nullptr); }

Scene loadScene(const std::filesystem::path& path, ImportReport* report, const LoadProgress& progress,
                const SceneLoadOptions& options) {
  const std::string name = path.string();
  const std::string text = readInputFile(path, name, {kMaxSceneFileBytes, "scene file", ErrorKind::Scene});
  std::filesystem::path dir = path.parent_path();
  return parseScene(text, name, dir.empty() ? std::filesystem::path(".") : dir, report, progress, options);
}

Scene loadScene(const std::filesystem::path& path, ImportReport* report, const LoadProgress& progress) {
  return loadScene(path, report, progress, {});
}

Scene loadScene(const std::filesystem::path& path, ImportReport* report) { return loadScene(path, report, {}); }

Scene defaultScene() { return parseScene(defaultSceneJson(), "<default scene>", "."); }

}  // namespace glint
