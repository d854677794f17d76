# Fuzz targets. With CLOUD_FUZZ (clang), each becomes a libFuzzer binary fuzz_<name>;
# in every build, replay_<name> runs the kept corpus fuzz/corpus/<name>/ under CTest.
set(fuzz_targets cloud_desc render_params density scene_file viewset_manifest
    image_png image_exr scene_load flight vdb)
set(fuzz_libs_cloud_desc cloudparse)
set(fuzz_libs_render_params cloudparse)
set(fuzz_libs_density cloudcore)
set(fuzz_libs_scene_file cloudparse)
set(fuzz_libs_viewset_manifest cloudparse)
# Past the parsers: the picture readers and a whole scene with its files (on disk, in a
# per-process temporary folder; fuzz_files.h). scene_load needs no GL context.
set(fuzz_libs_image_png cloudcore)
set(fuzz_libs_image_exr cloudcore)
set(fuzz_libs_scene_load cloudscenelib)
# Moving the viewer: --keys, --camera and --path as parsed, scene_update and the weights.
set(fuzz_libs_flight cloudscenelib)
# The density loader by content: text or OpenVDB (read in a child process, vdb.cpp).
set(fuzz_libs_vdb cloudcore)

foreach(name ${fuzz_targets})
    if(CLOUD_FUZZ)
        add_executable(fuzz_${name} fuzz_${name}.c)
        target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}})
        target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        cloud_target_defaults(fuzz_${name})
    endif()
    # The sanitizer build reads OpenVDB in-process (vdb.cpp), where the kept inputs that
    # crash OpenVDB itself would crash the replay: their containment is replayed elsewhere.
    if(BUILD_TESTING AND NOT (name STREQUAL "vdb" AND CLOUD_SANITIZE))
        add_executable(replay_${name} replay.c fuzz_${name}.c)
        target_link_libraries(replay_${name} PRIVATE ${fuzz_libs_${name}})
        cloud_target_defaults(replay_${name})
        add_test(NAME fuzz.replay.${name}
            COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
        set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS "fuzz")
    endif()
endforeach()
