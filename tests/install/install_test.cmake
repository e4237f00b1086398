# One case of the installed-package tests (CMakeLists.txt): cmake -DCASE=consumer|cli|deb
# -DBUILD_DIR=... -DSOURCE_DIR=... -DCONSUMER_DIR=... -DVERSION=... -DGENERATOR=...
# -DMAKE_PROGRAM=... -DCXX_COMPILER=... -DCPACK=... [-DDPKG_DEB=...] -P install_test.cmake
#
# Everything happens in a fresh folder under $TMPDIR (or /tmp), outside the source and build
# trees, and with SV_DATA_DIR unset; the folder is removed at the end, failed or not.

if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp_root "$ENV{TMPDIR}")
else()
  set(tmp_root /tmp)
endif()
string(RANDOM LENGTH 12 ALPHABET 0123456789abcdefghijklmnopqrstuvwxyz suffix)
set(work "${tmp_root}/sv-install-${CASE}-${suffix}")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}/elsewhere")
unset(ENV{SV_DATA_DIR})

function(fail)
  file(REMOVE_RECURSE "${work}")
  list(JOIN ARGN "" text)
  message(FATAL_ERROR "install_${CASE}: ${text}")
endfunction()

# run([WORKING_DIRECTORY dir] [EXPECT_FAILURE] COMMAND ...): the command's stdout and stderr
# in run_out and run_err; a failure (or, with EXPECT_FAILURE, a success) fails the test.
function(run)
  cmake_parse_arguments(R "EXPECT_FAILURE" "WORKING_DIRECTORY" "COMMAND" ${ARGN})
  if(NOT R_WORKING_DIRECTORY)
    set(R_WORKING_DIRECTORY "${work}/elsewhere")
  endif()
  execute_process(COMMAND ${R_COMMAND} WORKING_DIRECTORY "${R_WORKING_DIRECTORY}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  list(JOIN R_COMMAND " " shown)
  if(R_EXPECT_FAILURE AND rc EQUAL 0)
    fail("`${shown}` succeeded, and should have failed:\n${out}\n${err}")
  elseif(NOT R_EXPECT_FAILURE AND NOT rc EQUAL 0)
    fail("`${shown}` failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS "${path}")
    fail("${path} is missing")
  endif()
endfunction()

function(expect_no_file path)
  if(EXISTS "${path}")
    fail("${path} should not be there")
  endif()
endfunction()

function(expect_in haystack needle what)
  string(FIND "${haystack}" "${needle}" at)
  if(at EQUAL -1)
    fail("${what} lacks '${needle}':\n${haystack}")
  endif()
endfunction()

# The demo of the CLI PREFIX/bin/sonarvision, run from elsewhere with SV_DATA_DIR unset: it
# writes its summary and pictures. Then, with PREFIX/share/sonarvision/models moved away, it
# fails naming the model it looked for there: the data came from beside the executable (not
# from the source tree, which would have worked).
function(check_demo prefix)
  set(cli "${prefix}/bin/sonarvision")
  expect_file("${cli}")
  set(out "${work}/demo")
  run(COMMAND "${cli}" demo --out "${out}")
  expect_in("${run_out}" "summary" "the demo's report")
  expect_file("${out}/summary.json")
  expect_file("${out}/fig8.png")
  file(READ "${out}/summary.json" summary)
  string(JSON passed GET "${summary}" runs builtin:door door_passed)
  if(NOT passed)
    fail("the demo's fusion controller did not pass the door:\n${summary}")
  endif()

  set(models "${prefix}/share/sonarvision/models")
  file(RENAME "${models}" "${models}.away")
  run(EXPECT_FAILURE COMMAND "${cli}" demo --out "${work}/demo-without-models")
  file(RENAME "${models}.away" "${models}")
  expect_in("${run_err}" "${models}/nav-fusion.json" "the demo's error without its models")
endfunction()

if(CASE STREQUAL "consumer")
  set(prefix "${work}/prefix")
  run(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
  file(GLOB config "${prefix}/lib*/cmake/sonarvision/sonarvisionConfig.cmake")
  if(NOT config)
    fail("no lib/cmake/sonarvision/sonarvisionConfig.cmake under ${prefix}")
  endif()
  get_filename_component(config_dir "${config}" DIRECTORY)
  expect_file("${config_dir}/sonarvisionConfigVersion.cmake")
  expect_file("${config_dir}/sonarvisionTargets.cmake")
  expect_file("${prefix}/include/sonarvision/core/version.h")
  expect_file("${prefix}/include/sonarvision/fusion/profile.h")
  expect_no_file("${prefix}/include/sonarvision/core/test")
  expect_file("${prefix}/share/sonarvision/profiles/default.yaml")
  expect_file("${prefix}/share/sonarvision/models/nav-fusion.json")
  expect_no_file("${prefix}/share/sonarvision/weka")

  # The package's own search only: the prefix, no package registry, no system copy first.
  run(COMMAND "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${work}/build" -G "${GENERATOR}"
              "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
              -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
              -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  file(STRINGS "${work}/build/CMakeCache.txt" found REGEX "^sonarvision_DIR:")
  expect_in("${found}" "${config_dir}" "the consumer's sonarvision_DIR")
  run(COMMAND "${CMAKE_COMMAND}" --build "${work}/build")
  # A program of another project is not in sonarvision's bin/: it names the data folder.
  run(COMMAND "${CMAKE_COMMAND}" -E env "SV_DATA_DIR=${prefix}/share/sonarvision"
              "${work}/build/consumer")
  expect_in("${run_out}" "sonarvision ${VERSION}\n" "the consumer's report")
  expect_in("${run_out}" "data ${prefix}/share/sonarvision\n" "the consumer's report")
  expect_in("${run_out}" "wandered " "the consumer's report")
  message(STATUS "consumer:\n${run_out}")

elseif(CASE STREQUAL "cli")
  set(prefix "${work}/prefix")
  run(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}"
              --component runtime)
  expect_no_file("${prefix}/include")
  check_demo("${prefix}")

elseif(CASE STREQUAL "deb")
  run(COMMAND "${CPACK}" -G DEB -B "${work}/pkg" --config "${BUILD_DIR}/CPackConfig.cmake")
  file(GLOB deb "${work}/pkg/sonarvision_${VERSION}_*.deb")
  file(GLOB dev_deb "${work}/pkg/sonarvision-dev_${VERSION}_*.deb")
  list(LENGTH deb n)
  list(LENGTH dev_deb n_dev)
  if(NOT n EQUAL 1 OR NOT n_dev EQUAL 1)
    fail("cpack made neither one sonarvision_${VERSION}_ARCH.deb nor one sonarvision-dev: "
         "${deb} ${dev_deb}")
  endif()

  run(COMMAND "${DPKG_DEB}" --field "${deb}" Depends)
  string(STRIP "${run_out}" depends)
  if(depends STREQUAL "")
    fail("${deb} has no Depends")
  endif()
  expect_in("${depends}" "libc6" "the Depends of ${deb}")
  expect_in("${depends}" "libopencv-core" "the Depends of ${deb}")
  run(COMMAND "${DPKG_DEB}" --contents "${deb}")
  expect_in("${run_out}" " ./usr/bin/sonarvision\n" "the files of ${deb}")
  expect_in("${run_out}" " ./usr/share/sonarvision/profiles/default.yaml\n" "the files of ${deb}")
  expect_in("${run_out}" " ./usr/share/sonarvision/models/nav-fusion.json\n" "the files of ${deb}")
  string(FIND "${run_out}" "/weka" weka)
  string(FIND "${run_out}" "/include/" include)
  if(NOT weka EQUAL -1 OR NOT include EQUAL -1)
    fail("${deb} holds test data or headers:\n${run_out}")
  endif()

  run(COMMAND "${DPKG_DEB}" --field "${dev_deb}" Depends)
  expect_in("${run_out}" "sonarvision (= ${VERSION})" "the Depends of ${dev_deb}")
  run(COMMAND "${DPKG_DEB}" --contents "${dev_deb}")
  expect_in("${run_out}" "/cmake/sonarvision/sonarvisionConfig.cmake\n" "the files of ${dev_deb}")
  expect_in("${run_out}" " ./usr/include/sonarvision/core/version.h\n" "the files of ${dev_deb}")

  run(COMMAND "${DPKG_DEB}" -x "${deb}" "${work}/root")
  check_demo("${work}/root/usr")

else()
  fail("CASE must be consumer, cli or deb, not '${CASE}'")
endif()

file(REMOVE_RECURSE "${work}")
