// The .msg texts of the standard ROS 2 types (Humble's field lists; comments left out).
#include "sonarvision/log/ros2_msgs.h"

#include <map>
#include <set>
#include <vector>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

// pkg/Type -> its .msg text.
const std::map<std::string, std::string>& Definitions() {
  static const std::map<std::string, std::string> k = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/PointStamped", "std_msgs/Header header\nPoint point\n"},
      {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n"},
      {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"sensor_msgs/Range",
       "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\n"
       "float32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\n"},
      {"sensor_msgs/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
      {"sensor_msgs/RegionOfInterest",
       "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"},
      {"sensor_msgs/CameraInfo",
       "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
       "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
       "uint32 binning_y\nRegionOfInterest roi\n"},
      {"std_msgs/MultiArrayDimension", "string label\nuint32 size\nuint32 stride\n"},
      {"std_msgs/MultiArrayLayout", "MultiArrayDimension[] dim\nuint32 data_offset\n"},
      {"std_msgs/Float32MultiArray", "MultiArrayLayout layout\nfloat32[] data\n"},
      {"rcl_interfaces/Log",
       "byte DEBUG=10\nbyte INFO=20\nbyte WARN=30\nbyte ERROR=40\nbyte FATAL=50\n"
       "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\n"
       "string function\nuint32 line\n"},
  };
  return k;
}

std::string Short(const std::string& type) {
  const auto first = type.find('/'), last = type.rfind('/');
  if (first == std::string::npos || first == last) return type;
  return type.substr(0, first) + type.substr(last);  // pkg/msg/Type -> pkg/Type
}

// The types a definition's fields name, as pkg/Type (a bare Type is of the same package).
std::vector<std::string> FieldTypes(const std::string& type, const std::string& text) {
  static const std::set<std::string> kPrimitive = {
      "bool",  "byte",   "char",  "int8",   "uint8",   "int16",   "uint16",
      "int32", "uint32", "int64", "uint64", "float32", "float64", "string"};
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string field = text.substr(pos, text.find(' ', pos) - pos);
    pos = end + 1;
    if (const auto b = field.find('['); b != std::string::npos) field.resize(b);
    if (kPrimitive.count(field)) continue;
    out.push_back(field.find('/') == std::string::npos
                      ? type.substr(0, type.find('/')) + "/" + field
                      : field);
  }
  return out;
}

void AddDependencies(const std::string& type, std::set<std::string>* seen, std::string* out) {
  const auto& defs = Definitions();
  for (const std::string& dep : FieldTypes(type, defs.at(type))) {
    if (!seen->insert(dep).second) continue;
    const auto it = defs.find(dep);
    if (it == defs.end()) throw InternalError("ros2msg: no definition of " + dep);
    *out += std::string(80, '=') + "\nMSG: " + dep + "\n" + it->second;
    AddDependencies(dep, seen, out);
  }
}

}  // namespace

std::string Ros2MessageDefinition(const std::string& type) {
  const std::string t = Short(type);
  const auto it = Definitions().find(t);
  if (it == Definitions().end()) throw InternalError("ros2msg: no definition of " + type);
  std::string out = it->second;
  std::set<std::string> seen{t};
  AddDependencies(t, &seen, &out);
  return out;
}

}  // namespace sv
