# The dgtex CLI. The default job renders the built-in scene and prints the image's path; usage
# errors exit 2; bad input exits 1 and says why (file:line:column for scenes).
# A CLI run that must exit with `expected` (usage errors 2, bad input 1) and, if given, write
# a stderr matching the regular expression `message` (expect_exit_code.cmake).
function(dgtex_cli_exit_test name expected args)
  set(message)
  if(ARGC GREATER 3)
    set(message "-DMESSAGE=${ARGV3}")
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli> "-DARGS=${args}"
            -DEXPECTED=${expected} ${message}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_code.cmake)
endfunction()

# Standard output on a full disk (/dev/full): every command that prints (neighborhood's JSON,
# the summaries) exits 1 saying so, never 0 with its output lost (issue #26).
function(dgtex_cli_full_stdout_test name args)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli> "-DARGS=${args}" -DEXPECTED=1
            "-DMESSAGE=cannot write to standard output" -DSTDOUT=/dev/full
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_code.cmake)
endfunction()
dgtex_cli_full_stdout_test(cli_neighborhood_full_stdout "neighborhood")
dgtex_cli_full_stdout_test(cli_tangents_full_stdout
  "tangents /usr/share/assimp/models/OBJ/box.obj -o ${CMAKE_CURRENT_BINARY_DIR}/full-stdout.gltf")
dgtex_cli_full_stdout_test(cli_curvature_full_stdout
  "curvature /usr/share/assimp/models/OBJ/box.obj -o ${CMAKE_CURRENT_BINARY_DIR}/full-stdout.ply")
dgtex_cli_full_stdout_test(cli_render_full_stdout
  "render --width 8 --height 6 -q -o ${CMAKE_CURRENT_BINARY_DIR}/full-stdout.png")
dgtex_cli_full_stdout_test(cli_footprint_full_stdout
  "footprint -o ${CMAKE_CURRENT_BINARY_DIR}/full-stdout --table --samples 1000")
# Every command that writes files, into a directory it may not write: exit 1 naming the output,
# the previous file intact, no temporary left (expect_read_only_dir.cmake; as root, run as
# nobody).
function(dgtex_cli_read_only_dir_test name output args)
  set(prepare)
  if(ARGC GREATER 3)
    set(prepare "-DPREPARE=${ARGV3}")
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli> "-DARGS=${args}"
            -DOUTPUT=${output} ${prepare} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_read_only_dir.cmake)
endfunction()
dgtex_cli_read_only_dir_test(cli_render_read_only_dir x.png
  "render --width 8 --height 6 -q -o @DIR@/x.png")
dgtex_cli_read_only_dir_test(cli_render_exr_read_only_dir x.exr
  "render --width 8 --height 6 -q --aov uv -o @DIR@/x.exr")
dgtex_cli_read_only_dir_test(cli_tangents_read_only_dir x.gltf
  "tangents /usr/share/assimp/models/OBJ/box.obj -o @DIR@/x.gltf")
dgtex_cli_read_only_dir_test(cli_tangents_ply_read_only_dir x.ply
  "tangents /usr/share/assimp/models/OBJ/box.obj -o @DIR@/x.ply")
dgtex_cli_read_only_dir_test(cli_curvature_read_only_dir x.ply
  "curvature /usr/share/assimp/models/OBJ/box.obj -o @DIR@/x.ply --png @DIR@/x.png")
dgtex_cli_read_only_dir_test(cli_footprint_read_only_dir footprint.png
  "footprint -o @DIR@/footprint")
dgtex_cli_read_only_dir_test(cli_merge_read_only_dir full.exr
  "merge @WORK@/crop.exr -o @DIR@/full.exr"
  "render --width 8 --height 6 -q --crop 0,0,8,6 -o @WORK@/crop.exr")
dgtex_cli_exit_test(cli_tangents_unwritable_is_bad_input 1
  "tangents /usr/share/assimp/models/OBJ/box.obj -o /nonexistent-dir/x.gltf"
  "nonexistent-dir")

add_test(NAME cli_default_job COMMAND dgtex_cli)
set_tests_properties(cli_default_job PROPERTIES
  PASS_REGULAR_EXPRESSION "dgtex render: wrote /.*/dgtex-render\\.png \\(1280x720")
add_test(NAME cli_neighborhood_torus COMMAND dgtex_cli neighborhood)
set_tests_properties(cli_neighborhood_torus PROPERTIES
  PASS_REGULAR_EXPRESSION "\"gaussian_curvature\": 0\\.0933863424")
dgtex_cli_exit_test(cli_sphere_pole_is_bad_input 1
  "neighborhood --surface sphere -u 0.2 -v 0")
add_test(NAME cli_sphere_pole_says_why
  COMMAND dgtex_cli neighborhood --surface sphere -u 0.2 -v 0)
set_tests_properties(cli_sphere_pole_says_why PROPERTIES
  PASS_REGULAR_EXPRESSION "degenerate tangents")
dgtex_cli_exit_test(cli_unknown_surface_is_usage_error 2
  "neighborhood --surface klein")
add_test(NAME cli_implicit_float
  COMMAND dgtex_cli neighborhood --surface implicit-ellipsoid --precision float)
set_tests_properties(cli_implicit_float PROPERTIES PASS_REGULAR_EXPRESSION "\"valid\": true")
add_test(NAME cli_footprint_figures
  COMMAND dgtex_cli footprint -o ${CMAKE_CURRENT_BINARY_DIR}/footprint --table --samples 20000)
set_tests_properties(cli_footprint_figures PROPERTIES
  PASS_REGULAR_EXPRESSION "max\\(L1, Linf\\) >= sigma1 \\| holds in 100\\.0%")
dgtex_cli_exit_test(cli_footprint_unwritable_is_bad_input 1
  "footprint -o /nonexistent-dir/footprint")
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
# Outputs by extension (any case); an unknown one, or the input itself, is a usage error and
# nothing is written.
add_test(NAME cli_tangents_ply_output
  COMMAND dgtex_cli tangents ${PROJECT_SOURCE_DIR}/tests/mesh/data/mikktspace/sphere.obj
          -o ${CMAKE_CURRENT_BINARY_DIR}/sphere-tangents.PLY)
set_tests_properties(cli_tangents_ply_output PROPERTIES
  PASS_REGULAR_EXPRESSION "\"method\": \"mikktspace\".*\"fallback_tangents\": 0")
dgtex_cli_exit_test(cli_tangents_unknown_output_is_usage_error 2
  "tangents /usr/share/assimp/models/OBJ/spider.obj -o ${CMAKE_CURRENT_BINARY_DIR}/spider.stl"
  "unknown output type")
dgtex_cli_exit_test(cli_tangents_output_is_input_is_usage_error 2
  "tangents ${CMAKE_CURRENT_BINARY_DIR}/sphere-tangents.PLY --method seed -o ${CMAKE_CURRENT_BINARY_DIR}/./sphere-tangents.PLY"
  "is the input")
set_tests_properties(cli_tangents_ply_output PROPERTIES FIXTURES_SETUP tangent_ply)
set_tests_properties(cli_tangents_output_is_input_is_usage_error PROPERTIES
  FIXTURES_REQUIRED tangent_ply)
dgtex_cli_exit_test(cli_tangents_missing_file_is_bad_input 1
  "tangents ${CMAKE_CURRENT_BINARY_DIR}/no-such.obj")
add_test(NAME cli_curvature_spider_ply
  COMMAND dgtex_cli curvature /usr/share/assimp/models/OBJ/spider.obj
          -o ${CMAKE_CURRENT_BINARY_DIR}/spider.ply --png ${CMAKE_CURRENT_BINARY_DIR}/spider.png)
set_tests_properties(cli_curvature_spider_ply PROPERTIES PASS_REGULAR_EXPRESSION "\"invalid_vertices\": 0")
dgtex_cli_exit_test(cli_curvature_unwritable_is_bad_input 1
  "curvature /usr/share/assimp/models/OBJ/spider.obj -o /nonexistent-dir/x.ply")
add_test(NAME cli_render_print_scene COMMAND dgtex_cli render --print-scene)
set_tests_properties(cli_render_print_scene PROPERTIES PASS_REGULAR_EXPRESSION "earthSpherical\\.jpg")
add_test(NAME cli_render_bad_scene_says_where
  COMMAND dgtex_cli render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-unknown-key.json -o bad.png)
set_tests_properties(cli_render_bad_scene_says_where PROPERTIES
  PASS_REGULAR_EXPRESSION "bad-unknown-key\\.json:3:5: camera\\.eyes: unknown key \"eyes\"")
dgtex_cli_exit_test(cli_render_bad_scene_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-unknown-key.json -o bad.png")
dgtex_cli_exit_test(cli_render_duplicate_key_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-duplicate-key.json -o bad.png"
  "bad-duplicate-key\\.json:3:5: camera\\.width: duplicate key \\(first at line 2, column 14\\)")
dgtex_cli_exit_test(cli_render_empty_rotate_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-empty-rotate.json -o bad.png"
  "bad-empty-rotate\\.json:4:30: objects\\[0\\]\\.transform\\.rotate: expected \\[x, y, z, degrees\\]")
dgtex_cli_exit_test(cli_render_missing_scene_is_bad_input 1
  "render /nonexistent.json")
dgtex_cli_exit_test(cli_render_unknown_filter_is_usage_error 2
  "render --filter gaussian")
dgtex_cli_exit_test(cli_render_unknown_footprint_is_usage_error 2
  "render --footprint beam" "--footprint: beam not in")
dgtex_cli_exit_test(cli_render_aov_needs_exr_is_usage_error 2
  "render --aov uv -o x.png")
dgtex_cli_exit_test(cli_render_missing_environment_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-environment.json -o bad.png"
  "bad-environment\\.json: environment: /nonexistent/sky\\.exr: cannot open")
dgtex_cli_exit_test(cli_render_bad_roughness_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-roughness.json -o bad.png"
  "bad-roughness\\.json:3:23: materials\\.m\\.roughness: expected a number in \\[0, 1\\]")
dgtex_cli_exit_test(cli_render_crop_outside_is_usage_error 2
  "render --width 16 --height 8 --crop 0,0,17,8 -o x.exr" "--crop 0,0,17,8: expected 0 <= x0 < x1 <= 16")
dgtex_cli_exit_test(cli_render_empty_crop_is_usage_error 2
  "render --width 16 --height 8 --crop 4,2,4,6 -o x.exr" "expected 0 <= x0 < x1")
dgtex_cli_exit_test(cli_render_crop_of_three_is_usage_error 2
  "render --crop 1,2,3")
dgtex_cli_exit_test(cli_merge_needs_exr_is_usage_error 2
  "merge a.exr -o full.png" "the output must be .exr")
dgtex_cli_exit_test(cli_merge_missing_crop_is_bad_input 1
  "merge /nonexistent/a.exr -o full.exr" "/nonexistent/a.exr")
dgtex_cli_exit_test(cli_render_unwritable_is_bad_input 1
  "render --width 8 --height 8 -o /nonexistent-dir/x.png")
# The tile cache's budget: out of range on the command line is a usage error, in a scene bad
# input at its position; a render over the memory budget is refused before it starts.
dgtex_cli_exit_test(cli_render_texture_cache_zero_is_usage_error 2
  "render --texture-cache-mb 0 -o x.png" "texture-cache-mb")
dgtex_cli_exit_test(cli_render_scene_texture_cache_zero_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-texture-cache.json -o bad.png"
  "bad-texture-cache\\.json:2:14: render\\.texture_cache_mb: expected")
# The texel budget of a texture read whole: a file over it is bad input naming the texture,
# the file and the budget; out of range, a usage error or bad input at its position.
dgtex_cli_exit_test(cli_render_texture_over_the_texel_budget_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/texture-budget.json --max-texture-texels 262143 -o tb.png"
  "textures\\.ribs: .*RibsNormal\\.png: 512x512 is over the texture budget of 262143 texels")
dgtex_cli_exit_test(cli_render_texture_within_the_texel_budget 0
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/texture-budget.json --max-texture-texels 262144 -q -o tb.png")
dgtex_cli_exit_test(cli_render_texel_budget_zero_is_usage_error 2
  "render --max-texture-texels 0 -o x.png" "max-texture-texels")
dgtex_cli_exit_test(cli_render_scene_texel_budget_zero_is_bad_input 1
  "render ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-texture-budget.json -o bad.png"
  "bad-texture-budget\\.json:2:14: render\\.max_texture_texels: expected")
dgtex_cli_exit_test(cli_render_over_the_memory_budget_is_bad_input 1
  "render --width 4000 --height 4000 -o big.png"
  "the render would need .* over the budget of 1 MiB \\(DGTEX_MEMORY_BUDGET_MB\\)")
set_tests_properties(cli_render_over_the_memory_budget_is_bad_input PROPERTIES
  ENVIRONMENT DGTEX_MEMORY_BUDGET_MB=1)
add_test(NAME cli_render_aovs_exr
  COMMAND dgtex_cli render --width 64 --height 36 --aov uv,jacobian,sigma,lod,normal,depth,curvature
          --filter trilinear --norm heckbert --spp 4 --threads 2 -o aovs.exr)
set_tests_properties(cli_render_aovs_exr PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote /.*/aovs\\.exr \\(64x36, 4 spp, trilinear")
# EWA's speed settings from the command line, and the flags that override them.
add_test(NAME cli_render_fast_ewa
  COMMAND dgtex_cli render --width 64 --height 36 --fast-ewa -q -o fast-ewa.png)
set_tests_properties(cli_render_fast_ewa PROPERTIES
  PASS_REGULAR_EXPRESSION "EWA cutoff 2 sigma, minor 0\\.5 texels, max aniso 8, ")
# What the flags do to the image (byte-compared renders): --fast-ewa changes an EWA render,
# flags given with it override it (back to the defaults here), and it leaves other filters alone.
function(dgtex_compare_renders name expect args_a args_b)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli> "-DARGS_A=${args_a}" "-DARGS_B=${args_b}"
            -DOUT_A=${CMAKE_CURRENT_BINARY_DIR}/${name}-a.png
            -DOUT_B=${CMAKE_CURRENT_BINARY_DIR}/${name}-b.png -DEXPECT=${expect}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
endfunction()
set(small "render --width 64 --height 36 -q")
dgtex_compare_renders(cli_render_fast_ewa_changes_ewa different "${small}" "${small} --fast-ewa")
dgtex_compare_renders(cli_render_ewa_flags_override_fast_ewa same "${small}"
  "${small} --fast-ewa --ewa-cutoff 3 --ewa-minor-texels 1 --max-aniso 16")
dgtex_compare_renders(cli_render_fast_ewa_leaves_other_filters_alone same
  "${small} --filter trilinear" "${small} --filter trilinear --fast-ewa")
dgtex_compare_renders(cli_render_filter_flag_changes_the_image different
  "${small} --filter trilinear" "${small} --filter nearest")
dgtex_cli_exit_test(cli_render_ewa_cutoff_out_of_range_is_usage_error 2
  "render --ewa-cutoff 5")
# Every example scene renders (small).
file(GLOB example_scenes ${PROJECT_SOURCE_DIR}/scenes/*.json)
foreach(scene ${example_scenes})
  get_filename_component(name ${scene} NAME_WE)
  add_test(NAME cli_render_scene_${name}
    COMMAND dgtex_cli render ${scene} --width 64 --height 40 -q -o scene-${name}.png)
  set_tests_properties(cli_render_scene_${name} PROPERTIES PASS_REGULAR_EXPRESSION "wrote /.*/scene-${name}\\.png")
endforeach()
# The commands' JSON outputs against golden files (tests/tools/data; compare_json.py --update
# regenerates one, for a deliberate change). Paths that depend on the build tree are ignored.
function(dgtex_golden_json name golden)
  add_test(NAME ${name}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_json.py
            ${CMAKE_CURRENT_SOURCE_DIR}/data/${golden} --ignore input,output,png
            -- $<TARGET_FILE:dgtex_cli> ${ARGN})
endfunction()
dgtex_golden_json(cli_neighborhood_torus_golden neighborhood-torus.json neighborhood)
dgtex_golden_json(cli_neighborhood_implicit_float_golden neighborhood-implicit-ellipsoid-float.json
  neighborhood --surface implicit-ellipsoid --precision float)
dgtex_golden_json(cli_tangents_spider_golden tangents-spider.json
  tangents /usr/share/assimp/models/OBJ/spider.obj -o ${CMAKE_CURRENT_BINARY_DIR}/golden-spider.gltf)
dgtex_golden_json(cli_tangents_spider_seed_golden tangents-spider-seed.json
  tangents /usr/share/assimp/models/OBJ/spider.obj --method seed
  -o ${CMAKE_CURRENT_BINARY_DIR}/golden-spider-seed.glb)
dgtex_golden_json(cli_curvature_spider_golden curvature-spider.json
  curvature /usr/share/assimp/models/OBJ/spider.obj -o ${CMAKE_CURRENT_BINARY_DIR}/golden-spider.ply)

# Hostile options (issue #26): NaN, which passes a plain range check; a thread count past the
# cap; an upper-case .EXR, which must still be a float EXR.
foreach(option lod-bias max-aniso ewa-cutoff ewa-minor-texels)
  dgtex_cli_exit_test(cli_render_${option}_nan_is_usage_error 2
  "render -q --width 8 --height 8 --${option} nan -o ${CMAKE_CURRENT_BINARY_DIR}/nan.png"
  "--${option}.*not a finite number: nan")
endforeach()
dgtex_cli_exit_test(cli_render_too_many_threads_is_usage_error 2
  "render -q --width 8 --height 8 --threads 65537 -o ${CMAKE_CURRENT_BINARY_DIR}/t.png"
  "--threads.*65537")
add_test(NAME cli_render_upper_case_exr_is_float
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/upper.EXR
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_float_exr.cmake)
# A .ply "file" that is a directory: said so, naming it, before any reader sees it; exit 1.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/directory.ply)
dgtex_cli_exit_test(cli_curvature_of_a_directory_is_bad_input 1
  "curvature ${CMAKE_CURRENT_BINARY_DIR}/directory.ply -o ${CMAKE_CURRENT_BINARY_DIR}/dir-out.ply"
  "^dgtex curvature: [^\n]*directory\.ply: not a regular file")
add_test(NAME cli_curvature_outputs_are_all_or_nothing
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:dgtex_cli>
          -DMESH=/usr/share/assimp/models/OBJ/spider.obj
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/curvature_outputs
          -P ${CMAKE_CURRENT_SOURCE_DIR}/curvature_outputs.cmake)
