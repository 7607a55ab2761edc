#include "shading/frame.h"

namespace glint {

Frame makeFrame(const Scene& scene, const View& view) {
  Frame f;
  f.view = view;
  f.eyeFromWorld = view.camera.eyeFromWorld();
  f.clipFromEye = view.camera.clipFromEye(view.width, view.height);
  f.lighting = makeLightingState(scene, f.eyeFromWorld);
  f.objects.reserve(scene.objects.size());
  for (const Object& o : scene.objects) {
    ObjectFrame of;
    of.object = &o;
    of.mesh = o.mesh.get();
    of.shading = o.shading ? *o.shading : scene.render.shading;
    of.lit = o.lighting;
    if (!of.lit && of.shading == Shading::Phong) of.shading = Shading::Gouraud;  // nothing to light per fragment
    of.eyeFromObject = f.eyeFromWorld * o.worldFromObject;
    of.clipFromObject = f.clipFromEye * of.eyeFromObject;
    of.normalFromObject = normalMatrix(of.eyeFromObject);
    of.renormalize = scene.render.normalize == NormalizeMode::Always;
    if (scene.render.normalize == NormalizeMode::Rescale) {
      // §2.11.3: f = 1 / sqrt(m31^2 + m32^2 + m33^2), m the inverse of the modelview's upper 3x3:
      // its third row is the normal matrix's third column.
      const float len = glm::length(of.normalFromObject[2]);
      if (len > 0.0f) of.normalFromObject *= 1.0f / len;
    }
    of.meshMaterials = o.useMeshMaterials && of.mesh && of.mesh->hasMaterials();
    if (of.meshMaterials) {
      for (const Material& m : of.mesh->materials) of.front.push_back(prepareMaterial(f.lighting, m));
      of.back = of.front;
    } else {
      of.front.push_back(prepareMaterial(f.lighting, o.material));
      of.back.push_back(prepareMaterial(f.lighting, o.back()));
    }
    const ColorMaterial cm = colorMaterialOf(o, scene.lightModel);
    of.colorMaterial = of.lit && cm.enabled();
    if (of.colorMaterial) {
      const ColorMaterialMode frontMode = cm.face != Face::Back ? cm.mode : ColorMaterialMode::None;
      const ColorMaterialMode backMode = cm.face != Face::Front ? cm.mode : ColorMaterialMode::None;
      if (of.meshMaterials) {
        for (const Material& m : of.mesh->materials) {
          of.frontTerms.push_back(prepareColorMaterial(f.lighting, m, frontMode));
          of.backTerms.push_back(prepareColorMaterial(f.lighting, m, backMode));
        }
      } else {
        of.frontTerms.push_back(prepareColorMaterial(f.lighting, o.material, frontMode));
        of.backTerms.push_back(prepareColorMaterial(f.lighting, o.back(), backMode));
      }
      of.colors = of.mesh && of.mesh->hasColors() ? of.mesh->colors.data() : nullptr;
      of.color = o.color;
    }
    f.objects.push_back(std::move(of));
  }
  return f;
}

}  // namespace glint
