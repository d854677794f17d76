# One place for the compiler flags every target of the project gets.
function(cloud_target_defaults target)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes
        -Wmissing-prototypes -Wvla -Wcast-qual -Wwrite-strings -Wformat=2
        # Compilers must agree on images: no fused multiply-add behind our back.
        -ffp-contract=off)
    if(CLOUD_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
    # mkstemp, fstat, fdopen, isatty: POSIX on top of strict C11.
    target_compile_definitions(${target} PRIVATE _POSIX_C_SOURCE=200809L)
    if(CLOUD_SANITIZE)
        target_compile_options(${target} PRIVATE
            -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
        target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    endif()
endfunction()
