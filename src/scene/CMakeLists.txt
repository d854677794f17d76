# cloudscenelib: the fly-through's state, motion and drawing, on a GL function table (it
# links no GL); cloudscene: a GLFW window or an OSMesa buffer opened at run time.
add_library(cloudscenelib STATIC gl_api.c terrain.c world.c inside.c scene.c flight.c)
target_include_directories(cloudscenelib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED) # the tone map's second thread (world.c)
target_link_libraries(cloudscenelib PUBLIC cloudparse cloudcore Threads::Threads)
cloud_target_defaults(cloudscenelib)

add_executable(cloudscene cloudscene.c context.c)
target_link_libraries(cloudscene PRIVATE cloudscenelib glfw ${CMAKE_DL_LIBS})
cloud_target_defaults(cloudscene)
install(TARGETS cloudscene RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
