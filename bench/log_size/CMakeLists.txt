# The path-log size study's C++ part: deep_exr_compare writes a log as a deep OpenEXR and
# compares size, speed and the deep-to-flat sum with the .lpl (run by bench/log_size/run.sh).

if(NOT LPE_BUILD_BENCH)
    return()
endif()

add_executable(deep_exr_compare deep_exr_compare.cpp)
target_link_libraries(deep_exr_compare PRIVATE lpe::lpe OpenImageIO::OpenImageIO lpe_warnings)
