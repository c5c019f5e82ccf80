# Programs that show how to use dgtex in your own renderer; each checks its own result and is
# run as a test.
foreach(example filter_your_hits batched_footprints)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE dgtex::dgtex dgtex_build_options)
  if(DGTEX_BUILD_TESTS)
    add_test(NAME example_${example} COMMAND ${example} ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
