# Tests of the command-line programs: exit status and exact output for each case.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(GOLDEN ${CMAKE_CURRENT_SOURCE_DIR}/golden)

# lpe_cli_test(NAME STATUS ARGS...): runs lpe-comp ARGS, compares with golden/NAME.txt.
function(lpe_cli_test name status)
    add_test(NAME cli.${name}
             COMMAND bash ${EXPECT} ${status} ${GOLDEN}/${name}.txt $<TARGET_FILE:lpe-comp> ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES LABELS "diagnostics")
endfunction()

lpe_cli_test(match_in_order 0 match "C<RD>L" "C R:D L" "C R:G L" "C R:D:o=floor L:o=key")
lpe_cli_test(match_json 0 --json match "C.'1'.*" "C R:D:o=1 L" "C R:D L")
lpe_cli_test(match_bad_expression 2 match "C(.'mcoat'.*" "C L")
lpe_cli_test(match_bad_path 2 match "C<RD>L" "C R:D L" "C R L")
lpe_cli_test(match_path_without_emitter 2 match "C.*" "C R:D")
lpe_cli_test(check_lighting_gi_partition_diffuse 0 check --aov lighting --aov gi --universe "C<RD>.*")
lpe_cli_test(check_gi_sources_partition_gi 0 check --aov gi_lights --aov gi_emissive
             --aov gi_environment --universe "C<RD>(.+L|.*[OB])")
lpe_cli_test(check_coat_partition 0 check "--aov=beauty_no_coat=(C.*)-(C.'mcoat'.*)"
             "--aov=coat_all=C.'mcoat'.*")
lpe_cli_test(check_vray_elements_gaps 1 check --aov self_illumination --aov background
             --aov lighting --aov gi --aov specular --aov reflection --aov refraction --aov sss)
lpe_cli_test(check_overlap 1 check --aov "direct=CRL" --aov "lighting=C<RD>L" --universe "CRL")
lpe_cli_test(check_json 1 --json check --aov lighting --aov gi)
lpe_cli_test(check_unknown_preset 2 check --aov lightning)
lpe_cli_test(check_bad_layer_name 2 check --aov "diffuse direct=C<RD>L")
lpe_cli_test(check_bad_aov_expression 2 check --aov "coat_only=C(.'mcoat'.*")
lpe_cli_test(check_duplicate_name 2 check --aov "a=CL" --aov "a=CO")
lpe_cli_test(explain_crl 0 explain "CRL")
lpe_cli_test(explain_gi 0 explain "C<RD>(.+L|.*[OB])")
lpe_cli_test(explain_labels 0 explain "C<R[GS]'m1'>.'m1'+L")
lpe_cli_test(explain_never_matches 0 explain "C<VD>L")
lpe_cli_test(explain_camera_label 0 explain "C'cube'<RD>L")
lpe_cli_test(explain_no_listing 0 explain -n 0 "C<RD>L")
lpe_cli_test(explain_state_limit 2 --max-states 1000 explain "C.*R.{12}L")
lpe_cli_test(presets 0 presets)
lpe_cli_test(unknown_flag 2 match --frobnicate "CL" "C L")
lpe_cli_test(no_subcommand 2)
lpe_cli_test(bad_max_states 2 --max-states 3 explain "CL")

# The bundled example: the AOV file partitions the beauty, V-Ray's render elements do not.
lpe_cli_test(example_beauty_partition 0 check --aov-file ${PROJECT_SOURCE_DIR}/examples/beauty_partition/aovs.txt)
lpe_cli_test(example_vray_render_elements 1 check --aov-file
             ${PROJECT_SOURCE_DIR}/examples/beauty_partition/vray_render_elements.txt)
lpe_cli_test(aov_file_bad_expression 2 check --aov-file ${CMAKE_CURRENT_SOURCE_DIR}/inputs/bad_expression.txt)
lpe_cli_test(aov_file_unknown_preset 2 check --aov-file ${CMAKE_CURRENT_SOURCE_DIR}/inputs/unknown_preset.txt)
lpe_cli_test(aov_file_missing 2 check --aov-file ${CMAKE_CURRENT_SOURCE_DIR}/inputs/does_not_exist.txt)
lpe_cli_test(check_without_aovs 2 check)

# lpe-render: bad flags, bad scenes and bad expressions each give their message and exit 2.
function(lpe_render_cli_test name status)
    add_test(NAME cli.render_${name}
             COMMAND bash ${EXPECT} ${status} ${GOLDEN}/render_${name}.txt $<TARGET_FILE:lpe-render> ${ARGN})
    set_tests_properties(cli.render_${name} PROPERTIES LABELS "diagnostics")
endfunction()
set(FURNACE ${PROJECT_SOURCE_DIR}/examples/furnace/furnace.gltf)
set(SCRATCH scratch.exr)  # relative to the test directory, so messages do not name the build tree
lpe_render_cli_test(missing_scene 2 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/no_such_scene.gltf -o ${SCRATCH})
lpe_render_cli_test(malformed_json 2 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/malformed.gltf -o ${SCRATCH})
lpe_render_cli_test(index_out_of_range 2 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/bad_index.gltf -o ${SCRATCH})
lpe_render_cli_test(bad_resolution 2 ${FURNACE} -o ${SCRATCH} --res 64by64)
lpe_render_cli_test(bad_samples 2 ${FURNACE} -o ${SCRATCH} --samples 8:4)
lpe_render_cli_test(bad_crop 2 ${FURNACE} -o ${SCRATCH} --res 64x64 --crop 0,0,65,10)
lpe_render_cli_test(bad_integrator 2 ${FURNACE} -o ${SCRATCH} --integrator path)
lpe_render_cli_test(bad_sampler 2 ${FURNACE} -o ${SCRATCH} --sampler halton)
lpe_render_cli_test(bad_aov 2 ${FURNACE} -o ${SCRATCH} --aov "diffuse=C<RD L")
lpe_render_cli_test(unknown_preset 2 ${FURNACE} -o ${SCRATCH} --preset lightning)
lpe_render_cli_test(aov_matching_nothing 0 ${FURNACE} -o ${SCRATCH} --res 8x8 --spp 1 -q
                    "--aov=cube=C.'cube'.*")
# Method limits: before rendering, lpe-render names the AOVs (and a black beauty) the integrator
# cannot produce, with a shortest path, why and what to do; the report repeats it with the noise.
set(POINT_LIGHT ${CMAKE_CURRENT_SOURCE_DIR}/inputs/point_light.gltf)
lpe_render_cli_test(method_limits_bsdf 0 ${POINT_LIGHT} -o ${SCRATCH} --res 8x8 --spp 1 -q
                    --integrator bsdf "--aov=direct=C<RD>L")
lpe_render_cli_test(method_limits_mis 0 ${POINT_LIGHT} -o ${SCRATCH} --res 8x8 --spp 1 -q
                    "--aov=caustic=C<RD><RS>L" "--aov=mirror=C<RS>.*" "--aov=direct=C<RD>L")
add_test(NAME cli.render_method_limits_light
         COMMAND bash ${EXPECT} 0
                 "re:--integrator light cannot produce any of AOV 'glow' \\(C<RD>O\\): it will be black.*`C R:D(:[a-z]+=[a-z_]+)* O[^`]*` is light from an emissive object after a bounce.*render with --integrator mis, or declare the material a light"
                 $<TARGET_FILE:lpe-render> ${PROJECT_SOURCE_DIR}/examples/cornell/cornell.gltf
                 -o ${SCRATCH} --res 8x8 --spp 1 -q --integrator light "--aov=glow=C<RD>O")
add_test(NAME cli.render_report
         COMMAND bash ${EXPECT} 0
                 "re:report: 16x16 pixels, 8 samples each, [0-9]+ rays, 0 NaN or infinite contributions dropped.*structurally black with --integrator mis.*beauty +a caustic of a delta light, such as `C R:D:o=floor R:S:o=mirror L:o=bulb:delta`.*noise \\(variance of the pixel means.*beauty +[0-9.e+-]+, relative error of the mean.*noisiest pixels: \\([0-9]+, [0-9]+\\) [0-9.]+%, .*direct +[0-9.e+-]+, [0-9.]+% of the beauty's.*(no )?fireflies:"
                 $<TARGET_FILE:lpe-render> ${POINT_LIGHT} -o render_report.exr --res 16x16 --spp 8
                 "--aov=direct=C<RD>L")
set_tests_properties(cli.render_method_limits_light cli.render_report PROPERTIES LABELS "diagnostics")

# The image reader module: renders without image files never load it (nor OpenImageIO), and a
# render that needs it and cannot load it says so. LPE_IMAGE_READER replaces the search path.
set(NO_READER "LPE_IMAGE_READER=/nonexistent/lpe_image_reader.so")
set(ENVIRONMENT_IMAGE ${CMAKE_CURRENT_SOURCE_DIR}/inputs/environment_image.gltf)
lpe_render_cli_test(image_reader_missing 2 ${ENVIRONMENT_IMAGE} -o ${SCRATCH} --res 8x8 --spp 1 -q)
add_test(NAME cli.render_without_images_needs_no_image_reader
         COMMAND $<TARGET_FILE:lpe-render> ${POINT_LIGHT} -o no_reader.exr --res 8x8 --spp 1 -q)
set_tests_properties(cli.render_image_reader_missing cli.render_without_images_needs_no_image_reader
                     PROPERTIES ENVIRONMENT ${NO_READER})
add_test(NAME cli.render_does_not_link_openimageio
         COMMAND bash -c "! ldd \"$1\" | grep OpenImageIO" ldd_check $<TARGET_FILE:lpe-render>)
# lpe-comp reads and writes EXRs through libexr and PNGs through libpng: no OpenImageIO either.
add_test(NAME cli.comp_does_not_link_openimageio
         COMMAND bash -c "! ldd \"$1\" | grep OpenImageIO" ldd_check $<TARGET_FILE:lpe-comp>)
set_tests_properties(cli.render_without_images_needs_no_image_reader
                     cli.render_does_not_link_openimageio cli.comp_does_not_link_openimageio
                     PROPERTIES LABELS "diagnostics")

add_test(NAME cli.render_failure_leaves_output_intact
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_intact.sh $<TARGET_FILE:lpe-render>
                 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/malformed.gltf)
set_tests_properties(cli.render_failure_leaves_output_intact PROPERTIES LABELS "diagnostics")

# lpe-comp on a path log rendered by the first test (a fixture): eval, info, merge, and the
# refusals of damaged or mismatched logs.
set(CORNELL ${PROJECT_SOURCE_DIR}/examples/cornell/cornell.gltf)
set(PARTITION ${PROJECT_SOURCE_DIR}/examples/beauty_partition/aovs.txt)
add_test(NAME cli.log_render
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o log_render.exr --res 32x32 --spp 8 -q
                 --log small.lpl --log-prefix 2 --samples 0:8)
add_test(NAME cli.log_render_more
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o log_render_more.exr --res 32x32 -q
                 --log more.lpl --log-prefix 2 --samples 8:16)
add_test(NAME cli.log_render_other_k
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o log_render_other.exr --res 32x32 -q
                 --log other_k.lpl --log-prefix 3 --samples 8:16)
set_tests_properties(cli.log_render cli.log_render_more cli.log_render_other_k
                     PROPERTIES FIXTURES_SETUP small_log LABELS "diagnostics")
function(lpe_log_cli_test name status)
    lpe_cli_test(${name} ${status} ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED small_log)
endfunction()
# Counts and sizes depend on the render, which may differ in the last bits between CPUs: check
# the report's shape, not its numbers.
add_test(NAME cli.log_info COMMAND $<TARGET_FILE:lpe-comp> info small.lpl)
set_tests_properties(cli.log_info PROPERTIES FIXTURES_REQUIRED small_log LABELS "diagnostics"
    PASS_REGULAR_EXPRESSION "resolution:   32x32.*samples:      0:8 \\(8 per pixel\\).*key prefix:   K = 2.*entries:      [0-9]+; per pixel mean [0-9.]+, p95 [0-9]+, max [0-9]+.*bytes per pixel.*  0  C")
lpe_log_cli_test(log_eval_partition 0 eval small.lpl --aov-file ${PARTITION} -o small_layers.exr)
add_test(NAME cli.log_eval_ambiguous
         COMMAND $<TARGET_FILE:lpe-comp> eval small.lpl "--aov=deep=C.{3}<TS><RD>L" --aov lighting)
set_tests_properties(cli.log_eval_ambiguous PROPERTIES FIXTURES_REQUIRED small_log LABELS "diagnostics"
    PASS_REGULAR_EXPRESSION "deep +ambiguous: [0-9.e-]+% of the layer, [0-9.e-]+% of the beauty \\([0-9]+ keys\\).*lighting +exact")
# With --ambiguous-layers, the report still names each AOV's own expression.
add_test(NAME cli.log_eval_ambiguous_layers_json
         COMMAND $<TARGET_FILE:lpe-comp> --json eval small.lpl "--aov=deep=C.{3}<TS><RD>L"
                 "--aov=direct=C<RD>L" --ambiguous-layers)
set_tests_properties(cli.log_eval_ambiguous_layers_json PROPERTIES FIXTURES_REQUIRED small_log
    LABELS "diagnostics"
    PASS_REGULAR_EXPRESSION "\"name\": \"deep\", \"expression\": \"C\\.\\{3\\}<TS><RD>L\", \"exact\": false.*\"name\": \"direct\", \"expression\": \"C<RD>L\"")
add_test(NAME cli.log_eval_require_exact
         COMMAND bash ${EXPECT} 1 "re:--require-exact: some layers are ambiguous in this log"
                 $<TARGET_FILE:lpe-comp> eval small.lpl "--aov=deep=C.{3}<TS><RD>L" --require-exact)
set_tests_properties(cli.log_eval_require_exact PROPERTIES FIXTURES_REQUIRED small_log LABELS "diagnostics")
# Progress of the long steps, asked for off a terminal: a line per tenth of each step, each step
# ending at 100 %. A bad --progress value is a usage error.
add_test(NAME cli.log_eval_progress
         COMMAND bash ${EXPECT} 0
                 "re:reading small.lpl +[0-9]+%.*reading small.lpl +100%.*certifying [0-9]+ keys +100%.*evaluating 1 layers +100%.*writing progress_layers.exr +100%"
                 $<TARGET_FILE:lpe-comp> --progress always eval small.lpl --aov lighting
                 -o progress_layers.exr)
add_test(NAME cli.log_eval_bad_progress
         COMMAND bash ${EXPECT} 2 "re:--progress: sometimes not in \\{auto,always,never\\}"
                 $<TARGET_FILE:lpe-comp> --progress sometimes eval small.lpl --aov lighting)
set_tests_properties(cli.log_eval_progress cli.log_eval_bad_progress
                     PROPERTIES FIXTURES_REQUIRED small_log LABELS "diagnostics")
lpe_log_cli_test(log_eval_bad_expression 2 eval small.lpl "--aov=bad=C<RD")
lpe_log_cli_test(log_eval_not_a_log 2 eval ${CMAKE_CURRENT_SOURCE_DIR}/inputs/not_a_log.lpl --aov lighting)
lpe_log_cli_test(log_merge 0 merge small.lpl more.lpl -o merged.lpl)
lpe_log_cli_test(log_merge_mismatch 2 merge small.lpl other_k.lpl -o never.lpl)
lpe_log_cli_test(log_merge_overlap 2 merge small.lpl small.lpl -o never.lpl)
# One log merged alone is rewritten in the current format: a committed version-1 log as version 2,
# the same 1590 entries.
set(V1_LOG ${PROJECT_SOURCE_DIR}/tests/unit/render/data/cornell_12x20_v1.lpl)
add_test(NAME cli.log_merge_rewrites_v1 COMMAND $<TARGET_FILE:lpe-comp> merge ${V1_LOG} -o from_v1.lpl)
add_test(NAME cli.log_info_rewritten_v1 COMMAND $<TARGET_FILE:lpe-comp> info from_v1.lpl)
set_tests_properties(cli.log_merge_rewrites_v1 PROPERTIES FIXTURES_SETUP rewritten_v1
                     LABELS "diagnostics")
set_tests_properties(cli.log_info_rewritten_v1 PROPERTIES FIXTURES_REQUIRED rewritten_v1
    LABELS "diagnostics" PASS_REGULAR_EXPRESSION "Russian roulette from vertex 3.*keys:         228 .*entries:      1590;")
add_test(NAME cli.log_layers_back_to_beauty
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/back_to_beauty.sh small_layers.exr 1e-5
                 emission lighting gi specular reflection refraction sss)
set_tests_properties(cli.log_layers_back_to_beauty PROPERTIES FIXTURES_REQUIRED small_log
                     DEPENDS cli.log_eval_partition LABELS "diagnostics")
add_test(NAME cli.log_check_partition
         COMMAND bash ${EXPECT} 0 "re:overlaps carry 0% of the universe's energy, gaps 0%, undecided keys 0%"
                 $<TARGET_FILE:lpe-comp> check --log small.lpl --aov-file ${PARTITION})
add_test(NAME cli.log_check_vray_gaps
         COMMAND bash ${EXPECT} 1 "re:gaps [0-9.e-]+%, undecided keys 0%"
                 $<TARGET_FILE:lpe-comp> check --log small.lpl
                 --aov-file ${PROJECT_SOURCE_DIR}/examples/beauty_partition/vray_render_elements.txt)
set_tests_properties(cli.log_check_partition cli.log_check_vray_gaps
                     PROPERTIES FIXTURES_REQUIRED small_log LABELS "diagnostics")

# check --log names what the log's integrator cannot produce.
add_test(NAME cli.log_render_bsdf
         COMMAND $<TARGET_FILE:lpe-render> ${POINT_LIGHT} -o log_render_bsdf.exr --res 8x8 --spp 2
                 -q --integrator bsdf --log bsdf.lpl)
set_tests_properties(cli.log_render_bsdf PROPERTIES FIXTURES_SETUP bsdf_log LABELS "diagnostics")
add_test(NAME cli.log_check_method_limits
         COMMAND bash ${EXPECT} 0
                 "re:result: +the AOVs partition the universe.*black: +direct \\(all of it\\): `C R:D:o=floor L:o=bulb:delta` is light from a delta light, which --integrator bsdf \\(this render's\\) cannot produce.*note: the bsdf integrator takes no light samples.*render with --integrator mis"
                 $<TARGET_FILE:lpe-comp> check --log bsdf.lpl "--aov=direct=C<RD>L"
                 "--aov=rest=(C.*)-(C<RD>L)")
set_tests_properties(cli.log_check_method_limits PROPERTIES FIXTURES_REQUIRED bsdf_log
                     LABELS "diagnostics")

# Reduced-precision logs (--log-mantissa-bits): a bad value is a usage error that writes
# nothing; info, eval and check say the precision; merge takes the coarsest and cannot refine.
lpe_render_cli_test(bad_log_mantissa_bits 2 ${FURNACE} -o ${SCRATCH} --log never.lpl
                    --log-mantissa-bits 0)
lpe_render_cli_test(log_mantissa_bits_without_log 2 ${FURNACE} -o ${SCRATCH}
                    --log-mantissa-bits 12)
add_test(NAME cli.render_bad_log_mantissa_bits_writes_nothing
         COMMAND bash -c "rm -f nothing.exr nothing.lpl; \"$0\" \"$1\" -o nothing.exr --log nothing.lpl --log-mantissa-bits 24 --res 8x8 --spp 1 -q; test $? = 2 && test ! -e nothing.exr && test ! -e nothing.lpl"
                 $<TARGET_FILE:lpe-render> ${FURNACE})
add_test(NAME cli.log_render_rounded
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o log_render_rounded.exr --res 32x32 -q
                 --log rounded.lpl --log-prefix 2 --samples 8:16 --log-mantissa-bits 10)
set_tests_properties(cli.render_bad_log_mantissa_bits_writes_nothing PROPERTIES LABELS "diagnostics")
set_tests_properties(cli.log_render_rounded PROPERTIES FIXTURES_SETUP rounded_log
                     LABELS "diagnostics")
function(lpe_rounded_log_test name status expected)
    add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${status} ${expected}
                                      $<TARGET_FILE:lpe-comp> ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED "small_log;rounded_log"
                         LABELS "diagnostics")
endfunction()
lpe_rounded_log_test(log_info_rounded 0
    "re:values:       rounded to 10 mantissa bits: each sum within 4.9e-04 of its value" info rounded.lpl)
lpe_rounded_log_test(log_info_full 0 "re:values:       full float32 \\(23 mantissa bits\\)"
    info small.lpl)
lpe_rounded_log_test(log_info_rounded_json 0 "re:\"mantissa_bits\": 10, \"value_rounding_bound\": 0.00048828"
    --json info rounded.lpl)
lpe_rounded_log_test(log_eval_rounded 0
    "re:exact.*values: rounded to 10 mantissa bits.*'exact' is about which paths a layer takes"
    eval rounded.lpl --aov-file ${PARTITION})
lpe_rounded_log_test(log_check_rounded 0
    "re:back to beauty: .*\\(within float summation\\).*values: rounded to 10 mantissa bits.*within 0.000488281 of the renderer's own"
    check --log rounded.lpl --aov-file ${PARTITION})
lpe_rounded_log_test(log_merge_mixed_precision 0
    "re:note: the logs differ in precision. the merged log takes the coarsest, rounded to 10 mantissa bits"
    merge small.lpl rounded.lpl -o merged_rounded.lpl)
lpe_rounded_log_test(log_merge_cannot_refine 2
    "re:--log-mantissa-bits 16: the inputs' values are already rounded to 10 mantissa bits"
    merge rounded.lpl -o never.lpl --log-mantissa-bits 16)

# Russian roulette's start (--roulette-start): a bad value is a usage error that writes nothing;
# the EXR header, info and --json info state it (a version-1 log's is 3: every one predates
# roulette from vertex 5); merge refuses logs of another start.
lpe_render_cli_test(bad_roulette_start 2 ${FURNACE} -o ${SCRATCH} --roulette-start 0)
lpe_render_cli_test(roulette_start_past_max_depth 2 ${FURNACE} -o ${SCRATCH} --max-depth 4
                    --roulette-start 6)
add_test(NAME cli.render_bad_roulette_start_writes_nothing
         COMMAND bash -c "rm -f no_rr.exr no_rr.lpl; \"$0\" \"$1\" -o no_rr.exr --log no_rr.lpl --max-depth 4 --roulette-start 9 --res 8x8 --spp 1 -q; test $? = 2 && test ! -e no_rr.exr && test ! -e no_rr.lpl"
                 $<TARGET_FILE:lpe-render> ${FURNACE})
add_test(NAME cli.log_render_roulette
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o log_render_roulette.exr --res 32x32 -q
                 --log roulette3.lpl --log-prefix 2 --samples 8:16 --roulette-start 3)
set_tests_properties(cli.render_bad_roulette_start_writes_nothing PROPERTIES LABELS "diagnostics")
set_tests_properties(cli.log_render_roulette PROPERTIES FIXTURES_SETUP roulette_log
                     LABELS "diagnostics")
function(lpe_roulette_log_test name status expected)
    add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${status} ${expected} ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED "small_log;roulette_log"
                         LABELS "diagnostics")
endfunction()
lpe_roulette_log_test(log_exr_roulette_start 0 "re:lpe:roulette_start: \"3\""
    oiiotool --info -v log_render_roulette.exr)
lpe_roulette_log_test(log_info_roulette 0
    "re:settings:     mis, sobol sampler, max depth 8, Russian roulette from vertex 3, seed 0"
    $<TARGET_FILE:lpe-comp> info roulette3.lpl)
lpe_roulette_log_test(log_info_default_roulette 0
    "re:max depth 8, Russian roulette from vertex 5, seed" $<TARGET_FILE:lpe-comp> info small.lpl)
lpe_roulette_log_test(log_info_roulette_json 0 "re:\"max_depth\": 8, \"roulette_start\": 3,"
    $<TARGET_FILE:lpe-comp> --json info roulette3.lpl)
lpe_roulette_log_test(log_merge_other_roulette 2 ${GOLDEN}/log_merge_other_roulette.txt
    $<TARGET_FILE:lpe-comp> merge small.lpl roulette3.lpl -o never.lpl)

# lpe-comp run: comp files on a log at the default key prefix, on EXRs, and their refusals.
set(COMPS ${CMAKE_CURRENT_SOURCE_DIR}/inputs/comp)
set(BEAUTY_SPLIT ${PROJECT_SOURCE_DIR}/examples/comp/beauty_split.toml)
add_test(NAME cli.run_render
         COMMAND $<TARGET_FILE:lpe-render> ${CORNELL} -o run_render.exr --res 32x32 --spp 8 -q
                 --log run.lpl)
set_tests_properties(cli.run_render PROPERTIES FIXTURES_SETUP run_log LABELS "diagnostics")
function(lpe_run_cli_test name status expected)
    add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${status} ${expected} ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED run_log LABELS "diagnostics")
endfunction()
lpe_run_cli_test(run_beauty_split 0
    "re:ok +back to beauty: the layers partition C\\.\\*.*ok +GI from lights.*ok +the layers' pixels sum to the beauty.*result: the comp adds back up to the beauty"
    $<TARGET_FILE:lpe-comp> run ${BEAUTY_SPLIT} --log run.lpl -o run_out)
set_tests_properties(cli.run_beauty_split PROPERTIES FIXTURES_SETUP run_outputs)
# Independent of lpe-comp: oiiotool sums the layers it wrote and compares them with the beauty.
add_test(NAME cli.run_layers_back_to_beauty_oiiotool
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/back_to_beauty.sh run_out/layers.exr 1e-5
                 background emission lighting gi_lights gi_emissive gi_environment specular
                 reflection coat sheen refraction sss remainder)
add_test(NAME cli.run_check_layers_exr
         COMMAND bash ${EXPECT} 0 "re:13 layers.*back to beauty: .*\\(within 0.0001\\)"
                 $<TARGET_FILE:lpe-comp> check run_out/layers.exr)
add_test(NAME cli.run_check_exr_missing_layers
         COMMAND bash ${EXPECT} 1 "re:FAILED, tolerance"
                 $<TARGET_FILE:lpe-comp> check run_out/layers.exr --layer lighting --layer gi_lights)
add_test(NAME cli.run_check_exr_unknown_layer
         COMMAND bash ${EXPECT} 2 "re:has no layer 'lightning'. its layers are: background, emission, lighting"
                 $<TARGET_FILE:lpe-comp> check run_out/layers.exr --layer lightning)
add_test(NAME cli.run_previews_written
         COMMAND ${CMAKE_COMMAND} -E cat run_out/previews/beauty.png run_out/previews/comp.png
                 run_out/previews/remainder.png run_out/contact_sheet.png run_out/report.txt)
set_tests_properties(cli.run_layers_back_to_beauty_oiiotool cli.run_check_layers_exr
                     cli.run_check_exr_missing_layers cli.run_check_exr_unknown_layer
                     cli.run_previews_written
                     PROPERTIES FIXTURES_REQUIRED "run_log;run_outputs" LABELS "diagnostics")
lpe_run_cli_test(run_partial_fails 1
    "re:FAILED +back to beauty.*gap: `C [LOB]` is in no layer.*FAILED +the layers' pixels sum"
    $<TARGET_FILE:lpe-comp> run ${COMPS}/partial.toml --log run.lpl -o run_partial)
lpe_run_cli_test(run_partial_with_remainder 0 "re:remainder +exact.*result: the comp adds back up"
    $<TARGET_FILE:lpe-comp> run ${COMPS}/partial_with_remainder.toml --log run.lpl -o run_remainder)
# The example comp on the same log rounded to 10 mantissa bits (merge rounds it): still certified,
# and its layers still add back up to its beauty, in lpe-comp and in oiiotool.
add_test(NAME cli.run_round_log
         COMMAND $<TARGET_FILE:lpe-comp> merge run.lpl -o run_rounded.lpl --log-mantissa-bits 10)
set_tests_properties(cli.run_round_log PROPERTIES FIXTURES_REQUIRED run_log
                     FIXTURES_SETUP run_rounded LABELS "diagnostics")
lpe_run_cli_test(run_beauty_split_rounded 0
    "re:rounded to 10 mantissa bits.*ok +back to beauty: the layers partition C\\.\\*.*ok +the layers' pixels sum to the beauty.*result: the comp adds back up to the beauty"
    $<TARGET_FILE:lpe-comp> run ${BEAUTY_SPLIT} --log run_rounded.lpl -o run_rounded_out)
add_test(NAME cli.run_rounded_back_to_beauty_oiiotool
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/back_to_beauty.sh run_rounded_out/layers.exr 1e-5
                 background emission lighting gi_lights gi_emissive gi_environment specular
                 reflection coat sheen refraction sss remainder)
set_tests_properties(cli.run_beauty_split_rounded PROPERTIES FIXTURES_REQUIRED "run_log;run_rounded"
                     FIXTURES_SETUP run_rounded_outputs)
set_tests_properties(cli.run_rounded_back_to_beauty_oiiotool PROPERTIES
                     FIXTURES_REQUIRED "run_rounded;run_rounded_outputs" LABELS "diagnostics")
# Layers from an EXR by name, as from another renderer.
add_test(NAME cli.run_exr_layers
         COMMAND $<TARGET_FILE:lpe-comp> eval run.lpl --aov lighting --aov gi
                 "--aov=everything_else=(C.*)-(C<RD>.*)" -o run_foreign.exr)
set_tests_properties(cli.run_exr_layers PROPERTIES FIXTURES_REQUIRED run_log
                     FIXTURES_SETUP run_foreign LABELS "diagnostics")
lpe_run_cli_test(run_from_exr 0 "re:ok +the layers' pixels sum to the beauty"
    $<TARGET_FILE:lpe-comp> run ${COMPS}/from_exr.toml --exr run_foreign.exr -o run_exr_out)
lpe_run_cli_test(run_from_exr_missing_layer 2
    "re:has no layer 'gi'. its layers are: background, emission"
    $<TARGET_FILE:lpe-comp> run ${COMPS}/from_exr.toml --exr run_out/layers.exr -o run_never)
set_tests_properties(cli.run_from_exr cli.run_from_exr_missing_layer PROPERTIES
                     FIXTURES_REQUIRED "run_log;run_foreign;run_outputs")
# Other renderers' windows (oiiotool writes them): a moved display window, overscan and a crop
# survive run into layers.exr and comp.exr, previews show the display window; a truncated file
# is refused in one line.
add_test(NAME cli.run_exr_windows
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exr_windows.sh $<TARGET_FILE:lpe-comp>)
set_tests_properties(cli.run_exr_windows PROPERTIES LABELS "diagnostics")
# Bad comp files: the message names the line and column, nothing is written.
lpe_cli_test(run_bad_expression 2 run ${COMPS}/bad_expression.toml --log run.lpl -o run_never)
lpe_cli_test(run_unknown_key 2 run ${COMPS}/unknown_key.toml --log run.lpl -o run_never)
lpe_cli_test(run_bad_view 2 run ${COMPS}/bad_view.toml --log run.lpl -o run_never)
lpe_cli_test(run_no_input 2 run ${COMPS}/partial.toml -o run_never)
lpe_cli_test(run_missing_comp_file 2 run ${COMPS}/does_not_exist.toml)
set_tests_properties(cli.run_bad_expression cli.run_unknown_key cli.run_bad_view PROPERTIES
                     FIXTURES_REQUIRED run_log)
add_test(NAME cli.run_failure_leaves_outputs_intact
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_keeps_outputs.sh $<TARGET_FILE:lpe-comp>
                 ${BEAUTY_SPLIT} ${COMPS}/bad_expression.toml run.lpl)
set_tests_properties(cli.run_failure_leaves_outputs_intact PROPERTIES FIXTURES_REQUIRED run_log
                     LABELS "diagnostics")
# The same comp without a file: layers, grades and the remainder as flags.
lpe_run_cli_test(run_flags 0 "re:lighting +exact.*graded.*remainder +exact.*result: the comp adds back up"
    $<TARGET_FILE:lpe-comp> run --log run.lpl --aov lighting --preset gi --remainder
    "--grade=lighting={ exposure = 0.5 }" -o run_flags --no-pictures)
lpe_cli_test(run_flags_bad_grade 2 run --log run.lpl --aov lighting "--grade=lighting={ gian = 1 }")
lpe_cli_test(run_flags_grade_unknown_layer 2 run --log run.lpl --aov lighting "--grade=gi={ gain = 1 }")
lpe_cli_test(run_flags_and_file 2 run ${COMPS}/partial.toml --aov lighting)
set_tests_properties(cli.run_flags_bad_grade cli.run_flags_grade_unknown_layer PROPERTIES
                     FIXTURES_REQUIRED run_log)
lpe_run_cli_test(run_json 0 "re:\\[stdout\\].\\{\"comp\": \"\\(flags\\)\".*\"passed\": true, \"layers\": \\[\\{\"name\": \"lighting\".*\"checks\": \\[.*\"written\": \\["
    $<TARGET_FILE:lpe-comp> --json run --log run.lpl --aov lighting --preset gi --remainder
    -o run_json --no-pictures)
# The graded comp, recomputed by oiiotool from the ungraded layers: lighting at +0.5 stops.
add_test(NAME cli.run_flags_comp_matches_grades_oiiotool
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/comp_matches_grades.sh run_flags/layers.exr
                 run_flags/comp.exr 1e-5 lighting=1.41421356 gi=1 remainder=1)
set_tests_properties(cli.run_flags_comp_matches_grades_oiiotool PROPERTIES
                     FIXTURES_REQUIRED run_log DEPENDS cli.run_flags LABELS "diagnostics")
# Outputs that are not regular files (as root, -o /dev/null once replaced the device).
add_test(NAME cli.output_not_a_regular_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_not_a_file.sh $<TARGET_FILE:lpe-render>
                 $<TARGET_FILE:lpe-comp> ${FURNACE})
set_tests_properties(cli.output_not_a_regular_file PROPERTIES LABELS "diagnostics")
