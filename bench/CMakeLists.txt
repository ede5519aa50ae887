# The benchmark's offline LV2 host, a project of its own so that it builds apart from the
# main tree (bench/run_bench.py configures it into build/bench):
#   cmake -S bench -B build/bench && cmake --build build/bench
cmake_minimum_required(VERSION 3.25)
project(vdrum_bench LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(LILV REQUIRED IMPORTED_TARGET lilv-0)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

set(host_dir ${CMAKE_CURRENT_SOURCE_DIR}/../tests/plugin)
add_executable(vdrum-lv2-bench lv2_bench_host.cpp ${host_dir}/lv2_test_host.cpp ${host_dir}/alloc_counter.cpp)
target_include_directories(vdrum-lv2-bench PRIVATE ${host_dir})
target_link_libraries(vdrum-lv2-bench PRIVATE PkgConfig::LILV PkgConfig::SNDFILE ${CMAKE_DL_LIBS})
target_compile_options(vdrum-lv2-bench PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
