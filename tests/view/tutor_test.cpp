// The tutor panel's model without a window: the GL calls text, the scene file patched with the
// panel's edits, the material slots, undo and the ranges. Expected texts are written by hand.
#include "view/tutor.h"

#include <glint/io.h>

#include <gtest/gtest.h>

namespace glint::view {
namespace {

// Two lights (a directional one in the eye frame, a spot in the world), a back material.
constexpr const char* kTwoLights = R"({
  "image": {"width": 200, "height": 100},
  "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "up": [0, 1, 0], "fovy": 45},
  "light_model": {"two_side": true},
  "lights": [
    {"position": [0, 0, 1, 0], "diffuse": [1, 0.5, 0.25]},
    {"position": [1, 2, 3, 1], "frame": "world", "spot_direction": [0, -1, 0], "spot_exponent": 10,
     "spot_cutoff": 30, "attenuation": [1, 0.5, 0.25], "enabled": false}
  ],
  "objects": [
    {"name": "plane", "shape": {"type": "plane", "size": [2, 2]},
     "material": {"diffuse": [0.8, 0.2, 0.1, 1], "specular": [0.5, 0.5, 0.5, 1], "shininess": 20},
     "back_material": {"diffuse": [0.1, 0.2, 0.9, 1], "emission": [0.05, 0, 0, 1]}}
  ]
})";

TEST(Tutor, GlCallsOfTwoLightsASpotAndABackMaterial) {
  const Scene scene = parseScene(kTwoLights, "two-lights.json", ".");
  const std::string want = R"(/* two-lights.json: the OpenGL 2.1 lighting state, as glint draws it */
glShadeModel(GL_SMOOTH);
glEnable(GL_LIGHTING);
glLightModelfv(GL_LIGHT_MODEL_AMBIENT, (GLfloat[]){0.2f, 0.2f, 0.2f, 1.0f});
glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);

/* camera */
glMatrixMode(GL_PROJECTION);
glLoadIdentity();
gluPerspective(45.0f, 2.0f, 0.1f, 100.0f);
glMatrixMode(GL_MODELVIEW);
glLoadIdentity();
/* light 0: directional, eye frame */
glEnable(GL_LIGHT0);
glLightfv(GL_LIGHT0, GL_POSITION, (GLfloat[]){0.0f, 0.0f, 1.0f, 0.0f});
glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, (GLfloat[]){0.0f, 0.0f, -1.0f});
glLightfv(GL_LIGHT0, GL_AMBIENT, (GLfloat[]){0.0f, 0.0f, 0.0f, 1.0f});
glLightfv(GL_LIGHT0, GL_DIFFUSE, (GLfloat[]){1.0f, 0.5f, 0.25f, 1.0f});
glLightfv(GL_LIGHT0, GL_SPECULAR, (GLfloat[]){1.0f, 1.0f, 1.0f, 1.0f});
glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 0.0f);
glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 180.0f);
glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 1.0f);
glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 0.0f);
glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 0.0f);
gluLookAt(0.0f, 0.0f, 5.0f,
          0.0f, 0.0f, 0.0f,
          0.0f, 1.0f, 0.0f);
/* light 1: spot, world frame */
glDisable(GL_LIGHT1);
glLightfv(GL_LIGHT1, GL_POSITION, (GLfloat[]){1.0f, 2.0f, 3.0f, 1.0f});
glLightfv(GL_LIGHT1, GL_SPOT_DIRECTION, (GLfloat[]){0.0f, -1.0f, 0.0f});
glLightfv(GL_LIGHT1, GL_AMBIENT, (GLfloat[]){0.0f, 0.0f, 0.0f, 1.0f});
glLightfv(GL_LIGHT1, GL_DIFFUSE, (GLfloat[]){1.0f, 1.0f, 1.0f, 1.0f});
glLightfv(GL_LIGHT1, GL_SPECULAR, (GLfloat[]){1.0f, 1.0f, 1.0f, 1.0f});
glLightf(GL_LIGHT1, GL_SPOT_EXPONENT, 10.0f);
glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 30.0f);
glLightf(GL_LIGHT1, GL_CONSTANT_ATTENUATION, 1.0f);
glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.5f);
glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.25f);

/* object 0 (plane) */
glMaterialfv(GL_FRONT, GL_AMBIENT, (GLfloat[]){0.2f, 0.2f, 0.2f, 1.0f});
glMaterialfv(GL_FRONT, GL_DIFFUSE, (GLfloat[]){0.8f, 0.2f, 0.1f, 1.0f});
glMaterialfv(GL_FRONT, GL_SPECULAR, (GLfloat[]){0.5f, 0.5f, 0.5f, 1.0f});
glMaterialfv(GL_FRONT, GL_EMISSION, (GLfloat[]){0.0f, 0.0f, 0.0f, 1.0f});
glMaterialfv(GL_FRONT, GL_SHININESS, (GLfloat[]){20.0f});
glMaterialfv(GL_BACK, GL_AMBIENT, (GLfloat[]){0.2f, 0.2f, 0.2f, 1.0f});
glMaterialfv(GL_BACK, GL_DIFFUSE, (GLfloat[]){0.1f, 0.2f, 0.9f, 1.0f});
glMaterialfv(GL_BACK, GL_SPECULAR, (GLfloat[]){0.0f, 0.0f, 0.0f, 1.0f});
glMaterialfv(GL_BACK, GL_EMISSION, (GLfloat[]){0.05f, 0.0f, 0.0f, 1.0f});
glMaterialfv(GL_BACK, GL_SHININESS, (GLfloat[]){0.0f});
)";
  EXPECT_EQ(glCallsText(scene, "two-lights.json"), want);
}

TEST(Tutor, CFloatReadsBackAsTheSameFloat) {
  EXPECT_EQ(cFloat(1.0f), "1.0f");
  EXPECT_EQ(cFloat(0.8f), "0.8f");
  EXPECT_EQ(cFloat(-2.5e-5f), "-2.5e-05f");
  EXPECT_EQ(cFloat(128.0f), "128.0f");
}

// A named material shared by two objects, an object's inline material and back material, an
// object with none (the default).
constexpr const char* kSlots = R"({
  "image": {"width": 64, "height": 64},
  "lights": [{"position": [1, 2, 3, 1], "spot_cutoff": 30}],
  "materials": {"gold/2": {"diffuse": [0.8, 0.6, 0.2], "shininess": 40}},
  "objects": [
    {"shape": {"type": "sphere"}, "material": "gold/2"},
    {"shape": {"type": "cube"}, "material": "gold/2", "transform": [{"translate": [2, 0, 0]}]},
    {"shape": {"type": "plane"}, "material": {"diffuse": [0.1, 0.1, 0.1, 1]}, "back_material": {"diffuse": [0, 0, 1, 1]}},
    {"shape": {"type": "torus"}}
  ]
})";

TEST(Tutor, MaterialSlotsFollowTheFile) {
  const Scene scene = parseScene(kSlots, "slots.json", ".");
  const Document doc = Document::parse(kSlots);
  const auto slots = materialSlots(scene, &doc);
  ASSERT_EQ(slots.size(), 4u);
  EXPECT_EQ(slots[0].pointer, "/materials/gold~12");
  EXPECT_EQ(slots[0].front, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(slots[0].back, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(slots[1].pointer, "/objects/2/material");
  EXPECT_EQ(slots[1].front, (std::vector<std::size_t>{2}));
  EXPECT_TRUE(slots[1].back.empty());
  EXPECT_EQ(slots[2].pointer, "/objects/2/back_material");
  EXPECT_EQ(slots[2].back, (std::vector<std::size_t>{2}));
  EXPECT_EQ(slots[3].pointer, "/objects/3/material");
}

TEST(Tutor, PatchWritesOnlyTheEditedValuesInTheFilesOrder) {
  const Scene scene = parseScene(kSlots, "slots.json", ".");
  Document doc = Document::parse(kSlots);
  const auto slots = materialSlots(scene, &doc);
  const Edits was = editsOf(scene, slots);
  Edits now = was;
  now.materials[0].shininess = 12.5f;
  now.materials[0].diffuse.r = 0.7f;       // a colour the file wrote with three numbers
  now.materials[2].diffuse = {0, 0.5f, 1, 1};
  now.materials[3].specular = {1, 1, 1, 1};  // the default material becomes an inline one
  now.lights[0].spotCutoff = 180.0f;
  now.lightModel.localViewer = true;
  now.shading = Shading::Phong;
  patchDocument(doc, slots, was, now);
  EXPECT_EQ(sceneText(doc), R"({
  "image": {"width": 64, "height": 64},
  "lights": [
    {"position": [1, 2, 3, 1], "spot_cutoff": 180}
  ],
  "materials": {
    "gold/2": {"diffuse": [0.7, 0.6, 0.2], "shininess": 12.5}
  },
  "objects": [
    {
      "shape": {"type": "sphere"},
      "material": "gold/2"
    },
    {
      "shape": {"type": "cube"},
      "material": "gold/2",
      "transform": [
        {"translate": [2, 0, 0]}
      ]
    },
    {
      "shape": {"type": "plane"},
      "material": {"diffuse": [0.1, 0.1, 0.1, 1]},
      "back_material": {"diffuse": [0, 0.5, 1, 1]}
    },
    {
      "shape": {"type": "torus"},
      "material": {"specular": [1, 1, 1, 1]}
    }
  ],
  "light_model": {"local_viewer": true},
  "render": {"shading": "phong"}
}
)");
  // And the patched file loads as the edited scene.
  const Scene reloaded = parseScene(sceneText(doc), "slots.json", ".");
  const Scene edited = applyEdits(scene, slots, now);
  for (std::size_t o = 0; o < edited.objects.size(); ++o) {
    EXPECT_EQ(reloaded.objects[o].material.diffuse, edited.objects[o].material.diffuse) << o;
    EXPECT_EQ(reloaded.objects[o].material.shininess, edited.objects[o].material.shininess) << o;
    EXPECT_EQ(reloaded.objects[o].material.specular, edited.objects[o].material.specular) << o;
    EXPECT_EQ(reloaded.objects[o].back().diffuse, edited.objects[o].back().diffuse) << o;
  }
  EXPECT_EQ(reloaded.objects[1].material.shininess, 12.5f) << "both objects naming the material";
  EXPECT_EQ(reloaded.lights[0].spotCutoff, 180.0f);
  EXPECT_TRUE(reloaded.lightModel.localViewer);
  EXPECT_EQ(reloaded.render.shading, Shading::Phong);
}

TEST(Tutor, UnchangedEditsLeaveTheDocumentAsItWas) {
  const Scene scene = parseScene(kTwoLights, "two-lights.json", ".");
  Document doc = Document::parse(kTwoLights);
  const auto slots = materialSlots(scene, &doc);
  const Edits e = editsOf(scene, slots);
  patchDocument(doc, slots, e, e);
  EXPECT_EQ(doc.dump(), Document::parse(kTwoLights).dump());
}

TEST(Tutor, HistoryStepsBackAndForward) {
  Edits a, b, c;
  a.camera.fovy = 10;
  b.camera.fovy = 20;
  c.camera.fovy = 30;
  History h;
  Edits now = c;
  h.record(a);
  h.record(b);
  EXPECT_TRUE(h.stepBack(now));
  EXPECT_EQ(now.camera.fovy, 20);
  EXPECT_TRUE(h.stepBack(now));
  EXPECT_EQ(now.camera.fovy, 10);
  EXPECT_FALSE(h.stepBack(now));
  EXPECT_TRUE(h.stepForward(now));
  EXPECT_EQ(now.camera.fovy, 20);
  h.record(now);  // a new edit drops the redo
  EXPECT_FALSE(h.stepForward(now));
}

TEST(Tutor, ClampKeepsTheFormatsRanges) {
  Edits e;
  e.lights.resize(1);
  e.materials.resize(1);
  e.lights[0].spotCutoff = 120.0f;
  e.lights[0].spotExponent = 200.0f;
  e.lights[0].attenuation = {0, -1, 0};
  e.materials[0].shininess = -3.0f;
  clampEdits(e);
  EXPECT_EQ(e.lights[0].spotCutoff, 90.0f);
  EXPECT_EQ(e.lights[0].spotExponent, 128.0f);
  EXPECT_GT(e.lights[0].attenuation.x, 0.0f);
  EXPECT_EQ(e.lights[0].attenuation.y, 0.0f);
  EXPECT_EQ(e.materials[0].shininess, 0.0f);
}

// GGX materials (issue 11 §4): the panel edits their metallic-roughness values and the lights'
// intensity; the patch writes them where the file keeps them (on the material, or grouped under
// "pbr"), and the GL calls text names the values no GL call sets.
constexpr const char* kGgx = R"({
  "lights": [{"position": [0, 0, 5, 1]}],
  "objects": [
    {"shape": {"type": "sphere"}, "material": {"reflection": "ggx", "base_color": [0.8, 0.2, 0.1], "roughness": 0.4}},
    {"shape": {"type": "cube"}, "material": {"reflection": "ggx", "pbr": {"metallic": 1}}}
  ]
})";

TEST(Tutor, GgxValuesAndIntensityArePatchedWhereTheFileKeepsThem) {
  const Scene scene = parseScene(kGgx, "ggx.json", ".");
  Document doc = Document::parse(kGgx);
  const auto slots = materialSlots(scene, &doc);
  ASSERT_EQ(slots.size(), 2u);
  const Edits was = editsOf(scene, slots);
  Edits now = was;
  now.materials[0].pbr->roughness = 0.75f;
  now.materials[0].pbr->baseColor = {0.5f, 0.25f, 0.1f, 1.0f};
  now.materials[1].pbr->emissive = {0.5f, 0.0f, 0.0f};
  now.lights[0].intensity = 12.0f;
  EXPECT_FALSE(sameEdits(was, now));
  patchDocument(doc, slots, was, now);
  EXPECT_EQ(sceneText(doc), R"({
  "lights": [
    {"position": [0, 0, 5, 1], "intensity": 12}
  ],
  "objects": [
    {
      "shape": {"type": "sphere"},
      "material": {"reflection": "ggx", "base_color": [0.5, 0.25, 0.1], "roughness": 0.75}
    },
    {
      "shape": {"type": "cube"},
      "material": {
        "reflection": "ggx",
        "pbr": {"metallic": 1, "emissive": [0.5, 0, 0]}
      }
    }
  ]
}
)");
  const Scene reloaded = parseScene(sceneText(doc), "ggx.json", ".");
  const Scene edited = applyEdits(scene, slots, now);
  for (std::size_t o = 0; o < 2; ++o) {
    EXPECT_EQ(reloaded.objects[o].material.pbr->baseColor, edited.objects[o].material.pbr->baseColor) << o;
    EXPECT_EQ(reloaded.objects[o].material.pbr->roughness, edited.objects[o].material.pbr->roughness) << o;
    EXPECT_EQ(reloaded.objects[o].material.pbr->metallic, edited.objects[o].material.pbr->metallic) << o;
    EXPECT_EQ(reloaded.objects[o].material.pbr->emissive, edited.objects[o].material.pbr->emissive) << o;
  }
  EXPECT_EQ(reloaded.lights[0].intensity, 12.0f);
  const std::string calls = glCallsText(edited, "ggx.json");
  EXPECT_NE(calls.find("/* GL_FRONT_AND_BACK: GGX, base colour (GLfloat[]){0.5f, 0.25f, 0.1f, 1.0f}, metallic 0.0f, roughness "
                       "0.75f, emissive (GLfloat[]){0.0f, 0.0f, 0.0f}, ao 1.0f (uniforms of the GLSL tab) */"),
            std::string::npos)
      << calls;
  // Clamped to the scene format's ranges.
  now.materials[0].pbr->metallic = 2.0f;
  now.materials[0].pbr->roughness = -1.0f;
  now.materials[1].pbr->emissive = {-1.0f, 3.0f, 0.0f};
  now.lights[0].intensity = -5.0f;
  clampEdits(now);
  EXPECT_EQ(now.materials[0].pbr->metallic, 1.0f);
  EXPECT_EQ(now.materials[0].pbr->roughness, 0.0f);
  EXPECT_EQ(now.materials[1].pbr->emissive, glm::vec3(0.0f, 3.0f, 0.0f));
  EXPECT_EQ(now.lights[0].intensity, 0.0f);
}

// Light::range from the panel: set, written as "range", read back; 0 takes the key out again
// (unbounded); clamping keeps it non-negative and off directional lights.
TEST(Tutor, LightRangeIsPatchedAndRemoved) {
  const std::string text = R"({"lights": [{"position": [0, 0, 5, 1]}, {"position": [0, 1, 0, 0]}], "objects": []})";
  const Scene scene = parseScene(text, "r.json", ".");
  Document doc = Document::parse(text);
  const auto slots = materialSlots(scene, &doc);
  const Edits was = editsOf(scene, slots);
  Edits now = was;
  now.lights[0].range = 2.5f;
  EXPECT_FALSE(sameEdits(was, now));
  patchDocument(doc, slots, was, now);
  EXPECT_NE(sceneText(doc).find(R"("range": 2.5)"), std::string::npos) << sceneText(doc);
  EXPECT_EQ(parseScene(sceneText(doc), "r.json", ".").lights[0].range, 2.5f);
  Edits unbounded = now;
  unbounded.lights[0].range = 0.0f;
  patchDocument(doc, slots, now, unbounded);
  EXPECT_EQ(sceneText(doc).find("range"), std::string::npos) << sceneText(doc);
  Edits bad = was;
  bad.lights[0].range = -1.0f;
  bad.lights[1].range = 3.0f;  // directional
  clampEdits(bad);
  EXPECT_EQ(bad.lights[0].range, 0.0f);
  EXPECT_EQ(bad.lights[1].range, 0.0f);
}

}  // namespace
}  // namespace glint::view
