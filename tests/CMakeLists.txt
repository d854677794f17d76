# Tests by label: unit, parse, analytic, cli, fuzz (corpus replay), golden (later).

function(cloud_add_unit_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN})
    cloud_target_defaults(${name})
endfunction()

include(unit/parsers.cmake)
include(unit/image.cmake)
include(renderer.cmake)
include(golden.cmake OPTIONAL)
include(viewset.cmake OPTIONAL)
include(scene_file.cmake OPTIONAL)
include(scene.cmake OPTIONAL)

cloud_add_unit_test(test_grid unit/test_grid.c cloudcore)
add_test(NAME unit.grid COMMAND test_grid)
set_tests_properties(unit.grid PROPERTIES LABELS "unit")

cloud_add_unit_test(test_generator unit/test_generator.c cloudgenlib)
add_test(NAME analytic.generator COMMAND test_generator)
set_tests_properties(analytic.generator PROPERTIES LABELS "unit;analytic")

cloud_add_unit_test(test_noise unit/test_noise.c cloudgenlib)
add_test(NAME unit.noise COMMAND test_noise)
set_tests_properties(unit.noise PROPERTIES LABELS "unit")

# Command-line behaviour: exit codes, messages, no partial files.
add_test(NAME cli.cloudgen
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cloudgen.sh $<TARGET_FILE:cloudgen>
            ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.cloudgen PROPERTIES LABELS "cli")

# Every bundled example must generate.
file(GLOB example_clouds ${PROJECT_SOURCE_DIR}/examples/*.cloud)
foreach(example ${example_clouds})
    get_filename_component(stem ${example} NAME_WE)
    add_test(NAME cli.example.${stem}
        COMMAND cloudgen ${example} -o ${CMAKE_CURRENT_BINARY_DIR}/${stem}.txt)
    set_tests_properties(cli.example.${stem} PROPERTIES LABELS "cli")
endforeach()

# OpenVDB files (vdb.h): round trips, vdb_tool's sphere, refusals.
if(CLOUD_VDB)
    add_executable(make_vdb vdb/make_vdb.cpp)
    target_include_directories(make_vdb PRIVATE ${OPENVDB_INCLUDE_DIR} ${BOOST_INCLUDE_DIR})
    target_link_libraries(make_vdb PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
    cloud_add_unit_test(vdb_check vdb/vdb_check.c cloudcore)
    add_test(NAME cli.vdb
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vdb/vdb.sh $<TARGET_FILE:cloudgen>
                $<TARGET_FILE:cloudrender> $<TARGET_FILE:make_vdb> $<TARGET_FILE:vdb_check>
                ${PROJECT_SOURCE_DIR} $<IF:$<BOOL:${CLOUD_SANITIZE}>,in-process,child>)
    set_tests_properties(cli.vdb PROPERTIES LABELS "cli" TIMEOUT 300)
endif()

# The sky model both programs share (src/core/sky_model.h): its irradiance in closed form.
cloud_add_unit_test(test_sky_model unit/test_sky_model.c cloudcore)
add_test(NAME analytic.sky_model COMMAND test_sky_model)
set_tests_properties(analytic.sky_model PROPERTIES LABELS "unit;analytic")

# The timeouts above are hang guards sized for a plain build. Under AddressSanitizer and
# UBSan every test runs several times slower (analytic.full and cli.scene_fly_into passed
# their guards by minutes on 2 cores, beside the 240-wide congestus' golden), so a
# sanitizer build gives each test three times its guard: still a hang guard, never a timing.
if(CLOUD_SANITIZE)
    get_property(cloud_tests DIRECTORY PROPERTY TESTS)
    foreach(test IN LISTS cloud_tests)
        get_test_property(${test} TIMEOUT guard)
        if(guard)
            math(EXPR guard "${guard} * 3")
            set_tests_properties(${test} PROPERTIES TIMEOUT ${guard})
        endif()
    endforeach()
endif()
