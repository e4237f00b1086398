# The ROS 1 port (optional: SONARVISION_ROS). C++17, because Debian's ROS 1 message headers do
# not compile as C++20; ros_port.h, the only header the rest of sonarvision sees, is plain C++17.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROSCPP REQUIRED IMPORTED_TARGET GLOBAL roscpp)
find_library(SV_ROSBAG_LIB rosbag REQUIRED)
find_library(SV_ROSBAG_STORAGE_LIB rosbag_storage REQUIRED)
find_library(SV_CONSOLE_BRIDGE_LIB console_bridge REQUIRED)
find_path(SV_ROSBAG_INCLUDE rosbag/bag.h REQUIRED)
find_path(SV_TF2_MSGS_INCLUDE tf2_msgs/TFMessage.h REQUIRED)
# Debian packs rosbag's pluginlib (and what it includes) one folder deeper than it is named.
set(SV_ROS_EXTRA_INCLUDES /usr/include/pluginlib /usr/include/class_loader
    /usr/include/ament_index_cpp /usr/include/rcutils /usr/include/rcpputils)

sv_add_library(ros SOURCES ros_port.cc PRIVATE_DEPS PkgConfig::ROSCPP ${SV_ROSBAG_LIB}
               ${SV_ROSBAG_STORAGE_LIB} ${SV_CONSOLE_BRIDGE_LIB})
set_target_properties(sonarvision_ros PROPERTIES CXX_STANDARD 17)
target_include_directories(sonarvision_ros SYSTEM PRIVATE ${SV_ROS_EXTRA_INCLUDES})

if(SONARVISION_BUILD_TESTS)
  add_executable(ros_messages_test test/ros_messages_test.cc)
  set_target_properties(ros_messages_test PROPERTIES CXX_STANDARD 17)
  target_include_directories(ros_messages_test SYSTEM PRIVATE ${SV_ROS_EXTRA_INCLUDES})
  target_link_libraries(ros_messages_test PRIVATE sonarvision::ros PkgConfig::ROSCPP
                        ${SV_ROSBAG_LIB} ${SV_ROSBAG_STORAGE_LIB} ${SV_CONSOLE_BRIDGE_LIB}
                        GTest::gtest_main)
  sv_target_defaults(ros_messages_test)
  add_test(NAME ros_messages_test COMMAND ros_messages_test)
  set_tests_properties(ros_messages_test PROPERTIES LABELS "unit;ros" TIMEOUT 120)
endif()
