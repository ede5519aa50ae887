# Runs lv2_validate (sord_validate against the installed LV2 specs) on every Turtle file of
# the built bundle; fails on a non-zero exit or on any error or warning it prints.
file(GLOB ttl ${BUNDLE}/*.ttl)
if(NOT ttl)
  message(FATAL_ERROR "no .ttl in ${BUNDLE}")
endif()
execute_process(COMMAND ${VALIDATE} ${ttl} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc OR "${out}${err}" MATCHES "[Ee]rror:|[Ww]arning:" OR NOT "${out}${err}" MATCHES "Found 0 errors")
  message(FATAL_ERROR "lv2_validate rejects the bundle (exit ${rc})")
endif()
