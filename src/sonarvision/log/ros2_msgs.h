#pragma once
// The ROS 2 message definitions the ros2 profile writes, as rosbag2 stores them in an MCAP
// Schema record (encoding ros2msg): the type's .msg text, then each type it depends on (once,
// depth first) after a line of 80 '=' and a line `MSG: pkg/Type`.

#include <string>

namespace sv {

/// The full definition of `type` ("sensor_msgs/msg/Range" or "sensor_msgs/Range"). Throws
/// InternalError for a type it does not know.
std::string Ros2MessageDefinition(const std::string& type);

}  // namespace sv
