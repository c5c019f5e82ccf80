find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# Debian 12's OpenImageIOConfig.cmake references /usr/include/opencv4 and the openimageio-tools
# binaries, which a plain libopenimageio-dev install lacks; its pkg-config file is sound.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_executable(dgtex_cli main.cpp neighborhood_command.cpp footprint_command.cpp figure.cpp)
set_target_properties(dgtex_cli PROPERTIES OUTPUT_NAME dgtex)
target_link_libraries(dgtex_cli PRIVATE dgtex::dgtex CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::OIIO
                      dgtex_warnings)
install(TARGETS dgtex_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
