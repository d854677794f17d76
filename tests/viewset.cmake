# View sets (cloudrender --views): the library against closed forms and hand-computed
# cameras, the manifest's parser and writer (unit), and the command line (cli).
cloud_add_unit_test(test_viewset unit/test_viewset.c cloudrenderlib)
add_test(NAME unit.viewset COMMAND test_viewset)
set_tests_properties(unit.viewset PROPERTIES LABELS "unit;analytic" TIMEOUT 120)

add_test(NAME cli.viewset
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/viewset.sh $<TARGET_FILE:cloudrender>
            $<TARGET_FILE:cloudgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.viewset PROPERTIES LABELS "cli" TIMEOUT 120)

# Hostile inputs, special files and signals (issue 12): every program, no GL needed.
add_test(NAME cli.hardening
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hardening.sh $<TARGET_FILE:cloudgen>
            $<TARGET_FILE:cloudrender> $<TARGET_FILE:cloudscene> $<TARGET_FILE:cloudcompare>
            ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.hardening PROPERTIES LABELS "cli" TIMEOUT 300)
