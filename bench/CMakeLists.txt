# Benchmarks: built with the project, run by hand (never as timed tests):
#   cmake --preset release && cmake --build --preset release --target bench
add_executable(bench_generator EXCLUDE_FROM_ALL bench_generator.c)
target_link_libraries(bench_generator PRIVATE cloudgenlib)
cloud_target_defaults(bench_generator)
add_executable(bench_render EXCLUDE_FROM_ALL bench_render.c)
target_link_libraries(bench_render PRIVATE cloudrenderlib cloudgenlib)
cloud_target_defaults(bench_render)
add_custom_target(bench
    COMMAND bench_generator ${CMAKE_CURRENT_SOURCE_DIR}/ten_ellipsoids.cloud
    COMMAND bench_render ${CMAKE_CURRENT_SOURCE_DIR}/ten_ellipsoids.cloud
    DEPENDS bench_generator bench_render silhouette_dimension
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    USES_TERMINAL)
# Issue 15: a cloud's base against its top (bench/base_top.sh).
add_executable(base_top EXCLUDE_FROM_ALL base_top.c)
target_link_libraries(base_top PRIVATE cloudcore)
cloud_target_defaults(base_top)
# Issue 15: the silhouette edge's box-counting dimension (bench/silhouette_dimension.sh).
add_executable(silhouette_dimension EXCLUDE_FROM_ALL silhouette_dimension.c)
target_link_libraries(silhouette_dimension PRIVATE cloudcore)
cloud_target_defaults(silhouette_dimension)
# The README's pictures side by side (bench/readme_pictures.sh).
add_executable(montage EXCLUDE_FROM_ALL montage.c)
target_link_libraries(montage PRIVATE cloudcore)
cloud_target_defaults(montage)
