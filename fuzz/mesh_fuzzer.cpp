// libFuzzer target for the mesh loaders: arbitrary bytes as an OBJ (DGTEX_FUZZ_FORMAT = ".obj"),
// glTF (".gltf") or PLY (".ply") file. A load must either fail with an error naming the file or
// give a mesh that validates, and whose tangents (§2 and MikkTSpace) and curvatures are finite —
// never a crash, a sanitizer report or a NaN.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dgtex/mesh/curvature.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/mesh/tangents.hpp"

#ifndef DGTEX_FUZZ_FORMAT
#error "define DGTEX_FUZZ_FORMAT as the file extension"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/dgtex-fuzz-" + std::to_string(getpid()) + DGTEX_FUZZ_FORMAT;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  const dgtex::MeshLoad l = dgtex::load_mesh(path);
  if (!l.ok()) {
    if (l.error.find(path) == std::string::npos) std::abort();  // errors must name the file
    return 0;
  }
  if (!dgtex::validate(l.mesh).empty()) std::abort();
  if (l.mesh.triangles.size() > 20000) return 0;  // keep each input cheap
  for (const auto& t : dgtex::vertex_tangents(l.mesh))
    if (!t.dpdu.allFinite() || !t.dpdv.allFinite()) std::abort();
  const dgtex::MikkTSpaceResult mt = dgtex::mikktspace_tangents(l.mesh);
  if (!mt.ok() || mt.corners.size() != 3 * l.mesh.triangles.size()) std::abort();
  for (const auto& c : mt.corners)
    if (!c.tangent.allFinite() || (c.sign != 1 && c.sign != -1)) std::abort();
  for (const auto& c : dgtex::vertex_curvatures(l.mesh))
    if (c.valid && !(std::isfinite(c.kappa1) && std::isfinite(c.kappa2))) std::abort();
  return 0;
}
