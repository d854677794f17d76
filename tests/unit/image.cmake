# Images (label unit) and the cloudcompare command line (label cli). Included from tests/,
# so paths are relative to it.
add_executable(test_image unit/test_image.c)
# The test also writes EXR files of other pixel types and layouts with OpenEXRCore itself.
target_link_libraries(test_image PRIVATE cloudcore OpenEXR::OpenEXRCore)
cloud_target_defaults(test_image)
add_test(NAME unit.image COMMAND test_image)
set_tests_properties(unit.image PROPERTIES LABELS "unit" TIMEOUT 60)

# A helper that writes images of known patterns for the shell test.
add_executable(make_test_image unit/make_test_image.c)
target_link_libraries(make_test_image PRIVATE cloudcore)
cloud_target_defaults(make_test_image)

find_program(EXRMAKETILED exrmaketiled)
add_test(NAME cli.cloudcompare
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cloudcompare.sh $<TARGET_FILE:cloudcompare>
            $<TARGET_FILE:make_test_image> "${EXRMAKETILED}")
set_tests_properties(cli.cloudcompare PROPERTIES LABELS "cli" TIMEOUT 60)
