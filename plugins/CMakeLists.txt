# The recogniser: DSP engine, LV2 bundles and the offline tool. Links vdrum::core only.
foreach(dir dsp percussion-detect.lv2 drum-to-midi.lv2 transcribe)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
