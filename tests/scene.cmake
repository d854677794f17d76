# cloudscene (SPEC §8): the fly-through's state without GL (unit), golden frames through
# OSMesa (golden), the headless command line with frame continuity and moving clouds
# (cli), and the real window under Xvfb (cli; skipped, exit 77, without Xvfb/xdotool).
# Every test carries the label `scene` and runs in the small world that
# scene/make_fixture.sh bakes (the CTest fixture scene_world), with Mesa's llvmpipe.
set(scene_world ${CMAKE_CURRENT_BINARY_DIR}/scene-world)
set(scene_env "GALLIUM_DRIVER=llvmpipe")

add_test(NAME scene.fixture
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/make_fixture.sh $<TARGET_FILE:cloudgen>
            $<TARGET_FILE:cloudrender> ${scene_world})
set_tests_properties(scene.fixture PROPERTIES LABELS "scene;unit;golden;cli"
    FIXTURES_SETUP scene_world ENVIRONMENT "${scene_env}" TIMEOUT 240)

# png_diff: 8-bit differences and centroids of frames (not cloudcompare's linear radiance)
add_executable(png_diff scene/png_diff.c)
target_link_libraries(png_diff PRIVATE cloudcore)
cloud_target_defaults(png_diff)

cloud_add_unit_test(test_scene scene/test_scene.c cloudscenelib)
add_test(NAME unit.scene COMMAND test_scene ${scene_world}/world.scene)
set_tests_properties(unit.scene PROPERTIES LABELS "scene;unit" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 60)

set(scene_golden_script ${CMAKE_CURRENT_SOURCE_DIR}/scene/run_scene_golden.sh)
add_test(NAME golden.scene
    COMMAND bash ${scene_golden_script} $<TARGET_FILE:cloudscene> $<TARGET_FILE:png_diff>
            ${scene_world} ${PROJECT_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(golden.scene PROPERTIES LABELS "scene;golden" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 60)

# Rewrite tests/scene/golden/*.png (only when a frame is meant to change; say why).
add_custom_target(scene-golden-update
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/make_fixture.sh $<TARGET_FILE:cloudgen>
            $<TARGET_FILE:cloudrender> ${scene_world}
    COMMAND ${CMAKE_COMMAND} -E env ${scene_env}
            bash ${scene_golden_script} --update $<TARGET_FILE:cloudscene> $<TARGET_FILE:png_diff>
            ${scene_world} ${PROJECT_SOURCE_DIR}
    COMMENT "Rewriting the golden frames in ${PROJECT_SOURCE_DIR}/tests/scene/golden"
    VERBATIM USES_TERMINAL)
add_dependencies(scene-golden-update cloudgen cloudrender cloudscene png_diff)

add_test(NAME cli.scene
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/scene_cli.sh $<TARGET_FILE:cloudscene>
            $<TARGET_FILE:png_diff> ${scene_world})
set_tests_properties(cli.scene PROPERTIES LABELS "scene;cli" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 120)

add_test(NAME cli.scene_window
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/window_test.sh $<TARGET_FILE:cloudscene>
            $<TARGET_FILE:png_diff> ${scene_world})
set(window_env "${scene_env}")
if(CLOUD_SANITIZE)
    # glfwTerminate unloads Mesa's GLX driver, and with it the names LeakSanitizer would
    # match tests/lsan.supp against: its few kilobytes held for the process's life show as
    # <unknown module>. Leaks of our own code are checked by every other test.
    list(APPEND window_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
set_tests_properties(cli.scene_window PROPERTIES LABELS "scene;cli" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${window_env}" SKIP_RETURN_CODE 77 TIMEOUT 150)

# The command line's cameras, paths and keys (flight.h), checked without a scene.
# A cloud's inside field (inside.h): the fog's arithmetic against closed forms.
cloud_add_unit_test(test_inside unit/test_inside.c cloudscenelib)
add_test(NAME unit.inside COMMAND test_inside)
set_tests_properties(unit.inside PROPERTIES LABELS "scene;unit")

cloud_add_unit_test(test_flight unit/test_flight.c cloudscenelib)
add_test(NAME unit.flight COMMAND test_flight)
set_tests_properties(unit.flight PROPERTIES LABELS "scene;unit")

# One world (SPEC §10): closed forms of its frames (the sky is the renderer's, flat ground
# under a uniform sky is A·S, a cloud over black is its picture's tone map).
add_executable(world_check scene/world_check.c)
target_link_libraries(world_check PRIVATE cloudscenelib cloudrenderlib cloudcore)
cloud_target_defaults(world_check)
add_test(NAME scene.world
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/world_test.sh $<TARGET_FILE:cloudscene>
            $<TARGET_FILE:world_check> ${scene_world})
set_tests_properties(scene.world PROPERTIES LABELS "scene;analytic" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 60)

add_test(NAME cli.scene_fly_into
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/fly_into.sh $<TARGET_FILE:cloudscene>
            $<TARGET_FILE:png_diff> $<TARGET_FILE:world_check> ${scene_world})
set_tests_properties(cli.scene_fly_into PROPERTIES LABELS "scene;cli" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 180)

add_test(NAME cli.scene_octahedral
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene/oct_continuity.sh $<TARGET_FILE:cloudscene>
            $<TARGET_FILE:png_diff> ${scene_world})
set_tests_properties(cli.scene_octahedral PROPERTIES LABELS "scene;cli" FIXTURES_REQUIRED scene_world
    ENVIRONMENT "${scene_env}" TIMEOUT 180)
