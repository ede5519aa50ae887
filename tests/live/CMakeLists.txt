find_program(OSCSEND oscsend REQUIRED)  # liblo-tools: a real OSC sender that is not ours

vdrum_add_test(test_osc
  SOURCES test_osc_decode.cpp test_osc_receiver.cpp test_osc_flood.cpp
  LIBS vdrum::osc
  DEFINITIONS OSCSEND="${OSCSEND}")

vdrum_add_test(test_jack_midi SOURCES test_jack_midi.cpp LIBS vdrum::jack)
vdrum_tests_require(test_jack_midi jackd ENVIRONMENT JACK_DEFAULT_SERVER=${VDRUM_TEST_JACK_SERVER} JACK_NO_START_SERVER=1)

if(TARGET vdrum-bridge)
  vdrum_add_test(test_bridge SOURCES test_bridge.cpp LIBS vdrum::jack vdrum::osc
    DEFINITIONS VDRUM_BRIDGE="$<TARGET_FILE:vdrum-bridge>")
  vdrum_tests_require(test_bridge jackd SERIAL ENVIRONMENT JACK_DEFAULT_SERVER=${VDRUM_TEST_JACK_SERVER} JACK_NO_START_SERVER=1)
endif()

# The live drummer (vdrum-visualizer live): its planner, and the running program over OSC and JACK.
if(TARGET vdrum::live)
  vdrum_add_test(test_live_planner SOURCES test_live_planner.cpp LIBS vdrum::live)
endif()
if(TARGET vdrum::live AND TARGET vdrum-visualizer)
  find_package(nlohmann_json REQUIRED)
  vdrum_add_test(test_live_osc SOURCES test_live_osc.cpp
    LIBS vdrum::osc nlohmann_json::nlohmann_json
    DEFINITIONS OSCSEND="${OSCSEND}" VDRUM_VISUALIZER="$<TARGET_FILE:vdrum-visualizer>"
                VDRUM_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_live_osc vdrum-visualizer)
  find_program(XVFB_RUN_EXE xvfb-run)
  if(XVFB_RUN_EXE)
    target_compile_definitions(test_live_osc PRIVATE XVFB_RUN="${XVFB_RUN_EXE}")
  endif()
endif()

# End to end through JACK: fluidsynth audio -> jalv hosting percussion-detect.lv2 -> vdrum-visualizer live.
find_program(JALV_EXE jalv)
find_program(FLUIDSYNTH_EXE fluidsynth)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE IMPORTED_TARGET sndfile)
pkg_check_modules(JACK IMPORTED_TARGET jack)
if(TARGET vdrum::live AND TARGET vdrum-visualizer AND TARGET percussion_detect AND JALV_EXE AND FLUIDSYNTH_EXE
   AND SNDFILE_FOUND AND JACK_FOUND)
  add_executable(jack_file_player jack_file_player.cpp)
  target_link_libraries(jack_file_player PRIVATE PkgConfig::SNDFILE PkgConfig::JACK)
  set_target_properties(jack_file_player PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bin)
  vdrum_warnings(jack_file_player)
  vdrum_add_test(test_live_e2e SOURCES test_live_e2e.cpp
    LIBS vdrum::core vdrum::jack nlohmann_json::nlohmann_json
    DEFINITIONS VDRUM_VISUALIZER="$<TARGET_FILE:vdrum-visualizer>" JALV="${JALV_EXE}" FLUIDSYNTH="${FLUIDSYNTH_EXE}"
                JACK_FILE_PLAYER="$<TARGET_FILE:jack_file_player>" VDRUM_LV2_DIR="${VDRUM_LV2_BUILD_DIR}"
                VDRUM_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_live_e2e vdrum-visualizer percussion_detect jack_file_player)
  vdrum_tests_require(test_live_e2e jackd SERIAL ENVIRONMENT JACK_DEFAULT_SERVER=${VDRUM_TEST_JACK_SERVER} JACK_NO_START_SERVER=1)
endif()

# Live planning cost: a benchmark target, not a test (run build/bin/live_plan_bench).
if(TARGET vdrum::live)
  add_executable(live_plan_bench ${PROJECT_SOURCE_DIR}/bench/live_plan_bench.cpp)
  target_link_libraries(live_plan_bench PRIVATE vdrum::live)
  set_target_properties(live_plan_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  vdrum_warnings(live_plan_bench)
endif()
