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
  vdrum_tests_require(test_bridge jackd ENVIRONMENT JACK_DEFAULT_SERVER=${VDRUM_TEST_JACK_SERVER} JACK_NO_START_SERVER=1)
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
endif()
