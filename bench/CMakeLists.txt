find_package(benchmark REQUIRED)
find_package(TBB REQUIRED)
add_executable(dgtex_bench neighborhood_bench.cpp footprint_bench.cpp wavefront_bench.cpp
               simd_context.cpp)
target_link_libraries(dgtex_bench PRIVATE dgtex::dgtex benchmark::benchmark_main dgtex_build_options)
add_library(dgtex_bench_scenes STATIC texture_scenes.cpp)
target_link_libraries(dgtex_bench_scenes PUBLIC dgtex::dgtex PRIVATE dgtex_build_options)
add_executable(dgtex_texture_quality texture_quality.cpp)
target_link_libraries(dgtex_texture_quality PRIVATE dgtex_bench_scenes PkgConfig::OIIO dgtex_build_options)
add_executable(dgtex_texture_bench texture_bench.cpp simd_context.cpp)
target_link_libraries(dgtex_texture_bench PRIVATE dgtex_bench_scenes PkgConfig::OIIO
                      benchmark::benchmark_main dgtex_build_options)
add_executable(dgtex_mesh_bench mesh_bench.cpp)
target_link_libraries(dgtex_mesh_bench PRIVATE dgtex::dgtex TBB::tbb benchmark::benchmark_main dgtex_build_options)
add_executable(dgtex_render_bench render_bench.cpp simd_context.cpp)
target_link_libraries(dgtex_render_bench PRIVATE dgtex::render benchmark::benchmark_main dgtex_build_options)
add_executable(dgtex_render_figures render_figures.cpp)
target_link_libraries(dgtex_render_figures PRIVATE dgtex::render dgtex_build_options)

# The footprint study's table and error maps (docs/footprint-accuracy.md).
add_executable(dgtex_footprint_study footprint_study.cpp)
target_link_libraries(dgtex_footprint_study PRIVATE dgtex::render dgtex_build_options)

# The shading study's table and crops (docs/shading.md).
add_executable(dgtex_shading_study shading_study.cpp)
target_link_libraries(dgtex_shading_study PRIVATE dgtex::render dgtex_build_options)

# The out-of-core benchmark's UDIM set and scenes (bench/out_of_core.sh).
add_executable(dgtex_out_of_core out_of_core.cpp)
target_link_libraries(dgtex_out_of_core PRIVATE PkgConfig::OIIO dgtex_build_options)
