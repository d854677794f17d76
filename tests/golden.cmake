# Golden images of the bundled examples (label golden) and the command line of
# cloudrender (label cli). The goldens live in tests/golden/ (see its README.md).
set(golden_script ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_golden.sh)
set(golden_tools $<TARGET_FILE:cloudgen> $<TARGET_FILE:cloudrender> $<TARGET_FILE:cloudcompare>)

# One test per example that has both NAME.cloud and NAME.render.
file(GLOB golden_renders CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.render)
foreach(render ${golden_renders})
    get_filename_component(stem ${render} NAME_WE)
    if(EXISTS ${PROJECT_SOURCE_DIR}/examples/${stem}.cloud)
        add_test(NAME golden.${stem}
            COMMAND bash ${golden_script} ${golden_tools} ${PROJECT_SOURCE_DIR} ${stem}
            WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        # The issue-15 examples are 256x192x256-voxel grids rendered with method full: tens
        # of seconds here, minutes under the sanitizers.
        set_tests_properties(golden.${stem} PROPERTIES LABELS "golden" TIMEOUT 600)
    endif()
endforeach()

# Regenerate every golden (only when a picture is meant to change; say why in the commit).
add_custom_target(golden-update
    COMMAND bash ${golden_script} --update ${golden_tools} ${PROJECT_SOURCE_DIR}
    COMMENT "Rewriting the golden images in ${PROJECT_SOURCE_DIR}/tests/golden"
    VERBATIM USES_TERMINAL)
add_dependencies(golden-update cloudgen cloudrender cloudcompare)

# Command-line behaviour of cloudrender: exit codes, messages, no partial files.
add_test(NAME cli.cloudrender
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cloudrender.sh $<TARGET_FILE:cloudrender>
            $<TARGET_FILE:cloudgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.cloudrender PROPERTIES LABELS "cli" TIMEOUT 120)
