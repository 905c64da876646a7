# comp: evaluating AOVs from path logs and writing them as layers (grades, colour and checks to come).
add_library(lpe_comp src/layers_exr.cpp)
add_library(lpe::comp ALIAS lpe_comp)
target_include_directories(lpe_comp PUBLIC include PRIVATE src)
target_link_libraries(lpe_comp PUBLIC lpe::lpe PRIVATE lpe_warnings OpenImageIO::OpenImageIO)
