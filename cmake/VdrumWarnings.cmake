# vdrum_warnings(TARGET): the project's warning set, applied target by target so that
# third-party headers are not held to it.
function(vdrum_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>)
endfunction()
