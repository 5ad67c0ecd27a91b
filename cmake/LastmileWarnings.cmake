# lastmile_set_warnings(target): the project's warning policy, applied to every target we own.
function(lastmile_set_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra)
    if(LASTMILE_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
