// `dgtex tangents in.{obj,gltf,glb,ply} -o out.{gltf,glb}`: the §2 per-vertex tangents written as a
// glTF TANGENT attribute (MikkTSpace layout), with a JSON summary on stdout — and, when the
// input already carries TANGENT, the angular difference to ours.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dgtex::cli {

struct TangentsOptions {
  std::string input;
  std::string output = "tangents.gltf";
};

CLI::App* add_tangents_command(CLI::App& app, TangentsOptions& options);
int run_tangents(const TangentsOptions& options);

}  // namespace dgtex::cli
