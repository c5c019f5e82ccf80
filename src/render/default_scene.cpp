#include "dgtex/render/scene_json.hpp"

namespace dgtex::render {

// The built-in scene (docs/scene-format.md explains every key). Its real textures and the
// spider come from Debian's assimp-testmodels, its sky from blender-data; each has a procedural
// fallback or is optional, so the scene still renders (and says so) without those packages.
std::string_view default_scene_json() {
  return R"json({
  "camera": {"eye": [0, 2.2, 8.5], "target": [0, 0.9, 0], "up": [0, 1, 0], "fov_y": 38,
             "width": 1280, "height": 720},
  "render": {"spp": 1, "filter": "ewa", "max_depth": 8,
             "background": [0.55, 0.7, 0.9], "ambient": [0.18, 0.18, 0.2]},
  "environment": {"path": "/usr/share/blender/datafiles/studiolights/world/courtyard.exr",
                  "rotation": 200, "samples": 0, "fallback_sky": true},
  "textures": {
    "checker": {"type": "checker", "squares": 8,
                "colors": [[0.9, 0.9, 0.9], [0.08, 0.08, 0.08]]},
    "earth_spherical": {"type": "image", "fallback": "checker",
      "path": "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthSpherical.jpg"},
    "earth_cylindric": {"type": "image", "fallback": "grid",
      "path": "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthCylindric.jpg"},
    "ribs": {"type": "image", "transfer": "linear", "fallback": "grid",
      "path": "/usr/share/assimp/models/glTF2/ClearCoat-glTF/RibsNormal.png",
      "squares": 16, "line_width": 0.3, "colors": [[0.5, 0.5, 1], [0.75, 0.5, 0.93]]}
  },
  "materials": {
    "floor": {"type": "diffuse", "color": [1, 1, 1], "texture": "checker",
              "uv_scale": [0.125, 0.125]},
    "mirror": {"type": "mirror", "color": [0.9, 0.9, 0.9]},
    "glass": {"type": "glass", "ior": 1.5},
    "earth": {"type": "diffuse", "color": [1, 1, 1], "texture": "earth_spherical",
              "mapping": "spherical"},
    "earth_cylinder": {"type": "diffuse", "color": [1, 1, 1], "texture": "earth_cylindric",
                       "mapping": "cylindrical"},
    "spider": {"type": "diffuse", "color": [0.75, 0.65, 0.55]},
    "ribbed": {"type": "glossy", "color": [1.0, 0.72, 0.3], "metallic": 1, "roughness": 0.25,
               "normal_map": "ribs", "uv_scale": [6, 2]}
  },
  "objects": [
    {"type": "plane", "name": "floor", "material": "floor",
     "transform": {"rotate": [1, 0, 0, -90]}},
    {"type": "sphere", "name": "mirror ball", "material": "mirror", "radius": 1,
     "transform": {"translate": [-3.1, 1, -0.6]}},
    {"type": "sphere", "name": "glass ball", "material": "glass", "radius": 0.9,
     "transform": {"translate": [-1.0, 0.9, 1.7]}},
    {"type": "sphere", "name": "globe", "material": "earth", "radius": 1,
     "transform": {"rotate": [[1, 0, 0, -90], [0, 1, 0, 200]], "translate": [1.3, 1, -0.2]}},
    {"type": "cylinder", "name": "column", "material": "earth_cylinder", "radius": 0.7,
     "height": 2, "transform": {"rotate": [[1, 0, 0, -90], [0, 1, 0, 160]],
                                "translate": [3.5, 1, -1.4]}},
    {"type": "mesh", "name": "spider", "material": "spider", "optional": true,
     "path": "/usr/share/assimp/models/OBJ/spider.obj", "file_materials": true,
     "transform": {"scale": 0.013, "rotate": [0, 1, 0, -50], "translate": [2.7, 0.6, 2.4]}},
    {"type": "torus", "name": "ribbed ring", "material": "ribbed", "radius": 0.55,
     "minor_radius": 0.2, "transform": {"rotate": [1, 0, 0, -90], "translate": [0.7, 0.2, 2.5]}}
  ],
  "lights": [
    {"type": "directional", "direction": [-0.45, -1, -0.55], "intensity": 1.0},
    {"type": "point", "position": [3, 5, 6], "intensity": 12}
  ]
})json";
}

SceneParse default_scene() {
  return parse_scene(default_scene_json(), "<built-in scene>");
}

}  // namespace dgtex::render
