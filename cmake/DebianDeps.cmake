# Finds the renderer's and compositor's dependencies from Debian 12's packages, working around
# two packaging bugs (see ../shared/DEPENDENCIES.md, section 2).

# OpenImageIO's target lists /usr/include/opencv4, absent without libopencv-dev: keep only the
# include directories that exist.
find_package(OpenImageIO 2.4 CONFIG REQUIRED)
foreach(target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
    if(dirs)
        set(existing "")
        foreach(dir IN LISTS dirs)
            if(EXISTS "${dir}")
                list(APPEND existing "${dir}")
            endif()
        endforeach()
        set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${existing}")
    endif()
endforeach()

# OpenColorIO's CMake config is installed where find_package cannot find it and computes a wrong
# prefix; its pkg-config file is right.
find_package(OpenColorIO 2.1 CONFIG QUIET)
if(NOT OpenColorIO_FOUND)
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET GLOBAL OpenColorIO>=2.1)
    add_library(OpenColorIO::OpenColorIO ALIAS PkgConfig::OCIO)
endif()

find_package(OpenEXR CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(Threads REQUIRED)

# toml++ (comp files): Debian ships it as a shared library; its config sets the defines.
find_package(tomlplusplus 3 CONFIG REQUIRED)

# zstd compresses the path log's sections (format v2); Debian's libzstd-dev ships a CMake config.
find_package(zstd CONFIG REQUIRED)

# The comp's pictures: PNGs through libpng and the contact sheet's labels through FreeType
# (CMake's own find modules; Debian's libpng-dev and libfreetype-dev).
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
