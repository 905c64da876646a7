# Image regression tests: each example rendered small, Z-tested against tests/image/<case>/ref/.
include(lpe_add_image_test)

add_executable(lpe_compare_renders compare_renders.cpp)
target_link_libraries(lpe_compare_renders PRIVATE OpenImageIO::OpenImageIO CLI11::CLI11
                                                  lpe_warnings)

# Each reference must stay under 50 KB (run_case.sh checks): at 64 x 64 a noisy RGB layer costs
# about 20 KB (the beauty and its variance take 40), an AOV that is black in most pixels 1-3 KB.
lpe_add_image_test(cornell RES 64x64 SPP 32 COST 1
                   RENDER_FLAGS
                   "--aov=coat=C.'mcoat'.*"
                   "--aov=refraction=C<T[GS]>.+"
                   "--aov=emission=C[LOB]"
                   "--aov=coat_of_1_in_1=C<R[GS]'m1'>.'m1'+L")
lpe_add_image_test(mirror RES 96x96 SPP 32 COST 1
                   RENDER_FLAGS
                   "--aov=direct=C<L'key'>"
                   "--aov=in_mirror=C<RS'mirror'>L"
                   "--aov=through_pane=C<TS'pane'>L"
                   "--aov=caustics=C<RD'floor'>(<RS'mirror'>|<TS'pane'>)L")
lpe_add_image_test(closed_sphere RES 64x64 SPP 32 COST 1)
lpe_add_image_test(furnace RES 96x96 SPP 32 COST 1)
