// dgtex — the command line. Exit codes: 0 ok, 1 bad input, 2 usage.
//
// With no subcommand it runs its main job: `dgtex render` of the built-in scene, written to
// dgtex-render.png (the path is printed).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "curvature_command.hpp"
#include "dgtex/version.hpp"
#include "footprint_command.hpp"
#include "merge_command.hpp"
#include "neighborhood_command.hpp"
#include "render_command.hpp"
#include "tangents_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dgtex: the differential geometry of texture mapping and shading"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("dgtex ") + dgtex::version);
  int code = 0;
  // Each subcommand runs from its callback; with none, the app's own runs the default job.
  dgtex::cli::NeighborhoodOptions neighborhood;
  dgtex::cli::add_neighborhood_command(app, neighborhood)->callback([&] {
    code = dgtex::cli::run_neighborhood(neighborhood);
  });
  dgtex::cli::FootprintOptions footprint;
  dgtex::cli::add_footprint_command(app, footprint)->callback([&] {
    code = dgtex::cli::run_footprint(footprint);
  });
  dgtex::cli::TangentsOptions tangents;
  dgtex::cli::add_tangents_command(app, tangents)->callback([&] {
    code = dgtex::cli::run_tangents(tangents);
  });
  dgtex::cli::CurvatureOptions curvature;
  dgtex::cli::add_curvature_command(app, curvature)->callback([&] {
    code = dgtex::cli::run_curvature(curvature);
  });
  dgtex::cli::MergeOptions merge;
  dgtex::cli::add_merge_command(app, merge)->callback([&] { code = dgtex::cli::run_merge(merge); });
  dgtex::cli::RenderOptions render;
  dgtex::cli::add_render_command(app, render)->callback([&] {
    code = dgtex::cli::run_render(render);
  });
  app.callback([&] {
    if (app.get_subcommands().empty()) code = dgtex::cli::run_render(render);  // the default job
  });
  // Nothing escapes: a usage error is exit 2; running out of memory or any other exception is
  // exit 1 with what was running, never an abort.
  const auto running = [&] {
    const auto subs = app.get_subcommands();
    return subs.empty() ? std::string("render") : subs.front()->get_name();
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int usage = app.exit(e);
    return usage == 0 ? 0 : 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "dgtex " << running() << ": out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dgtex " << running() << ": " << e.what() << '\n';
    return 1;
  }
  // Standard output is an output too (neighborhood's JSON, the summaries): a full disk or a
  // closed pipe there is a failed run, not exit 0 with the output lost.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "dgtex " << running() << ": cannot write to standard output\n";
    return 1;
  }
  return code;
}
