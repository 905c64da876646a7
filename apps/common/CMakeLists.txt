# Code the command-line programs share: diagnostics printing, AOV arguments, JSON strings.
add_library(lpe_app_common STATIC report.cpp)
target_include_directories(lpe_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lpe_app_common PUBLIC lpe::lpe PRIVATE lpe_warnings)
