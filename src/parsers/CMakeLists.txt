# cloudparse: the shared lexer and the recursive-descent parsers of the two text formats.
add_library(cloudparse STATIC
    lexer.c
    cloud_desc.c
    render_params.c
    viewset_manifest.c
    scene_file.c)
target_include_directories(cloudparse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cloudparse PUBLIC cloudcore)
cloud_target_defaults(cloudparse)
