cmake_minimum_required(VERSION 3.25)
include(cmake/version.cmake)
sv_changelog_version(SV_VERSION ${CMAKE_CURRENT_SOURCE_DIR}/CHANGELOG.md)
project(sonarvision VERSION ${SV_VERSION} LANGUAGES CXX)

option(SONARVISION_BUILD_TESTS "Build the GoogleTest suites" ON)
# scripts/test.sh runs the unit tests in its ASan+UBSan tree and turns them off in the Release
# tree, which then builds the CLI's end-to-end, the Weka-oracle, the ROS and the format tests.
option(SONARVISION_UNIT_TESTS "Build the modules' unit tests (with SONARVISION_BUILD_TESTS)" ON)
option(SONARVISION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SONARVISION_BUILD_APPS "Build the sonarvision CLI" ON)
option(SONARVISION_WERROR "Treat warnings as errors" OFF)
option(SONARVISION_UNITY_BUILD
  "Compile the libraries and the CLI in batches of files (unity build; docs/testing.md)" ON)
option(SONARVISION_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SONARVISION_ROS "Build the ROS 1 bridge node sonarvision_ros (needs Debian's ROS 1 packages)" OFF)
set(SONARVISION_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/sv_helpers.cmake)
configure_file(src/sonarvision/core/version.h.in ${SV_GENERATED_INCLUDE_DIR}/sonarvision/core/version.h
               @ONLY)
if(SONARVISION_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SONARVISION_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # ASan+UBSan everywhere; libFuzzer's coverage only in the fuzz targets and the modules whose
  # parsers they exercise (SV_FUZZ_COVERAGE_MODULES, cmake/sv_helpers.cmake), so that the other
  # modules' unit tests in the same tree do not pay for a callback at every comparison. Debug
  # info comes from the build type or CMAKE_CXX_FLAGS (scripts/test.sh: -O1 -g1). The same tree
  # can build the unit tests with SONARVISION_SANITIZE=address (scripts/test.sh does).
  add_compile_options(-fsanitize=address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
# Boost.Beast (header-only) for the live view's WebSocket server (src/sonarvision/live).
find_package(Boost 1.74 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # CRC-32 of run logs
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

if(SONARVISION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(src/sonarvision)
if(SONARVISION_ROS)
  add_subdirectory(src/sonarvision/ros)
endif()
if(SONARVISION_BUILD_APPS)
  add_subdirectory(apps/sonarvision)
  if(SONARVISION_ROS)
    add_subdirectory(apps/sonarvision_ros)
  endif()
endif()
if(SONARVISION_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(SONARVISION_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SONARVISION_BUILD_TESTS AND SONARVISION_BUILD_APPS)
  add_subdirectory(tests/e2e)
  add_subdirectory(tests/install)
endif()
# The Weka oracle (label "oracle") runs in the Release tree only: the sanitizer trees run the
# unit tests, so they do not build it.
if(SONARVISION_BUILD_TESTS AND NOT SONARVISION_SANITIZE)
  add_subdirectory(tests/weka)
endif()
if(SONARVISION_BUILD_TESTS)
  find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
  if(CLANG_FORMAT_EXE)
    add_test(NAME format_check
      COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT_EXE} -DROOT=${PROJECT_SOURCE_DIR}
              -P ${PROJECT_SOURCE_DIR}/cmake/format_check.cmake)
    set_tests_properties(format_check PROPERTIES LABELS "lint")
  endif()
endif()

# Install rules of the CLI, the data and the CMake package, and the DEB (cpack -G DEB).
include(cmake/install.cmake)
