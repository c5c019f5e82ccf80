find_package(benchmark REQUIRED)
add_executable(dgtex_bench neighborhood_bench.cpp footprint_bench.cpp wavefront_bench.cpp)
target_link_libraries(dgtex_bench PRIVATE dgtex::dgtex benchmark::benchmark_main dgtex_warnings)
