# Shared helpers: one library per module, one test binary per unit.

include(GNUInstallDirs)

set(SV_WARNINGS -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string operator+ in its own headers (GCC bug 105329, a false positive).
  list(APPEND SV_WARNINGS -Wno-restrict)
endif()
if(SONARVISION_WERROR)
  list(APPEND SV_WARNINGS -Werror)
endif()

set(SV_SANITIZE_FLAGS "")
if(SONARVISION_SANITIZE STREQUAL "address")
  set(SV_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
elseif(SONARVISION_SANITIZE STREQUAL "thread")
  set(SV_SANITIZE_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
elseif(NOT SONARVISION_SANITIZE STREQUAL "")
  message(FATAL_ERROR "SONARVISION_SANITIZE must be '', 'address' or 'thread'")
endif()

function(sv_target_defaults target)
  target_compile_options(${target} PRIVATE ${SV_WARNINGS} ${SV_SANITIZE_FLAGS})
  target_link_options(${target} PRIVATE ${SV_SANITIZE_FLAGS})
endfunction()

# With SONARVISION_FUZZ, the modules compiled with libFuzzer's coverage: those holding the
# parsers that fuzz/ exercises (worlds and ARIA maps, ARCOS/NXT/MJPEG, MCAP, ARFF, profiles,
# robot parameters, the live view's protocol) and the core they call.
set(SV_FUZZ_COVERAGE_MODULES core sim drivers log eval fusion robot live)

# The headers generated at configure time (sonarvision/core/version.h).
set(SV_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)

# sv_add_library(<module> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# The static library sonarvision_<module>, also named sonarvision::<module> here and in the
# installed package (cmake/install.cmake): the library goes to lib/, the module's headers
# (not its test/ folder) to include/sonarvision/<module>/, its target to the export set.
function(sv_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target sonarvision_${module})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(sonarvision::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<BUILD_INTERFACE:${SV_GENERATED_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module})
  # A library's files parse the same heavy headers (OpenCV, nlohmann::json, yaml-cpp): compiled
  # in batches of 8 they are parsed once per batch. Not nn: its files carry their own
  # floating-point and instruction-set flags, on which its exactness rests.
  if(SONARVISION_UNITY_BUILD AND NOT module STREQUAL "nn")
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  sv_target_defaults(${target})
  if(SONARVISION_FUZZ AND module IN_LIST SV_FUZZ_COVERAGE_MODULES)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()

  install(TARGETS ${target} EXPORT sonarvisionTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  file(RELATIVE_PATH header_dir ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir} COMPONENT dev
    FILES_MATCHING PATTERN "*.h" PATTERN "test" EXCLUDE)
endfunction()

# With clang, the GoogleTest programs share one precompiled header, built once per tree by
# sv_test_pch: GoogleTest, nlohmann::json, OpenCV's core and the standard headers that most of
# them parse (docs/testing.md has what it saves). A program reuses it only with the same compile
# options, which sv_target_defaults gives them all; C++17 programs (the ROS ones) keep their own
# parse. Not with GCC 12: it reports warnings inside the standard headers when they come from a
# precompiled header (-Wstringop-overflow in tests/e2e/shard_test.cc at -O3), and warnings are
# errors. -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON turns it off.
function(sv_use_test_pch target)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    return()
  endif()
  if(NOT TARGET sv_test_pch)
    add_library(sv_test_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/test_pch.cc)
    target_link_libraries(sv_test_pch PRIVATE GTest::gtest nlohmann_json::nlohmann_json
                          opencv_core)
    target_include_directories(sv_test_pch SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    sv_target_defaults(sv_test_pch)
    target_precompile_headers(sv_test_pch PRIVATE
      <gtest/gtest.h> <nlohmann/json.hpp> <opencv2/core.hpp>
      <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
      <map> <memory> <optional> <sstream> <string> <thread> <vector>)
  endif()
  target_precompile_headers(${target} REUSE_FROM sv_test_pch)
endfunction()

# sv_add_test(<module> <unit> [DEPS ...] [COST seconds]) builds test/<unit>_test.cc of the
# module. COST, its seconds in the slower sanitizer tree (ASan+UBSan or TSan), lets `ctest -j`
# start the long ones first in a tree that has no timings of its own yet (a fresh clone).
function(sv_add_test module unit)
  if(NOT SONARVISION_BUILD_TESTS OR NOT SONARVISION_UNIT_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "COST" "DEPS" ${ARGN})
  set(target ${module}_${unit}_test)
  add_executable(${target} test/${unit}_test.cc)
  target_link_libraries(${target} PRIVATE sonarvision::${module} ${ARG_DEPS} GTest::gtest_main)
  sv_target_defaults(${target})
  sv_use_test_pch(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES LABELS "unit" TIMEOUT 300
    ENVIRONMENT "SV_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  if(ARG_COST)
    set_tests_properties(${target} PROPERTIES COST ${ARG_COST})
  endif()
endfunction()

# sv_add_gtest_cases(<target> <prefix> SOURCE <file> [LABELS ...] [TIMEOUT s])
# One ctest entry per TEST(Suite, Name) or TEST_F of <file> (relative to the calling
# directory's sources): <prefix>_<Name> runs `<target> --gtest_filter=Suite.Name`, so that
# `ctest -j` spreads a long program's cases over the cores instead of running them one after
# another in one slot. The cases are read from the source at configure time, and editing it
# configures again, so a case added is a case run.
function(sv_add_gtest_cases target prefix)
  cmake_parse_arguments(ARG "" "SOURCE;TIMEOUT" "LABELS" ${ARGN})
  get_filename_component(source ${ARG_SOURCE} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  file(READ ${source} text)
  string(REGEX MATCHALL "\nTEST(_F)?\\([A-Za-z0-9_]+,[ \n]*[A-Za-z0-9_]+\\)" cases "${text}")
  if(NOT cases OR text MATCHES "\nTYPED_TEST|\nTEST_P\\(")
    message(FATAL_ERROR "sv_add_gtest_cases: ${source} needs TEST or TEST_F cases only")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})
  foreach(case ${cases})
    string(REGEX REPLACE "\nTEST(_F)?\\(([A-Za-z0-9_]+),[ \n]*([A-Za-z0-9_]+)\\)" "\\2;\\3"
           parts "${case}")
    list(GET parts 0 suite)
    list(GET parts 1 name)
    add_test(NAME ${prefix}_${name} COMMAND ${target} --gtest_filter=${suite}.${name})
    set_tests_properties(${prefix}_${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  endforeach()
endfunction()
