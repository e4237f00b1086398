# The installed package (label "e2e"; they need the whole tree built, as `cmake --install` and
# cpack do):
#   install_consumer  cmake --install into a temporary prefix, then a separate CMake project
#                     (consumer/) finds it with find_package(sonarvision) and runs;
#   install_cli       the installed CLI's demo, run elsewhere with SV_DATA_DIR unset;
#   install_deb       cpack -G DEB, the package's fields and files, and the demo of the
#                     CLI extracted from it.
# Each works in its own temporary folder and removes it (install_test.cmake).
set(sv_install_test_args
  -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DVERSION=${PROJECT_VERSION}
  -DGENERATOR=${CMAKE_GENERATOR}
  -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DCPACK=${CMAKE_CPACK_COMMAND})

set(sv_install_cases consumer cli)
find_program(SV_DPKG_DEB dpkg-deb)
find_program(SV_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(SV_DPKG_DEB AND SV_DPKG_SHLIBDEPS)
  list(APPEND sv_install_cases deb)
  list(APPEND sv_install_test_args -DDPKG_DEB=${SV_DPKG_DEB})
endif()

foreach(case ${sv_install_cases})
  add_test(NAME install_${case}
           COMMAND ${CMAKE_COMMAND} -DCASE=${case} ${sv_install_test_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install_${case} PROPERTIES LABELS "e2e" TIMEOUT 300)
endforeach()
