add_subdirectory(common)
add_subdirectory(lpe-comp)
add_subdirectory(lpe-render)
