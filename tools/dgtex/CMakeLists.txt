find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# PkgConfig::OIIO comes from src/CMakeLists.txt.
add_executable(dgtex_cli main.cpp neighborhood_command.cpp footprint_command.cpp figure.cpp
                         tangents_command.cpp curvature_command.cpp render_command.cpp
                         merge_command.cpp)
set_target_properties(dgtex_cli PROPERTIES OUTPUT_NAME dgtex)
target_link_libraries(dgtex_cli PRIVATE dgtex::dgtex dgtex::render CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::OIIO
                      dgtex_build_options)
install(TARGETS dgtex_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
