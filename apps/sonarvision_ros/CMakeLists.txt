# The ROS 1 node (SONARVISION_ROS=ON). Its own code is C++20; everything ROS is behind
# sonarvision::ros (C++17).
add_executable(sonarvision_ros_node main.cc)
set_target_properties(sonarvision_ros_node PROPERTIES OUTPUT_NAME sonarvision_ros
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(sonarvision_ros_node PRIVATE ${PROJECT_SOURCE_DIR}/apps/sonarvision)
# The real-robot path: no simulator (the suite's module_graph test checks it).
target_link_libraries(sonarvision_ros_node PRIVATE sonarvision::ros sonarvision::drivers
                      sonarvision::fusion opencv_imgcodecs opencv_core)
sv_target_defaults(sonarvision_ros_node)
