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
    big_alloc.c
    image.c
    image_exr.c
    image_png.c
    image_compare.c
    sky_model.c)
target_include_directories(cloudcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cloudcore PUBLIC PkgConfig::CGLM ${MATH_LIBRARY})
# image.h exposes neither library's types: private (CMake still links them into
# whatever links the static cloudcore).
target_link_libraries(cloudcore PRIVATE OpenEXR::OpenEXRCore PNG::PNG)
if(OpenMP_C_FOUND)
    target_link_libraries(cloudcore PUBLIC OpenMP::OpenMP_C)
endif()
cloud_target_defaults(cloudcore)

# vdb.h: OpenVDB behind a C interface (vdb.cpp), or vdb_none.c where the build has none.
if(CLOUD_VDB)
    add_library(cloudvdb STATIC vdb.cpp)
    target_include_directories(cloudvdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
        ${OPENVDB_INCLUDE_DIR} ${BOOST_INCLUDE_DIR})
    target_link_libraries(cloudvdb PUBLIC ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
    # vdb.cpp calls diagnostics and the grid of cloudcore, which calls it back: a cycle of
    # two static libraries, which CMake links by repeating them.
    target_link_libraries(cloudvdb PRIVATE cloudcore)
    target_compile_options(cloudvdb PRIVATE -Wall -Wextra -ffp-contract=off)
    if(CLOUD_WERROR)
        target_compile_options(cloudvdb PRIVATE -Werror)
    endif()
    if(CLOUD_SANITIZE)
        target_compile_options(cloudvdb PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
            -fno-omit-frame-pointer)
        target_compile_definitions(cloudvdb PRIVATE CLOUD_VDB_IN_PROCESS) # see vdb.cpp
    endif()
    target_link_libraries(cloudcore PUBLIC cloudvdb)
else()
    target_sources(cloudcore PRIVATE vdb_none.c)
endif()
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
target_include_directories(cloudcore PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
