# The dgtex CLI: the default job prints a valid neighbourhood as JSON; usage errors exit 2;
# an invalid neighbourhood exits 1 and says why.
add_test(NAME cli_default_job COMMAND dgtex_cli)
set_tests_properties(cli_default_job PROPERTIES
  PASS_REGULAR_EXPRESSION "\"gaussian_curvature\": 0\\.0933863424")
add_test(NAME cli_sphere_pole_is_bad_input
  COMMAND dgtex_cli neighborhood --surface sphere -u 0.2 -v 0)
set_tests_properties(cli_sphere_pole_is_bad_input PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_sphere_pole_says_why
  COMMAND dgtex_cli neighborhood --surface sphere -u 0.2 -v 0)
set_tests_properties(cli_sphere_pole_says_why PROPERTIES
  PASS_REGULAR_EXPRESSION "degenerate tangents")
add_test(NAME cli_unknown_surface_is_usage_error
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli> "-DARGS=neighborhood --surface klein"
          -DEXPECTED=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_code.cmake)
add_test(NAME cli_implicit_float
  COMMAND dgtex_cli neighborhood --surface implicit-ellipsoid --precision float)
set_tests_properties(cli_implicit_float PROPERTIES PASS_REGULAR_EXPRESSION "\"valid\": true")
add_test(NAME cli_footprint_figures
  COMMAND dgtex_cli footprint -o ${CMAKE_CURRENT_BINARY_DIR}/footprint --table --samples 20000)
set_tests_properties(cli_footprint_figures PROPERTIES
  PASS_REGULAR_EXPRESSION "max\\(L1, Linf\\) >= sigma1 \\| holds in 100\\.0%")
add_test(NAME cli_footprint_unwritable_is_bad_input
  COMMAND dgtex_cli footprint -o /nonexistent-dir/footprint)
set_tests_properties(cli_footprint_unwritable_is_bad_input PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_tangents_spider_gltf
  COMMAND dgtex_cli tangents /usr/share/assimp/models/OBJ/spider.obj
          -o ${CMAKE_CURRENT_BINARY_DIR}/spider.gltf)
set_tests_properties(cli_tangents_spider_gltf PROPERTIES PASS_REGULAR_EXPRESSION "\"triangles\": 1368")
# The only assimp-testmodels file with TANGENT has no UVs: every vertex falls back, and the
# comparison reports that nothing could be compared.
add_test(NAME cli_tangents_gltf_without_uvs_falls_back
  COMMAND dgtex_cli tangents
          /usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf
          -o ${CMAKE_CURRENT_BINARY_DIR}/cube.glb)
set_tests_properties(cli_tangents_gltf_without_uvs_falls_back PROPERTIES
  PASS_REGULAR_EXPRESSION "\"fallback_tangents\": 24,.*\"compared\": 0")
add_test(NAME cli_tangents_missing_file_is_bad_input
  COMMAND dgtex_cli tangents ${CMAKE_CURRENT_BINARY_DIR}/no-such.obj)
set_tests_properties(cli_tangents_missing_file_is_bad_input PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_curvature_spider_ply
  COMMAND dgtex_cli curvature /usr/share/assimp/models/OBJ/spider.obj
          -o ${CMAKE_CURRENT_BINARY_DIR}/spider.ply --png ${CMAKE_CURRENT_BINARY_DIR}/spider.png)
set_tests_properties(cli_curvature_spider_ply PROPERTIES PASS_REGULAR_EXPRESSION "\"invalid_vertices\": 0")
add_test(NAME cli_curvature_unwritable_is_bad_input
  COMMAND dgtex_cli curvature /usr/share/assimp/models/OBJ/spider.obj -o /nonexistent-dir/x.ply)
set_tests_properties(cli_curvature_unwritable_is_bad_input PROPERTIES WILL_FAIL TRUE)
