find_package(GTest REQUIRED)
find_package(TBB REQUIRED)
include(GoogleTest)

# One executable per module keeps rebuilds small; tests mirror the source tree.
function(dgtex_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dgtex::dgtex GTest::gtest_main dgtex_build_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

dgtex_test(math_test
  math/norms_test.cpp
  math/polynomial_roots_test.cpp
  math/small_matrix_test.cpp
  math/simd_level_test.cpp
  math/simd_scalar_test.cpp
  math/status_test.cpp)
# The environment's say over the SIMD level (dgtex/math/simd_level.hpp), in a process of its own.
add_test(NAME math_test_simd_baseline
  COMMAND math_test --gtest_filter=SimdLevelTest.TheEnvironmentCanAskForTheBaseline)
set_tests_properties(math_test_simd_baseline PROPERTIES ENVIRONMENT DGTEX_SIMD=baseline)
dgtex_test(geometry_test
  geometry/parametric_surfaces_test.cpp
  geometry/autodiff_surface_test.cpp
  geometry/neighborhood_test.cpp
  geometry/neighborhood_batch_test.cpp
  geometry/implicit_surfaces_test.cpp
  geometry/bad_input_test.cpp)
dgtex_test(mapping_test
  mapping/functional_maps_test.cpp)
dgtex_test(io_test
  io/atomic_file_test.cpp)

# The include graph against docs/architecture.md's layers, and a check that the check fails on
# a tree that breaks them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_graph
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py
          ${PROJECT_SOURCE_DIR})
add_test(NAME include_graph_catches_violations
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes_test.py)

if(DGTEX_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# find_package(dgtex CONFIG) from a fresh install prefix, by a tiny consumer project.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DDGTEX_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)

dgtex_test(camera_test
  camera/camera_test.cpp
  camera/ray_test.cpp
  camera/wavefront_test.cpp)
dgtex_test(footprint_test
  footprint/texture_jacobian_test.cpp
  footprint/footprint_test.cpp
  footprint/pixel_footprints_test.cpp
  footprint/bad_input_test.cpp)
dgtex_test(projective_test
  math/projective_map_test.cpp
  math/affine_map_test.cpp)
dgtex_test(wavefront_test
  wavefront/tracing_test.cpp
  wavefront/specular_footprint_test.cpp
  wavefront/events_test.cpp
  wavefront/ray_cone_test.cpp)
dgtex_test(texture_test
  texture/texture_test.cpp
  texture/texture_batch_test.cpp
  texture/solid_texture_test.cpp
  texture/filter_options_test.cpp
  texture/texture_file_test.cpp
  texture/tile_cache_test.cpp)
# The texture-file test makes its tiled files with OpenImageIO's make_texture (maketx's call).
target_link_libraries(texture_test PRIVATE PkgConfig::OIIO TBB::tbb)
target_compile_definitions(texture_test PRIVATE DGTEX_TEXTURE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/texture/data")
dgtex_test(shading_test
  shading/ggx_test.cpp
  shading/environment_test.cpp
  shading/specular_aa_test.cpp
  shading/texture_system_test.cpp)
# The TextureSystem test drives OpenImageIO's TextureSystem beside dgtex's.
target_link_libraries(shading_test PRIVATE PkgConfig::OIIO)
dgtex_test(mesh_test
  mesh/mesh_test.cpp
  mesh/mikktspace_test.cpp
  mesh/triangle_hit_test.cpp)
# The MikkTSpace test reads its inputs as the reference driver did, with tinyobjloader.
target_link_libraries(mesh_test PRIVATE tinyobjloader::tinyobjloader TBB::tbb)
target_compile_definitions(mesh_test PRIVATE DGTEX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/mesh/data")
dgtex_test(ply_test
  mesh/ply_test.cpp)
dgtex_test(render_test
  render/scene_json_test.cpp
  render/world_test.cpp
  render/renderer_test.cpp
  render/shading_render_test.cpp
  render/tiled_texture_render_test.cpp)
target_link_libraries(render_test PRIVATE dgtex::render PkgConfig::OIIO)
target_compile_definitions(render_test PRIVATE DGTEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Python package's tests (tests/python/, pytest): one CTest test per file, with the package
# from the build tree, the CLI and the C++ texture sampler to compare against, and the
# interpreter the package was built for.
if(TARGET dgtex_python)
  add_executable(sample_texture_tool python/sample_texture_tool.cpp)
  target_link_libraries(sample_texture_tool PRIVATE dgtex::dgtex dgtex_build_options)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${DGTEX_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;DGTEX_CLI=$<TARGET_FILE:dgtex_cli>;DGTEX_SAMPLE_TOOL=$<TARGET_FILE:sample_texture_tool>;DGTEX_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
  # cmake --install of the package alone into a fresh prefix, then import it from there.
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/python_install_prefix
      -DPYTHON=${Python3_EXECUTABLE} -DSITE=${DGTEX_PYTHON_INSTALL_DIR}
      -DVERSION=${PROJECT_VERSION}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.cmake)
endif()
