# lpe-comp: the compositor's command line.
add_executable(lpe-comp
    main.cpp
    match_command.cpp
    check_command.cpp
    explain_command.cpp
    presets_command.cpp
    eval_command.cpp
    info_command.cpp
    merge_command.cpp
    run_command.cpp
    energy_notes.cpp
    progress_line.cpp
)
target_link_libraries(lpe-comp PRIVATE lpe::lpe lpe::comp lpe_app_common CLI11::CLI11 lpe_warnings)
install(TARGETS lpe-comp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
