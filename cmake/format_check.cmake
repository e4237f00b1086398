# Fails when any tracked C++ file differs from .clang-format's layout.
file(GLOB_RECURSE files
  ${ROOT}/src/*.h ${ROOT}/src/*.cc ${ROOT}/apps/*.h ${ROOT}/apps/*.cc
  ${ROOT}/bench/*.cc ${ROOT}/fuzz/*.cc ${ROOT}/tests/*.cc)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${files}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "clang-format check failed (run scripts/format.sh):\n${err}")
endif()
message(STATUS "clang-format: ${CMAKE_MATCH_COUNT} ok")
