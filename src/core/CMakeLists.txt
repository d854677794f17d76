# cloudcore: what several programs share — diagnostics, whole-file text, atomic output,
# the voxel grid and its density files, RGBA images and their EXR/PNG files, vector math
# on cglm.
add_library(cloudcore STATIC
    diag.c
    text_file.c
    atomic_file.c
    cleanup.c
    input_file.c
    grid.c
    image.c)
target_include_directories(cloudcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cloudcore PUBLIC PkgConfig::CGLM ${MATH_LIBRARY})
# image.h exposes neither library's types: private (CMake still links them into
# whatever links the static cloudcore).
target_link_libraries(cloudcore PRIVATE OpenEXR::OpenEXRCore PNG::PNG)
if(OpenMP_C_FOUND)
    target_link_libraries(cloudcore PUBLIC OpenMP::OpenMP_C)
endif()
cloud_target_defaults(cloudcore)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
target_include_directories(cloudcore PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
