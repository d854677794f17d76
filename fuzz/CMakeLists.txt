# Fuzz targets. With CLOUD_FUZZ (clang), each becomes a libFuzzer binary fuzz_<name>;
# in every build, replay_<name> runs the kept corpus fuzz/corpus/<name>/ under CTest.
set(fuzz_targets cloud_desc render_params density)
set(fuzz_libs_cloud_desc cloudparse)
set(fuzz_libs_render_params cloudparse)
set(fuzz_libs_density cloudcore)

foreach(name ${fuzz_targets})
    if(CLOUD_FUZZ)
        add_executable(fuzz_${name} fuzz_${name}.c)
        target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}})
        target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        cloud_target_defaults(fuzz_${name})
    endif()
    if(BUILD_TESTING)
        add_executable(replay_${name} replay.c fuzz_${name}.c)
        target_link_libraries(replay_${name} PRIVATE ${fuzz_libs_${name}})
        cloud_target_defaults(replay_${name})
        add_test(NAME fuzz.replay.${name}
            COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
        set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS "fuzz")
    endif()
endforeach()
