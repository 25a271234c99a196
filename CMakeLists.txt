cmake_minimum_required(VERSION 3.25)
project(protoplan VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Headless plugin-based virtual prototyping workbench")

# The SDK version is defined here and nowhere else: version.h, the plugin IID, the
# metadata generated for every plugin and the installed CMake package all derive from it.
set(PROTOPLAN_SDK_VERSION_MAJOR 3)
set(PROTOPLAN_SDK_VERSION_MINOR 1)

option(PROTOPLAN_BUILD_TESTS "Build the test suite" ON)
option(PROTOPLAN_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The `asan` preset: AddressSanitizer and UndefinedBehaviorSanitizer on everything, fatal at the
# first report; with PROTOPLAN_FUZZ also libFuzzer's coverage and the fuzz targets
# (tests/fuzz/). Needs clang (Debian's clang and libclang-rt-14-dev).
option(PROTOPLAN_SANITIZE "Build with -fsanitize=address,undefined -fno-sanitize-recover=all" OFF)
option(PROTOPLAN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, with PROTOPLAN_SANITIZE)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No -march=native: FCL's Eigen types cross into Debian's libfcl (TOOLCHAIN.md, trap 5).
add_compile_options(-Wall -Wextra)

if(PROTOPLAN_SANITIZE)
  set(_san "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
  if(PROTOPLAN_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "PROTOPLAN_FUZZ needs clang (cmake --preset asan sets it)")
    endif()
    string(APPEND _san " -fsanitize=fuzzer-no-link")
  endif()
  string(APPEND CMAKE_CXX_FLAGS " ${_san}")
  string(APPEND CMAKE_C_FLAGS " ${_san}")
  foreach(kind EXE SHARED MODULE)
    string(APPEND CMAKE_${kind}_LINKER_FLAGS " -fsanitize=address,undefined")
  endforeach()
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins live in lib/protoplan/plugins relative to bin/, in the build tree and when installed.
set(PROTOPLAN_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/protoplan/plugins)
set(PROTOPLAN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/protoplan/plugins)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(Qt6 6.2 REQUIRED COMPONENTS Core)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(PkgConfig REQUIRED)
# Name the OpenCV components: plain ${OpenCV_LIBS} drags in highgui, Qt5 and libOpenGL.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
if(PROTOPLAN_BUILD_TESTS)
  find_package(GTest 1.10 REQUIRED)
endif()
if(PROTOPLAN_BUILD_BENCHMARKS)
  find_package(benchmark 1.6 REQUIRED)
endif()

find_package(Git QUIET)
set(PROTOPLAN_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE _rev_rc)
  if(_rev_rc EQUAL 0 AND _rev)
    set(PROTOPLAN_GIT_REVISION "${_rev}")
  endif()
endif()

add_subdirectory(sdk)
add_subdirectory(resources/viewer)
add_subdirectory(app)
add_subdirectory(plugins)
if(PROTOPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PROTOPLAN_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
if(PROTOPLAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
