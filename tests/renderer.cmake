# Renderer tests: physics against closed forms (analytic), the command line (cli), and
# golden images of the bundled examples (golden).
cloud_add_unit_test(test_render unit/test_render.c cloudrenderlib)
add_test(NAME analytic.render COMMAND test_render)
set_tests_properties(analytic.render PROPERTIES LABELS "unit;analytic" TIMEOUT 300)

cloud_add_unit_test(test_phase unit/test_phase.c cloudrenderlib)
add_test(NAME analytic.phase COMMAND test_phase ${PROJECT_SOURCE_DIR}/tests/data/thesis_phase_legendre_moments.txt)
set_tests_properties(analytic.phase PROPERTIES LABELS "unit;analytic")

cloud_add_unit_test(test_pattern unit/test_pattern.c cloudrenderlib)
add_test(NAME analytic.pattern COMMAND test_pattern)
set_tests_properties(analytic.pattern PROPERTIES LABELS "unit;analytic")

cloud_add_unit_test(test_pathtrace unit/test_pathtrace.c cloudrenderlib)
add_test(NAME fixture.cumulus
    COMMAND cloudgen ${PROJECT_SOURCE_DIR}/examples/cumulus.cloud -o ${CMAKE_CURRENT_BINARY_DIR}/cumulus_fixture.txt)
set_tests_properties(fixture.cumulus PROPERTIES FIXTURES_SETUP cumulus LABELS "analytic")
add_test(NAME analytic.pathtrace COMMAND test_pathtrace ${CMAKE_CURRENT_BINARY_DIR}/cumulus_fixture.txt)
set_tests_properties(analytic.pathtrace PROPERTIES LABELS "unit;analytic" TIMEOUT 900
    FIXTURES_REQUIRED cumulus)

cloud_add_unit_test(test_sky unit/test_sky.c cloudrenderlib)
add_test(NAME analytic.sky COMMAND test_sky)
set_tests_properties(analytic.sky PROPERTIES LABELS "unit;analytic")

cloud_add_unit_test(test_full unit/test_full.c cloudrenderlib)
add_test(NAME analytic.full COMMAND test_full)
set_tests_properties(analytic.full PROPERTIES LABELS "unit;analytic" TIMEOUT 600)
add_test(NAME analytic.full_harmonics COMMAND test_full harmonics)
set_tests_properties(analytic.full_harmonics PROPERTIES LABELS "unit;analytic" TIMEOUT 900)
