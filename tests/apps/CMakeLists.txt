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
lpe_render_cli_test(bad_aov 2 ${FURNACE} -o ${SCRATCH} --aov "diffuse=C<RD L")
lpe_render_cli_test(unknown_preset 2 ${FURNACE} -o ${SCRATCH} --preset lightning)
lpe_render_cli_test(aov_matching_nothing 0 ${FURNACE} -o ${SCRATCH} --res 8x8 --spp 1 -q
                    "--aov=cube=C.'cube'.*")
add_test(NAME cli.render_failure_leaves_output_intact
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_intact.sh $<TARGET_FILE:lpe-render>
                 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/malformed.gltf)
set_tests_properties(cli.render_failure_leaves_output_intact PROPERTIES LABELS "diagnostics")
