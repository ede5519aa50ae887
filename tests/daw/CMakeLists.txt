# Ardour 7, a real DAW, headless: our plugins inserted on a track of a session.
find_program(ARDOUR_LUA ardour7-lua)
if(NOT ARDOUR_LUA OR NOT TARGET percussion_detect)
  return()
endif()
add_test(NAME daw.ardour_inserts_percussion_detect
  COMMAND sh -c "rm -rf \"$1\" && exec \"$0\" \"$2\" \"$1\" \"$3\" 512 12161 12288"
          ${ARDOUR_LUA} ${CMAKE_CURRENT_BINARY_DIR}/ardour-session ${CMAKE_CURRENT_SOURCE_DIR}/ardour_insert.lua
          https://github.com/vdrum/vdrum/lv2/percussion-detect)
set_tests_properties(daw.ardour_inserts_percussion_detect PROPERTIES
  ENVIRONMENT "LV2_PATH=${VDRUM_LV2_BUILD_DIR}" PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:"
  LABELS daw TIMEOUT 120)
