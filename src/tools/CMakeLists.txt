# cloudcompare: compares two images (EXR or PNG) — the judge of the golden-image tests
# and a tool for users. A thin front over image_compare in cloudcore.
add_executable(cloudcompare cloudcompare.c)
target_link_libraries(cloudcompare PRIVATE cloudcore)
cloud_target_defaults(cloudcompare)
install(TARGETS cloudcompare RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
