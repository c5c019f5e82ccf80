// `dgtex tangents in.{obj,gltf,glb,ply} -o out.{gltf,glb,ply}`: texture tangents written with
// the mesh — MikkTSpace's per corner (the default; vertices are split where corners differ, as
// a per-vertex attribute needs) or the seed's §2 per vertex (--method seed) — as a glTF TANGENT
// attribute or PLY properties tx ty tz tw, chosen by the output's extension. A JSON summary on
// stdout; when the input already carries TANGENT, the angular difference to ours.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dgtex::cli {

struct TangentsOptions {
  std::string input;
  std::string output = "tangents.gltf";
  std::string method = "mikktspace";
};

CLI::App* add_tangents_command(CLI::App& app, TangentsOptions& options);
int run_tangents(const TangentsOptions& options);

}  // namespace dgtex::cli
