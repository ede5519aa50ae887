# The drummer: links vdrum::core and vdrum::animation, never the recogniser.
foreach(dir animation render media live app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
