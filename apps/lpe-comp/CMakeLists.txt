add_executable(lpe-comp main.cpp)
target_link_libraries(lpe-comp PRIVATE lpe::lpe CLI11::CLI11 lpe_warnings)
