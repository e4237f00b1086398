# What `cmake --install` puts under the prefix, and the Debian packages `cpack -G DEB` makes.
#
#   bin/sonarvision, bin/sonarvision_ros             the CLI and the ROS node    (runtime)
#   share/sonarvision/                               data/ without data/weka/    (runtime)
#   lib/libsonarvision_MODULE.a                      one per module              (dev)
#   include/sonarvision/MODULE/*.h                   the modules' headers        (dev)
#   lib/cmake/sonarvision/                           find_package(sonarvision)   (dev)
#
# sv::DataDir() (core/data_dir.h) finds PREFIX/share/sonarvision from PREFIX/bin/sonarvision,
# so the CLI and the data keep the fixed bin/ and share/sonarvision/ folders.

include(CMakePackageConfigHelpers)

set(SV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sonarvision)

if(TARGET sonarvision)
  install(TARGETS sonarvision RUNTIME DESTINATION bin COMPONENT runtime)
endif()
if(TARGET sonarvision_ros_node)
  install(TARGETS sonarvision_ros_node RUNTIME DESTINATION bin COMPONENT runtime)
endif()

# data/weka/ holds the Weka oracle's golden outputs and inputs, which only the tests read.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION share/sonarvision COMPONENT runtime
        PATTERN "weka" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

install(DIRECTORY ${SV_GENERATED_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT dev)
install(EXPORT sonarvisionTargets NAMESPACE sonarvision:: DESTINATION ${SV_INSTALL_CMAKEDIR}
        FILE sonarvisionTargets.cmake COMPONENT dev)
# The ROS node's library links to PkgConfig::ROSCPP too.
set(SV_CONFIG_ROS_MODULE "")
if(SONARVISION_ROS)
  set(SV_CONFIG_ROS_MODULE "ROSCPP:roscpp")
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sonarvisionConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sonarvisionConfig.cmake INSTALL_DESTINATION ${SV_INSTALL_CMAKEDIR})
# 0.y.z: a minor release may break the interfaces, so a request for 0.2 takes 0.2.z only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sonarvisionConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sonarvisionConfig.cmake
              ${PROJECT_BINARY_DIR}/sonarvisionConfigVersion.cmake
        DESTINATION ${SV_INSTALL_CMAKEDIR} COMPONENT dev)

# Two Debian packages: sonarvision (the CLI and its data; Depends from dpkg-shlibdeps) and
# sonarvision-dev (the libraries, headers and CMake package; Depends on the -dev packages the
# exported targets name).
set(SONARVISION_PACKAGE_CONTACT "sonarvision maintainers <sonarvision@example.org>" CACHE STRING
    "The Maintainer field of the Debian packages")
set(CPACK_PACKAGE_NAME sonarvision)
set(CPACK_PACKAGE_VENDOR sonarvision)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${SONARVISION_PACKAGE_CONTACT})
# Each package's description: its synopsis line, then the extended text.
set(SV_DEB_ABOUT
    "sonarvision simulates a Pioneer 3-AT and a LEGO NXT with sonars and cameras,\n"
    "drives them with a 37-15-1 MLP that fuses sonar and vision, and trains,\n"
    "evaluates and plots its controllers. Its drivers put the same controllers\n"
    "on real robots.")
string(CONCAT CPACK_DEBIAN_RUNTIME_DESCRIPTION
       "Sonar and camera fusion for mobile robots: the command-line tool\n" ${SV_DEB_ABOUT}
       "\nThis package holds the sonarvision command and its data (models, profiles,\n"
       "datasets, cascades).")
string(CONCAT CPACK_DEBIAN_DEV_DESCRIPTION
       "Sonar and camera fusion for mobile robots: the C++ libraries\n" ${SV_DEB_ABOUT}
       "\nThis package holds the static libraries, their headers and the CMake package\n"
       "(find_package(sonarvision)).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
# The programs lose their symbol tables (static libraries are left whole).
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME sonarvision)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME sonarvision-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(SV_DEV_DEPENDS "sonarvision (= ${PROJECT_VERSION})" cmake pkg-config libopencv-dev
    nlohmann-json3-dev libyaml-cpp-dev libcairo2-dev libzstd-dev zlib1g-dev)
if(SONARVISION_ROS)
  # sonarvision::ros links to roscpp, rosbag and console_bridge; its headers name the messages.
  list(APPEND SV_DEV_DEPENDS libroscpp-dev librosbag-dev librosbag-storage-dev
       libconsole-bridge-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev
       libnav-msgs-dev libtf2-msgs-dev)
endif()
list(JOIN SV_DEV_DEPENDS ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
include(CPack)
