# Benchmarks: built with the project, run by hand (never as timed tests):
#   cmake --build build/release --target bench && (cd bench && ../build/release/bench/bench_generator)
add_executable(bench_generator EXCLUDE_FROM_ALL bench_generator.c)
target_link_libraries(bench_generator PRIVATE cloudgenlib)
cloud_target_defaults(bench_generator)
add_custom_target(bench
    COMMAND bench_generator ${CMAKE_CURRENT_SOURCE_DIR}/ten_ellipsoids.cloud
    DEPENDS bench_generator
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    USES_TERMINAL)
