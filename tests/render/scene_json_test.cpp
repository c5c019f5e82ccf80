// Scene files: every error names file:line:column and the element; unknown keys are errors.
#include "dgtex/render/scene_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <string>

namespace dgtex::render {
namespace {

/// "source:line:column: " of the first occurrence of `needle` in `text`.
std::string position_of(const std::string& text, const std::string& needle,
                        const std::string& source = "t.json") {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1, column = 1;
  for (std::size_t k = 0; k < at; ++k)
    text[k] == '\n' ? (++line, column = 1) : ++column;
  return source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

const std::string minimal = R"({
  "materials": {"m": {"type": "diffuse"}},
  "objects": [{"type": "sphere", "material": "m"}]
})";

TEST(SceneJson, MinimalSceneParsesWithDefaults) {
  const SceneParse p = parse_scene(minimal, "t.json");
  ASSERT_TRUE(p.ok()) << p.error;
  ASSERT_EQ(p.scene.objects.size(), 1u);
  EXPECT_EQ(p.scene.objects[0].kind, ObjectDesc::Kind::sphere);
  EXPECT_EQ(p.scene.objects[0].material, 0);
  EXPECT_EQ(p.scene.camera.width, 640);
  EXPECT_EQ(p.scene.render.filter.filter, Filter::ewa);
  EXPECT_TRUE(p.scene.lights.empty());
}

TEST(SceneJson, DefaultSceneParses) {
  const SceneParse p = default_scene();
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.scene.objects.size(), 7u);
  EXPECT_EQ(p.scene.textures.size(), 4u);
  ASSERT_TRUE(p.scene.environment);
  EXPECT_TRUE(p.scene.environment->fallback_sky);
  EXPECT_EQ(p.scene.environment->samples, 0);  // seen and reflected, not sampled: no noise
  EXPECT_EQ(p.scene.camera.width, 1280);
  EXPECT_EQ(p.scene.camera.height, 720);
}

TEST(SceneJson, SyntaxErrorsGiveLineAndColumn) {
  const std::string text =
      "{\n  \"objects\": [\n    {\"type\": \"sphere\" \"material\": \"m\"}\n  ]\n}";
  const SceneParse p = parse_scene(text, "t.json");
  ASSERT_FALSE(p.ok());
  // The parser stops on the second string, where a ',' or '}' was expected: line 3, a column
  // within that token (nlohmann reports the token's last character).
  const std::string start = position_of(text, "\"material\"");  // "t.json:3:23: "
  EXPECT_EQ(p.error.rfind("t.json:3:", 0), 0u) << p.error;
  const int column = std::stoi(p.error.substr(9)), first = std::stoi(start.substr(9));
  EXPECT_GE(column, first) << p.error;
  EXPECT_LE(column, first + 10) << p.error;
  EXPECT_NE(p.error.find("syntax error"), std::string::npos) << p.error;
}

TEST(SceneJson, UnknownKeysAreErrorsAtTheirPosition) {
  const std::string text = R"({
  "camera": {"eye": [0, 0, 5],
             "eyes": [0, 0, 4]},
  "materials": {"m": {"type": "diffuse"}},
  "objects": [{"type": "sphere", "material": "m"}]
})";
  const SceneParse p = parse_scene(text, "t.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error.rfind(position_of(text, "\"eyes\"") + "camera.eyes: unknown key", 0), 0u)
      << p.error;
  EXPECT_NE(p.error.find("expected one of"), std::string::npos) << p.error;
}

TEST(SceneJson, WrongValuesNameTheElementAndWhatWasExpected) {
  struct Case {
    std::string text, needle, message;
  };
  const std::string m = R"("materials": {"m": {"type": "diffuse"}}, )";
  const std::vector<Case> cases = {
      {"{" + m + "\"objects\": [{\"type\": \"sphere\", \"material\": \"m\",\n \"radius\": -1}]}",
       "\"radius\"", "objects[0].radius: expected a number in (0, 1e+09], got -1"},
      {"{" + m + "\"objects\": [], \"camera\": {\"width\": \"wide\"}}", "\"width\"",
       "camera.width: expected an integer in [1, 16384], got \"wide\""},
      {"{" + m + "\"objects\": [{\"type\": \"teapot\", \"material\": \"m\"}]}",
       "\"type\": \"teapot\"",
       "objects[0].type: expected one of plane, sphere, cylinder, cone, torus, bilinear, bezier, "
       "mesh; got \"teapot\""},
      {"{" + m +
           "\"objects\": [{\"type\": \"bezier\", \"material\": \"m\", \"control\": [[0, 0, 0]]}]}",
       "\"control\"",
       "objects[0].control: expected an array of 16 points [x, y, z], got [[0,0,0]]"},
      {"{" + m + "\"objects\": [{\"type\": \"sphere\", \"material\": \"glass\"}]}",
       "\"material\": \"glass\"", "objects[0].material: no material named \"glass\""},
      {"{\"materials\": {\"m\": {\"texture\": \"wood\"}}, \"objects\": []}", "\"texture\"",
       "materials.m.texture: no texture named \"wood\""},
      {"{" + m +
           "\"objects\": [{\"type\": \"sphere\", \"material\": \"m\", "
           "\"transform\": {\"scale\": [1, 0, 1]}}]}",
       "\"scale\"", "objects[0].transform.scale: scale factors must be non-zero"},
      {"{" + m + "\"objects\": [], \"camera\": {\"eye\": [0, 0, 1, 2]}}", "\"eye\"",
       "camera.eye: expected an array of 3 numbers, got [0,0,1,2]"},
      {"{" + m + "\"objects\": [{\"type\": \"mesh\", \"material\": \"m\"}]}", "{\"type\": \"mesh\"",
       "objects[0]: a mesh needs a \"path\""},
      {"{\"materials\": {}}", "{", "missing required key \"objects\""},
      {"{" + m + "\"objects\": [], \"render\": {\"filter\": \"gaussian\"}}", "\"filter\"",
       "render.filter: expected one of nearest, bilinear, trilinear, aniso, sat, ewa; got "
       "\"gaussian\""},
      {"{" + m +
           "\"objects\": [{\"type\": \"sphere\", \"material\": \"m\", "
           "\"transform\": {\"rotate\": []}}]}",
       "\"rotate\"", "objects[0].transform.rotate: expected [x, y, z, degrees] or a list of them"},
      {"{" + m + "\"objects\": [], \"render\": {\"footprint\": \"beam\"}}", "\"footprint\"",
       "render.footprint: expected one of differentials, wavefront, cone, aniso-cone, camera; got "
       "\"beam\""},
  };
  for (const Case& c : cases) {
    const SceneParse p = parse_scene(c.text, "t.json");
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_EQ(p.error, position_of(c.text, c.needle) + c.message) << c.text;
  }
}

TEST(SceneJson, ADuplicateKeyIsAnErrorAtItsSecondOccurrence) {
  // nlohmann-json keeps the last of two equal keys without a word; a scene says it.
  const std::string text =
      "{\"camera\": {\"width\": 16,\n  \"width\": 32}, \"materials\": {\"m\": {}}, \"objects\": "
      "[]}";
  const SceneParse p = parse_scene(text, "t.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error, "t.json:2:3: camera.width: duplicate key (first at line 1, column 13)");
  // The same key in two different objects is fine.
  EXPECT_TRUE(parse_scene(R"({"camera": {"width": 16}, "render": {"spp": 1},
    "materials": {"a": {"color": [1, 1, 1]}, "b": {"color": [1, 1, 1]}}, "objects": []})",
                          "t.json")
                  .ok());
  // Also deep inside arrays, and for the top-level keys.
  const SceneParse deep = parse_scene(
      R"({"materials": {"m": {}}, "objects": [{"type": "sphere", "material": "m", "type": "cone"}]})",
      "t.json");
  EXPECT_NE(deep.error.find("objects[0].type: duplicate key"), std::string::npos) << deep.error;
  const SceneParse top =
      parse_scene(R"({"materials": {"m": {}}, "objects": [], "objects": []})", "t.json");
  EXPECT_NE(top.error.find("objects: duplicate key"), std::string::npos) << top.error;
}

TEST(SceneJson, ANumberBeyondDoubleAndDeepNestingAreErrorsWithTheirPosition) {
  // nlohmann says "number overflow" with no position; the scene says where.
  const SceneParse big = parse_scene("{\"camera\": {\n  \"width\": 1e400}}", "t.json");
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error.rfind("t.json:2:12: ", 0), 0u) << big.error;
  EXPECT_NE(big.error.find("number overflow"), std::string::npos) << big.error;
  // Nesting: refused at the first bracket past the limit, before the position paths (one per
  // level, each as long as the depth) cost memory quadratic in it.
  const std::string deep =
      "{\"extras\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const SceneParse d = parse_scene(deep, "t.json");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error, "t.json:1:" + std::to_string(11 + 128) +
                         ": objects and arrays nested deeper than 128 levels");
  // A directory is not a scene.
  const SceneParse dir = load_scene(std::filesystem::temp_directory_path().string());
  EXPECT_EQ(dir.error,
            std::filesystem::temp_directory_path().string() + ": is a directory, not a scene file");
}

TEST(SceneJson, CameraLookingAlongUpIsAnError) {
  const std::string text = R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 1, 0]},
    "materials": {"m": {}}, "objects": []})";
  const SceneParse p = parse_scene(text, "t.json");
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.error.find("camera.up: is parallel to the view direction"), std::string::npos)
      << p.error;
}

TEST(SceneJson, MalformedInputNeverThrows) {
  for (const std::string& text :
       {std::string(), std::string("{"), std::string("[]"), std::string("{\"objects\": 1e999}"),
        std::string("{\"objects\": [\"\xff\xfe\"]}"), std::string("{\"objects\": [null]}"),
        std::string("{\"materials\": [], \"objects\": []}"), std::string(1000, '['),
        std::string("{\"objects\": []} trailing")}) {
    SceneParse p;
    EXPECT_NO_THROW(p = parse_scene(text, "t.json")) << text;
    EXPECT_FALSE(p.ok()) << text;
    EXPECT_EQ(p.error.rfind("t.json:", 0), 0u) << p.error;
  }
}

TEST(SceneJson, TransformsComposeScaleRotateTranslate) {
  const std::string text = R"({"materials": {"m": {}}, "objects": [{"type": "sphere",
    "material": "m", "transform": {"scale": 2, "rotate": [0, 0, 1, 90], "translate": [1, 2, 3]}}]})";
  const SceneParse p = parse_scene(text, "t.json");
  ASSERT_TRUE(p.ok()) << p.error;
  const ObjectDesc& o = p.scene.objects[0];
  // (1,0,0) scaled to (2,0,0), rotated +90° about z to (0,2,0), moved to (1,4,3).
  const Vec3<double> x = Vec3<double>(1, 0, 0) * o.linear + o.translation;
  EXPECT_NEAR((x - Vec3<double>(1, 4, 3)).norm(), 0, 1e-12);
}

TEST(SceneJson, RelativePathsResolveAgainstTheSceneDirectory) {
  const std::string text = R"({"textures": {"t": {"type": "image", "path": "img/a.png"}},
    "materials": {"m": {"texture": "t"}},
    "objects": [{"type": "mesh", "material": "m", "path": "../meshes/b.obj"},
                {"type": "mesh", "material": "m", "path": "/abs/c.obj"}]})";
  const SceneParse p = parse_scene(text, "scenes/x.json", "/data/scenes");
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.scene.textures[0].path, "/data/scenes/img/a.png");
  EXPECT_EQ(p.scene.objects[0].path, "/data/meshes/b.obj");
  EXPECT_EQ(p.scene.objects[1].path, "/abs/c.obj");
}

TEST(SceneJson, MissingFileIsAnError) {
  const SceneParse p = load_scene("/nonexistent/scene.json");
  EXPECT_EQ(p.error, "/nonexistent/scene.json: cannot open");
}

}  // namespace
}  // namespace dgtex::render
