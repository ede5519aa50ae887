# cmake -DCMD="prog;args..." -P expect_error.cmake: passes if the command exits with 1 or 2 (not a
# crash) and its stderr ends with exactly one line "vdrum-visualizer: error: ..." (warnings may come first).
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${err}" err)
if(NOT (rc STREQUAL "1" OR rc STREQUAL "2"))
  message(FATAL_ERROR "exit status ${rc} (want 1 or 2); stderr: ${err}")
endif()
string(REGEX MATCHALL "vdrum-visualizer: error:" errors "${err}")
list(LENGTH errors n)
if(NOT n EQUAL 1 OR NOT err MATCHES "(^|\n)vdrum-visualizer: error: [^\n]+$")
  message(FATAL_ERROR "want one error line, last, got: ${err}")
endif()
message(STATUS "ok: ${err}")
