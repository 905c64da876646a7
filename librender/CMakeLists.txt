# librender: glTF scenes, Embree, materials, lights and the path tracer.
add_library(lpe_render
    src/bsdf.cpp
    src/events.cpp
    src/exr_output.cpp
    src/gltf_accessors.cpp
    src/gltf_cameras_lights.cpp
    src/gltf_context.cpp
    src/gltf_environment.cpp
    src/gltf_extensions.cpp
    src/gltf_labels.cpp
    src/gltf_loader.cpp
    src/gltf_materials.cpp
    src/gltf_meshes.cpp
    src/gltf_nodes.cpp
    src/gltf_textures.cpp
    src/image_reader.cpp
    src/integrator.cpp
    src/lights.cpp
    src/math.cpp
    src/method_limits.cpp
    src/microfacet.cpp
    src/ray_tracer.cpp
    src/renderer.cpp
    src/sampler.cpp
    src/sampling.cpp
    src/shading_triangles.cpp
    src/texture.cpp
    src/variance_report.cpp
)
add_library(lpe::render ALIAS lpe_render)
target_include_directories(lpe_render PUBLIC include PRIVATE src)
target_link_libraries(lpe_render
    PUBLIC lpe::lpe
    PRIVATE lpe_warnings embree TBB::tbb TinyGLTF::TinyGLTF lpe::exr ${CMAKE_DL_LIBS})
# The renderer never reads errno: without it, std::sqrt is one instruction instead of a test and
# a library call for negative arguments. Results are the same bits either way.
target_compile_options(lpe_render PRIVATE -fno-math-errno)

# The image reader: OpenImageIO in a module that librender opens with dlopen on the first image
# file. Linked into the programs, OpenImageIO's 250 libraries cost every process a quarter second
# before main(); most renders read no image file (docs/performance.md).
add_library(lpe_image_reader MODULE image_reader/oiio_image_reader.cpp)
set_target_properties(lpe_image_reader PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_include_directories(lpe_image_reader PRIVATE src)
target_link_libraries(lpe_image_reader PRIVATE lpe_warnings OpenImageIO::OpenImageIO)
# Whatever links librender gets the module built too, so that it can read images.
add_dependencies(lpe_render lpe_image_reader)

# Where librender looks for the module: next to the executable, then in the installed library
# directory relative to the installed executables, then where this build puts it (for the tests
# and benchmarks, which run from the build tree).
set(LPE_IMAGE_READER_DESTINATION ${CMAKE_INSTALL_LIBDIR}/lpe)
file(RELATIVE_PATH LPE_IMAGE_READER_FROM_BIN ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${LPE_IMAGE_READER_DESTINATION})
set_property(SOURCE src/image_reader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    LPE_IMAGE_READER_NAME="$<TARGET_FILE_NAME:lpe_image_reader>"
    LPE_IMAGE_READER_INSTALL_DIR="${LPE_IMAGE_READER_FROM_BIN}"
    LPE_IMAGE_READER_BUILD_PATH="$<TARGET_FILE:lpe_image_reader>")
install(TARGETS lpe_image_reader LIBRARY DESTINATION ${LPE_IMAGE_READER_DESTINATION})
