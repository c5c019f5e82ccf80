add_library(dgtex
  geometry/neighborhood.cpp
  geometry/implicit_neighborhood.cpp
  geometry/sincos.cpp
  geometry/bezier_block.cpp
  mapping/functional_maps.cpp
  camera/camera.cpp
  camera/ray.cpp
  camera/wavefront.cpp
  footprint/texture_jacobian.cpp
  footprint/footprint.cpp
  footprint/pixel_footprints.cpp
  footprint/ray_jacobian.cpp
  mesh/curvature.cpp
  mesh/gltf.cpp
  mesh/mesh.cpp
  mesh/ply.cpp
  mesh/mikktspace.cpp
  mesh/tangents.cpp
  mesh/triangle_hit.cpp
  texture/cached_levels.cpp
  texture/exr_header.cpp
  texture/image.cpp
  texture/procedural.cpp
  texture/solid_texture.cpp
  texture/ewa.cpp
  texture/pyramid.cpp
  texture/summed_area_table.cpp
  texture/texture.cpp
  texture/texture_file.cpp
  texture/tile_cache.cpp
  texture/trilinear_batch.cpp
  texture/udim.cpp
  shading/environment.cpp
  shading/ggx.cpp
  shading/glossy_brdf.cpp
  shading/specular_aa.cpp
  shading/texture_system.cpp
  wavefront/interface.cpp
  wavefront/ray_cone.cpp
  wavefront/ray_differential_tracing.cpp
  wavefront/specular_footprint.cpp
  wavefront/wavefront_tracing.cpp
  math/projective_map.cpp
  math/simd_level.cpp
  math/status.cpp
)
add_library(dgtex::dgtex ALIAS dgtex)
find_package(TBB REQUIRED)
find_package(draco REQUIRED)  # KHR_draco_mesh_compression in glTF files
target_include_directories(dgtex PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Private headers shared by several modules live in src/internal/ and are included as
# "internal/…" (docs/architecture.md); none is installed.
target_include_directories(dgtex PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dgtex PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:dgtex_build_options>
                      PkgConfig::OIIO tinyobjloader::tinyobjloader
                      TinyGLTF::TinyGLTF TBB::tbb draco::draco nlohmann_json::nlohmann_json)
target_compile_features(dgtex PUBLIC cxx_std_20)
set_target_properties(dgtex PROPERTIES POSITION_INDEPENDENT_CODE ON)

# glibc's libmvec: vector sin/cos for the surfaces' block derivatives — of doubles (Eigen 3.4
# vectorises them for float only; measured 4× faster than std::sin + std::cos, its AVX2 entry
# points another 3.2×), and of floats eight at a time (2.5× Eigen's four); the AVX2 entry
# points run only where the CPU has AVX2. glibc declares
# them only under -ffast-math, so geometry/sincos.cpp calls the vector-ABI entry points
# itself; without libmvec it falls back to std::sin/cos.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_compiles([=[
#include <immintrin.h>
extern "C" __m128d _ZGVbN2v_sin(__m128d);
extern "C" __m128d _ZGVbN2v_cos(__m128d);
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_sin(__m256d);
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_cos(__m256d);
extern "C" [[gnu::target("avx2")]] __m256 _ZGVdN8v_sinf(__m256);
extern "C" [[gnu::target("avx2")]] __m256 _ZGVdN8v_cosf(__m256);
[[gnu::target("avx2")]] double four(double x) {
  return _mm256_cvtsd_f64(_ZGVdN4v_sin(_ZGVdN4v_cos(_mm256_set1_pd(x)))) +
         _mm256_cvtss_f32(_ZGVdN8v_sinf(_ZGVdN8v_cosf(_mm256_set1_ps(float(x)))));
}
int main(int argc, char**) {
  // (Links the AVX2 entry points; runs them only where asked, never here.)
  return _mm_cvtsd_f64(_ZGVbN2v_sin(_ZGVbN2v_cos(_mm_set1_pd(0.5)))) > 2 || (argc > 9 && four(0.5) > 2);
}
]=] DGTEX_HAVE_LIBMVEC)
unset(CMAKE_REQUIRED_LIBRARIES)
if(DGTEX_HAVE_LIBMVEC)
  set_source_files_properties(geometry/sincos.cpp PROPERTIES
                              COMPILE_DEFINITIONS DGTEX_HAVE_LIBMVEC=1)
  target_link_libraries(dgtex PRIVATE mvec)
endif()

# The renderer: Embree 3 for meshes, oneTBB for tiles, nlohmann-json for scene files. A
# separate library so that users who only want the differential geometry do not need them.
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
add_library(dgtex_render
  render/aov.cpp
  render/default_scene.cpp
  render/exact_shapes.cpp
  render/frame_output.cpp
  render/integrator.cpp
  render/json_positions.cpp
  render/mesh_preview.cpp
  render/mesh_scene.cpp
  render/normal_perturbation.cpp
  render/overrides.cpp
  render/patches.cpp
  render/render_scene.cpp
  render/renderer.cpp
  render/scene_json.cpp
  render/texture_coords.cpp
  render/world.cpp
)
add_library(dgtex::render ALIAS dgtex_render)
target_link_libraries(dgtex_render PUBLIC dgtex TBB::tbb
                      PRIVATE $<BUILD_INTERFACE:dgtex_build_options> embree
                      nlohmann_json::nlohmann_json)
set_target_properties(dgtex_render PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME render)

# MikkTSpace's decisions are taken on float values (a UV area's sign, an equality), so its
# arithmetic must round as the reference's does: no fused multiply-adds.
set_source_files_properties(mesh/mikktspace.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The fuzzers' build (the sanitize preset) gives every file cheap coverage counters; the files
# that parse untrusted input also get comparison tracing, which lets libFuzzer find the
# keywords and magic numbers it compares against. Not everywhere: tracing is a call at every
# comparison, and it made the renderer's tests three times slower under the sanitizers.
if(DGTEX_BUILD_FUZZERS)
  set_source_files_properties(mesh/mesh.cpp mesh/gltf.cpp mesh/ply.cpp render/json_positions.cpp
                              render/scene_json.cpp
                              PROPERTIES COMPILE_OPTIONS -fsanitize-coverage=trace-cmp)
endif()
