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
    PRIVATE lpe_warnings embree TBB::tbb TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO
            OpenEXR::OpenEXR)
# The renderer never reads errno: without it, std::sqrt is one instruction instead of a test and
# a library call for negative arguments. Results are the same bits either way.
target_compile_options(lpe_render PRIVATE -fno-math-errno)
