// `dgtex curvature in.{obj,gltf,glb,ply} -o out.ply`: per-vertex principal curvatures and
// directions, mean and Gaussian curvature (seed §3) as an ASCII PLY, with vertex colours mapping
// the mean curvature (blue < 0 < red, symmetric range at the 98th percentile of |H|); with
// --png, also a false-colour orthographic picture of the same colours, lit by the normals.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dgtex::cli {

struct CurvatureOptions {
  std::string input;
  std::string output = "curvature.ply";
  std::string png;  ///< optional false-colour picture of H (orthographic, z-buffered)
};

CLI::App* add_curvature_command(CLI::App& app, CurvatureOptions& options);
int run_curvature(const CurvatureOptions& options);

}  // namespace dgtex::cli
