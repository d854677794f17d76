# The scene file of cloudscene (grammars/scene.ebnf): valid files in several spellings,
# defaults, manifest paths, a table of malformed inputs with their exact messages, and the
# bundled examples/valley.scene.
cloud_add_unit_test(test_scene_file unit/test_scene_file.c cloudparse)
add_test(NAME parse.scene_file
    COMMAND test_scene_file ${PROJECT_SOURCE_DIR}/examples/valley.scene)
set_tests_properties(parse.scene_file PROPERTIES LABELS "parse;unit" TIMEOUT 60)
