# cloudrenderlib: the renderer (never includes GL); cloudrender: its command-line front.
add_library(cloudrenderlib STATIC
    phase.c
    medium.c
    camera.c
    light.c
    physics.c
    sunlight.c
    pattern.c
    scatter.c
    nishita.c
    raycast.c
    render.c
    pathtrace.c
    viewset.c
    viewset_folder.c
    sky.c
    lighttrace.c
    sh.c
    full.c
    method.c)
target_include_directories(cloudrenderlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cloudrenderlib PUBLIC cloudparse cloudcore)
cloud_target_defaults(cloudrenderlib)

add_executable(cloudrender cloudrender.c)
target_link_libraries(cloudrender PRIVATE cloudrenderlib)
cloud_target_defaults(cloudrender)
install(TARGETS cloudrender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
