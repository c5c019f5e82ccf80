// dgtex — the command line. Exit codes: 0 ok, 1 bad input, 2 usage.
//
// With no subcommand it runs its main job: `dgtex render` of the built-in scene, written to
// dgtex-render.png (the path is printed).
#include <CLI/CLI.hpp>
#include <iostream>

#include "curvature_command.hpp"
#include "footprint_command.hpp"
#include "neighborhood_command.hpp"
#include "render_command.hpp"
#include "tangents_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dgtex: the differential geometry of texture mapping and shading"};
  app.require_subcommand(0, 1);
  dgtex::cli::NeighborhoodOptions neighborhood;
  CLI::App* neighborhood_cmd = dgtex::cli::add_neighborhood_command(app, neighborhood);
  dgtex::cli::FootprintOptions footprint;
  CLI::App* footprint_cmd = dgtex::cli::add_footprint_command(app, footprint);
  dgtex::cli::TangentsOptions tangents;
  CLI::App* tangents_cmd = dgtex::cli::add_tangents_command(app, tangents);
  dgtex::cli::CurvatureOptions curvature;
  CLI::App* curvature_cmd = dgtex::cli::add_curvature_command(app, curvature);
  dgtex::cli::RenderOptions render;
  dgtex::cli::add_render_command(app, render);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*footprint_cmd) return dgtex::cli::run_footprint(footprint);
  if (*tangents_cmd) return dgtex::cli::run_tangents(tangents);
  if (*curvature_cmd) return dgtex::cli::run_curvature(curvature);
  if (*neighborhood_cmd) return dgtex::cli::run_neighborhood(neighborhood);
  return dgtex::cli::run_render(render);  // `dgtex render`, and the default job
}
