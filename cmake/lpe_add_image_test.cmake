# lpe_add_image_test(CASE RES WxH SPP N COST SECONDS [RENDER_FLAGS FLAGS...]): one image regression
# test, image.CASE, that renders examples/CASE/CASE.gltf with N samples per pixel through
# tests/image/run_case.sh and Z-tests it against tests/image/CASE/ref/CASE.exr (rendered with
# another seed and 4 N samples); LPE_UPDATE_REFS=1 ctest -R image.CASE re-renders that reference.
# COST is the measured time in seconds, so that ctest starts the slow cases first.
function(lpe_add_image_test name)
    cmake_parse_arguments(ARG "" "RES;SPP;COST" "RENDER_FLAGS" ${ARGN})
    add_test(NAME image.${name}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/image/run_case.sh ${name} ${ARG_RENDER_FLAGS})
    set(environment
        LPE_RENDER=$<TARGET_FILE:lpe-render>
        LPE_COMPARE=$<TARGET_FILE:lpe_compare_renders>
        LPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        LPE_WORK_DIR=${PROJECT_BINARY_DIR}/tests/image/${name}
        LPE_FAILURE_DIR=${PROJECT_BINARY_DIR}/Testing/image/${name}
        LPE_RES=${ARG_RES}
        LPE_SPP=${ARG_SPP}
        LPE_ALPHA=0.01)
    # PROCESSORS matches run_case.sh's --threads 2; an update renders 4 times the samples.
    set_tests_properties(image.${name} PROPERTIES
        LABELS image
        PROCESSORS 2
        COST ${ARG_COST}
        TIMEOUT 60
        ENVIRONMENT "${environment}")
endfunction()
