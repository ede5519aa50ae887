cmake_minimum_required(VERSION 3.25)
project(vdrum VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "A virtual drummer: percussion recognition to MIDI, and a 3D drummer that plays MIDI")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(VdrumWarnings)

option(VDRUM_BUILD_PLUGINS "Build the recogniser: LV2 plugins and vdrum-transcribe" ON)
option(VDRUM_BUILD_VISUALIZER "Build the drummer visualizer" ON)
option(VDRUM_BUILD_TESTS "Build the test suite" ON)
option(VDRUM_BUILD_TOOLS "Build vdrum-bridge and the other MIDI tools" ON)
option(VDRUM_FUZZ "Build libFuzzer targets (needs clang)" OFF)

set(VDRUM_LV2_INSTALL_DIR "lib/lv2" CACHE STRING
    "Where cmake --install puts LV2 bundles (relative to the prefix, or absolute, e.g. ~/.lv2)")

# Every executable lands in build/bin, every LV2 bundle in build/lv2/NAME.lv2.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(VDRUM_LV2_BUILD_DIR ${CMAKE_BINARY_DIR}/lv2)

find_package(PkgConfig REQUIRED)

if(VDRUM_FUZZ)
  # Every library is instrumented, so coverage reaches into the code the fuzzers call.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(shared)
if(VDRUM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(VDRUM_BUILD_PLUGINS)
  add_subdirectory(plugins)
endif()
if(VDRUM_BUILD_VISUALIZER)
  add_subdirectory(visualizer)
endif()
if(VDRUM_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(VDRUM_BUILD_TESTS)
  include(CTest)
  enable_testing()
  add_subdirectory(tests)
endif()
