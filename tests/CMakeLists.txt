find_package(Catch2 REQUIRED)
include(Catch)

# One static copy of Catch2's main for every test executable.
add_library(vdrum_test_main STATIC test_main.cpp)
target_link_libraries(vdrum_test_main PUBLIC Catch2::Catch2)

# vdrum_add_test(NAME SOURCES... [LIBS libs...]): a Catch2 executable whose test cases
# are each registered with CTest.
function(vdrum_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;DEFINITIONS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE vdrum_test_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE ${T_DEFINITIONS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bin)
  vdrum_warnings(${name})
  if(T_LABELS)
    catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS "${T_LABELS}")
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}.")
  endif()
endfunction()

foreach(dir core dsp plugin animation visualizer live)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
