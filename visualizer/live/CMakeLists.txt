# vdrum::live: the live drummer (planning on a sliding window, JACK MIDI and OSC input, event log).
find_package(nlohmann_json REQUIRED)
add_library(vdrum_live STATIC
  src/live_planner.cpp
  src/event_log.cpp
  src/live_session.cpp
)
add_library(vdrum::live ALIAS vdrum_live)
target_include_directories(vdrum_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_live PUBLIC vdrum::core vdrum::animation vdrum::osc vdrum::jack
                      PRIVATE nlohmann_json::nlohmann_json)
vdrum_warnings(vdrum_live)
