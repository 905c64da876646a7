# libexr: the EXR writer lpe-render and lpe-comp share, and lpe-comp's reader, on OpenEXR's
# API (no OpenImageIO, whose 260 libraries would cost each process a quarter second to load).
add_library(lpe_exr STATIC src/exr_writer.cpp src/exr_reader.cpp)
add_library(lpe::exr ALIAS lpe_exr)
target_include_directories(lpe_exr PUBLIC include)
target_link_libraries(lpe_exr PUBLIC lpe::lpe PRIVATE lpe_warnings OpenEXR::OpenEXR)
