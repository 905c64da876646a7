add_subdirectory(lpe-comp)
