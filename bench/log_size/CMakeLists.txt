# The path-log size study's C++ part: deep_exr_compare writes a log as a deep OpenEXR and
# compares size, speed and the deep-to-flat sum with the .lpl (run by bench/log_size/run.sh).

if(NOT LPE_BUILD_BENCH)
    return()
endif()

add_executable(deep_exr_compare deep_exr_compare.cpp)
target_link_libraries(deep_exr_compare PRIVATE lpe::lpe OpenImageIO::OpenImageIO TBB::tbb lpe_warnings)

# codec_study compares layouts and codecs for the log's pixel bands (docs/pathlog.md 3.12).
# libdeflate is optional: without it the study measures zlib and zstd only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE IMPORTED_TARGET libdeflate)
add_executable(codec_study codec_study.cpp)
target_link_libraries(codec_study PRIVATE lpe::lpe ZLIB::ZLIB zstd::libzstd_shared lpe_warnings)
if(LIBDEFLATE_FOUND)
    target_link_libraries(codec_study PRIVATE PkgConfig::LIBDEFLATE)
    target_compile_definitions(codec_study PRIVATE LPE_HAVE_LIBDEFLATE)
endif()

# precision_study measures what reduced-precision logs save and cost (docs/pathlog.md 6).
add_executable(precision_study precision_study.cpp)
target_link_libraries(precision_study PRIVATE lpe::lpe lpe::comp lpe_warnings)

# cap_study simulates coarser keys (a capped middle length, other K) on an exact log: entries,
# bytes and the expressions they would make ambiguous (docs/pathlog.md 6).
add_executable(cap_study cap_study.cpp)
target_link_libraries(cap_study PRIVATE lpe::lpe lpe_warnings)
