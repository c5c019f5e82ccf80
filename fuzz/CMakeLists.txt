# libFuzzer targets (Clang only): cmake --preset fuzz && cmake --build --preset fuzz; scripts/fuzz.
foreach(format obj gltf)
  add_executable(${format}_fuzzer mesh_fuzzer.cpp)
  target_compile_definitions(${format}_fuzzer PRIVATE DGTEX_FUZZ_FORMAT=".${format}")
  target_link_libraries(${format}_fuzzer PRIVATE dgtex::dgtex)
  target_link_options(${format}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
