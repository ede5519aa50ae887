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

# vdrum_tests_require(TARGET FIXTURE [SERIAL] [ENVIRONMENT VAR=VALUE...]): every test case
# that catch_discover_tests finds in TARGET needs FIXTURE (a CTest fixture, e.g. a server);
# SERIAL runs each alone (timing checks that another test's load would break).
function(vdrum_tests_require target fixture)
  cmake_parse_arguments(R "SERIAL" "" "ENVIRONMENT" ${ARGN})
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_requires_${fixture}.cmake)
  set(props "FIXTURES_REQUIRED ${fixture}")
  if(R_SERIAL)
    string(APPEND props " RUN_SERIAL TRUE")
  endif()
  if(R_ENVIRONMENT)
    string(APPEND props " ENVIRONMENT \"${R_ENVIRONMENT}\"")
  endif()
  file(WRITE ${file} "foreach(t IN LISTS ${target}_TESTS)\n  set_tests_properties(\${t} PROPERTIES ${props})\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

# A JACK server with the dummy driver, for the tests of the live path.
# Named after the build directory, so two checkouts testing at once do not share a server.
string(MD5 _build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${_build_hash}" 0 8 _build_hash)
set(VDRUM_TEST_JACK_SERVER vdrum-ctest-${_build_hash})
add_test(NAME jackd_start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/jackd_fixture.sh start ${VDRUM_TEST_JACK_SERVER} ${CMAKE_BINARY_DIR}/jackd)
add_test(NAME jackd_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/jackd_fixture.sh stop ${VDRUM_TEST_JACK_SERVER} ${CMAKE_BINARY_DIR}/jackd)
set_tests_properties(jackd_start PROPERTIES FIXTURES_SETUP jackd)
set_tests_properties(jackd_stop PROPERTIES FIXTURES_CLEANUP jackd)

foreach(dir core dsp plugin daw animation visualizer live)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
