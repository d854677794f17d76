# cloudgenlib: noise, the cumulus shape model and the ellipsoid generator; cloudgen: its command-line front.
add_library(cloudgenlib STATIC noise.c cumulus.c generator.c)
target_include_directories(cloudgenlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cloudgenlib PUBLIC cloudparse cloudcore)
cloud_target_defaults(cloudgenlib)

add_executable(cloudgen cloudgen.c)
target_link_libraries(cloudgen PRIVATE cloudgenlib)
cloud_target_defaults(cloudgen)
install(TARGETS cloudgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
