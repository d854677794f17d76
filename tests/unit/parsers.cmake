# The parsers' unit tests (labels: parse, unit): thesis files, extensions, and tables of
# malformed inputs with their exact messages and positions. Included from tests/.
foreach(name cloud_desc render_params)
    add_executable(test_${name} unit/test_${name}.c)
    target_link_libraries(test_${name} PRIVATE cloudparse)
    cloud_target_defaults(test_${name})
    add_test(NAME parse.${name} COMMAND test_${name})
    set_tests_properties(parse.${name} PROPERTIES LABELS "parse;unit" TIMEOUT 60)
endforeach()
