# lpe-render: the renderer's command line.
add_executable(lpe-render main.cpp progress_bar.cpp render_report.cpp)
target_link_libraries(lpe-render PRIVATE lpe::render lpe_app_common CLI11::CLI11 lpe_warnings)
# Installed beside the image reader module (librender/CMakeLists.txt), which it finds relative to
# itself.
install(TARGETS lpe-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
