// The backends by name: the one place that knows which exist and which this build has.
#include <glint/renderer.h>

#include <glint/error.h>
#include <glint/radiosity.h>
#include <glint/raster.h>
#include <glint/trace.h>
#ifdef GLINT_HAVE_GL
#include <glint/gl.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <string>

namespace glint {

bool backendBuiltIn(Backend backend) {
  switch (backend) {
    case Backend::Raster: return true;
    case Backend::Trace: return true;
    case Backend::Path: return true;
    case Backend::Radiosity: return true;
    case Backend::Gl:
#ifdef GLINT_HAVE_GL
      return true;
#else
      return false;
#endif
  }
  return false;
}

std::unique_ptr<Renderer> makeRenderer(Backend backend, const Scene& scene, const RenderOptions& options) {
  if (!backendBuiltIn(backend))
    throw Error("", "", std::string("the ") + nameOf(backend) + " backend is not built into this glint" +
                            (backend == Backend::Gl ? " (it was configured with -DGLINT_GL=OFF)" : ""), ErrorKind::Io);
  // GGX (issue 11 §4) is a local lighting model: Whitted's local term evaluates it; the path
  // tracer and radiosity have BRDFs of their own, built from the GL terms.
  // Toon shading likewise: a local model of the GL terms.
  if (backend == Backend::Path || backend == Backend::Radiosity)
    for (Reflection local : {Reflection::Ggx, Reflection::Toon}) {
      for (const Object& o : scene.objects) {
        auto uses = [&](const Material& m) { return m.reflection.value_or(scene.render.reflection) == local; };
        bool any = uses(o.material);
        if (o.useMeshMaterials && o.mesh)
          for (const Material& m : o.mesh->materials) any = any || uses(m);
        if (any) {
          printWarning(std::string("the ") + nameOf(backend) + " backend ignores reflection \"" + nameOf(local) + "\" (object \"" +
                       o.name + "\" and any others): it lights their GL terms (ambient, diffuse, specular, shininess)");
          break;
        }
      }
    }
  // Shadow maps are the raster and gl backends'; trace casts shadow rays of its own
  // (render.trace.shadows).
  if (scene.render.shadows == Shadows::Map && (backend == Backend::Path || backend == Backend::Radiosity))
    printWarning(std::string("the ") + nameOf(backend) + " backend ignores render.shadows \"map\" (it computes visibility itself)");
  // Light::range is a window on GL's attenuation; the physical backends light by the inverse square.
  if (backend == Backend::Path || backend == Backend::Radiosity)
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
      if (scene.lights[i].enabled && scene.lights[i].range > 0.0f) {
        printWarning(std::string("the ") + nameOf(backend) + " backend ignores light.range (light " + std::to_string(i) +
                     " and any others): it lights by the inverse square, without the range's window");
        break;
      }
  // Fog (§3.10) is fixed-function GL state: the ray and radiosity backends draw without it.
  if (scene.fog && (backend == Backend::Trace || backend == Backend::Path || backend == Backend::Radiosity))
    printWarning(std::string("the ") + nameOf(backend) + " backend ignores fog (only raster and gl apply it)");
  // glPolygonMode (§3.5.4) is rasterization state: the ray and radiosity backends draw filled surfaces.
  if (!scene.render.polygonMode.fill() && (backend == Backend::Trace || backend == Backend::Path || backend == Backend::Radiosity))
    printWarning(std::string("the ") + nameOf(backend) + " backend ignores render.polygon_mode (only raster and gl apply it)");
  // Colour material (§2.14.3) is drawn by the rasterizing backends; the ray and radiosity backends
  // light the materials as the scene gives them.
  if (backend == Backend::Trace || backend == Backend::Path || backend == Backend::Radiosity)
    for (const Object& o : scene.objects)
      if (o.lighting && colorMaterialOf(o, scene.lightModel).enabled()) {
        printWarning(std::string("the ") + nameOf(backend) + " backend ignores colour material and vertex colours (object \"" +
                     o.name + "\" and any others; only raster and gl apply them)");
        break;
      }
  // Texturing (§3.8) is the fixed-function texture stage: the ray and radiosity backends light the
  // material's colours untextured.
  if (backend == Backend::Trace || backend == Backend::Path || backend == Backend::Radiosity)
    for (const Object& o : scene.objects) {
      bool textured = o.material.texture || o.material.emissionTexture;
      if (o.useMeshMaterials && o.mesh)
        for (const Material& m : o.mesh->materials) textured = textured || m.texture || m.emissionTexture;
      if (textured) {
        printWarning(std::string("the ") + nameOf(backend) + " backend ignores textures (object \"" + o.name +
                     "\" and any others; only raster and gl apply them)");
        break;
      }
    }
  switch (backend) {
    case Backend::Raster: return std::make_unique<RasterRenderer>(scene, options);
    case Backend::Trace: return std::make_unique<TraceRenderer>(scene, options);
    case Backend::Path: return std::make_unique<PathRenderer>(scene, options);
    case Backend::Radiosity: return makeRadiosityRenderer(scene, solveRadiosity(scene, options), options);
    case Backend::Gl:
#ifdef GLINT_HAVE_GL
      // llvmpipe's rasterizer threads come from LP_NUM_THREADS, read when the display opens.
      if (options.threads > 0) ::setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
      return std::make_unique<GlRenderer>(scene);
#else
      break;
#endif
  }
  GLINT_CHECK(false);
  return nullptr;
}

std::unique_ptr<Renderer> makeRadiosityRenderer(const Scene& scene, RadiositySolution solution, const RenderOptions& options) {
  const Backend display = scene.render.radiosity.display;
  if (display != Backend::Raster && display != Backend::Gl)
    throw Error("", "render/radiosity/display", std::string("radiosity solutions are drawn by raster or gl, not ") + nameOf(display));
  RenderOptions displayOptions = options;
  displayOptions.status = {};
  std::unique_ptr<Renderer> drawer = makeRenderer(display, radiosityDisplayScene(scene, solution), displayOptions);
  return std::make_unique<RadiosityRenderer>(scene, std::move(solution), std::move(drawer), options);
}

std::unique_ptr<Renderer> makeRenderer(const Scene& scene, const RenderOptions& options) {
  return makeRenderer(scene.render.backend, scene, options);
}

}  // namespace glint
