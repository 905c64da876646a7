# Code the command-line programs share: diagnostics printing, AOV arguments and flags, JSON
# strings.
add_library(lpe_app_common STATIC report.cpp layer_flags.cpp)
target_include_directories(lpe_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lpe_app_common PUBLIC lpe::lpe CLI11::CLI11 PRIVATE lpe_warnings)
