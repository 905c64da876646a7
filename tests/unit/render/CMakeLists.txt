# Unit tests of librender. One executable per source file.
find_package(nlohmann_json CONFIG REQUIRED)

# The loader tests write glTF documents with nlohmann::json and images with OpenImageIO.
set(LPE_GLTF_TEST_LIBS lpe::render OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
lpe_add_gtest(gltf_loader_test SOURCES gltf_loader_test.cpp LIBS ${LPE_GLTF_TEST_LIBS} LABELS unit)
lpe_add_gtest(gltf_materials_test SOURCES gltf_materials_test.cpp
    LIBS ${LPE_GLTF_TEST_LIBS} LABELS unit)
lpe_add_gtest(gltf_scene_test SOURCES gltf_scene_test.cpp LIBS ${LPE_GLTF_TEST_LIBS} LABELS unit)
lpe_add_gtest(texture_test SOURCES texture_test.cpp LIBS lpe::render LABELS unit)
# The EXR writer, read back with OpenImageIO as other readers would.
lpe_add_gtest(exr_output_test SOURCES exr_output_test.cpp LIBS lpe::render OpenImageIO::OpenImageIO
    LABELS unit)

# The path tracer: analytic answers (statistical), light path events, determinism.
lpe_add_gtest(integrator_test SOURCES integrator_test.cpp LIBS lpe::render LABELS stats)
lpe_add_gtest(events_test SOURCES events_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(determinism_test SOURCES determinism_test.cpp LIBS lpe::render LABELS unit)
# Russian roulette's start: the same expected image at every start (statistical), what it
# changes in the path log (exact), how the log records it.
lpe_add_gtest(roulette_start_test SOURCES roulette_start_test.cpp LIBS lpe::render LABELS stats)
lpe_add_gtest(path_log_test SOURCES path_log_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(path_log_file_test SOURCES path_log_file_test.cpp LIBS lpe::render LABELS unit)
# The precision test re-encodes a log's header itself (zstd, and zlib's CRC-32).
find_package(ZLIB REQUIRED)
lpe_add_gtest(path_log_precision_test SOURCES path_log_precision_test.cpp
    LIBS lpe::render zstd::libzstd_shared ZLIB::ZLIB LABELS unit)
lpe_add_gtest(path_log_eval_test SOURCES path_log_eval_test.cpp LIBS lpe::render TBB::tbb
    LABELS unit)
lpe_add_gtest(math_test SOURCES math_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(sampler_test SOURCES sampler_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(sampling_test SOURCES sampling_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(bsdf_constants_test SOURCES bsdf_constants_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(method_limits_render_test SOURCES method_limits_test.cpp LIBS lpe::render LABELS unit)
lpe_add_gtest(variance_report_test SOURCES variance_report_test.cpp LIBS lpe::render LABELS unit)

# Stability sweeps: roughness, index of refraction, grazing angles, light sizes and brightness;
# no NaN or infinity in any output, no energy gained (statistical bounds).
lpe_add_gtest(stability_test SOURCES stability_test.cpp LIBS lpe::render OpenImageIO::OpenImageIO
    LABELS stats)
