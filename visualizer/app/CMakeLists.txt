# vdrum-visualizer: one executable, one file per subcommand (see commands.hpp).
find_package(CLI11 REQUIRED)
add_executable(vdrum-visualizer
  main.cpp
  export_command.cpp
  render_job.cpp render_command.cpp snapshot_command.cpp video_command.cpp play_command.cpp
  live_command.cpp
)
target_link_libraries(vdrum-visualizer PRIVATE vdrum::core vdrum::animation CLI11::CLI11)
target_link_libraries(vdrum-visualizer PRIVATE vdrum::render vdrum::media)
target_link_libraries(vdrum-visualizer PRIVATE vdrum::live)
vdrum_warnings(vdrum-visualizer)
install(TARGETS vdrum-visualizer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
