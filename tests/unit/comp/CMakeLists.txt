# Unit tests of comp. One executable per source file; every case is named "comp.<Suite>.<Case>"
# so that `ctest -R comp` selects comp's tests (GoogleTest suite names are PascalCase).
function(lpe_add_comp_gtest name)
    lpe_add_gtest(${name} ${ARGN} PREFIX "comp.")
endfunction()

lpe_add_comp_gtest(colour_test SOURCES colour_test.cpp LIBS lpe::comp LABELS unit)
lpe_add_comp_gtest(pictures_test SOURCES pictures_test.cpp
    LIBS lpe::comp OpenImageIO::OpenImageIO LABELS unit)

# The shipped OCIO config must pass OpenColorIO's own validation (opencolorio-tools).
find_program(LPE_OCIOCHECK ociocheck)
if(LPE_OCIOCHECK)
    add_test(NAME comp.ociocheck_shipped_config
        COMMAND ${LPE_OCIOCHECK} --iconfig ${PROJECT_SOURCE_DIR}/comp/ocio/config.ocio)
    set_tests_properties(comp.ociocheck_shipped_config PROPERTIES LABELS unit)
endif()

# Grades, comp files, layers EXRs, sums and the remainder.
lpe_add_comp_gtest(grade_test SOURCES grade_test.cpp LIBS lpe::comp LABELS unit)
lpe_add_comp_gtest(comp_file_test SOURCES comp_file_test.cpp LIBS lpe::comp LABELS unit)
# Foreign files are written with OpenImageIO and with OpenEXR directly (parts, deep, primaries).
lpe_add_comp_gtest(layers_exr_test SOURCES layers_exr_test.cpp
    LIBS lpe::comp OpenImageIO::OpenImageIO OpenEXR::OpenEXR LABELS unit)
# Other renderers' EXRs, written with OpenEXR: windows, parts, uint channels, tiles, truncation.
lpe_add_comp_gtest(exr_inputs_test SOURCES exr_inputs_test.cpp
    LIBS lpe::comp OpenEXR::OpenEXR LABELS unit)
lpe_add_comp_gtest(energy_report_test SOURCES energy_report_test.cpp LIBS lpe::comp LABELS unit)
