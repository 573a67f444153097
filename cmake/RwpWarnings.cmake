# Project warning set, applied per target with rwp_set_warnings(<target>).
function(rwp_set_warnings target)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
        -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
        -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
    if(MINGW)
        # mingw-w64's GCC 12 reports a null dereference inside Eigen's own headers
        # (MathFunctions.h, after inlining at -O3) that the same GCC for Linux does not: the
        # check stays on for every host and firmware build, where it sees the same code.
        target_compile_options(${target} PRIVATE -Wno-null-dereference)
    endif()
    if(RWP_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
