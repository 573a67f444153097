# Project warning set, applied per target with rwp_set_warnings(<target>).
function(rwp_set_warnings target)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
        -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
        -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
    if(RWP_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
