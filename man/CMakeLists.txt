# Man pages, generated from each program's --help and --version by help2man, so they
# cannot drift from what the program says.
if(NOT CLOUD_MAN_PAGES)
    return()
endif()
find_program(HELP2MAN help2man)
if(NOT HELP2MAN)
    message(WARNING "help2man not found: man pages will not be built (apt-get install help2man)")
    return()
endif()

function(cloud_add_man_page program description)
    set(page ${CMAKE_CURRENT_BINARY_DIR}/${program}.1)
    add_custom_command(OUTPUT ${page}
        COMMAND ${HELP2MAN} --no-info --section=1 --name=${description}
                --output=${page} $<TARGET_FILE:${program}>
        DEPENDS ${program}
        COMMENT "Generating the man page of ${program}"
        VERBATIM)
    add_custom_target(man-${program} ALL DEPENDS ${page})
    install(FILES ${page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()

cloud_add_man_page(cloudgen "generate a voxel density grid from ellipsoids and noise")
cloud_add_man_page(cloudcompare "compare two images: RMSE, relative RMSE, max difference, PSNR")
cloud_add_man_page(cloudrender "render a cloud density grid: Nishita-style multiple scattering, or path tracing")
cloud_add_man_page(cloudscene "fly over a terrain under billboard clouds, in a window or headless")
