// The port's values as ROS 1 messages (no master needed): REP 103/105/117 conventions, the
// image copy, and hostile Twists.

#include "sonarvision/ros/ros_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sv::rosport {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(RosMessages, RangeFollowsRep117) {
  RangeValue v;
  v.transducer = 3;
  v.range_m = 1.25;
  const sensor_msgs::Range m = ToRange(v, "sonar_3", ros::Time(12, 5));
  EXPECT_EQ(m.header.frame_id, "sonar_3");
  EXPECT_EQ(m.header.stamp, ros::Time(12, 5));
  EXPECT_EQ(m.radiation_type, sensor_msgs::Range::ULTRASOUND);
  EXPECT_FLOAT_EQ(m.range, 1.25f);
  EXPECT_FLOAT_EQ(m.max_range, 5.0f);
  EXPECT_NEAR(m.field_of_view, 30 * kPi / 180, 1e-4);
  v.echo = false;  // no echo: +inf, not the maximum
  EXPECT_TRUE(std::isinf(ToRange(v, "sonar_3", ros::Time(1)).range));
  v.echo = true;
  v.range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isinf(ToRange(v, "sonar_3", ros::Time(1)).range));
}

TEST(RosMessages, YawIsCounterClockwiseAboutZ) {
  const geometry_msgs::Quaternion q = YawPitchQuaternion(kPi / 2, 0);
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.x, 0, 1e-12);
  EXPECT_NEAR(q.y, 0, 1e-12);
  // Pitch then: the quaternion stays a unit one.
  const geometry_msgs::Quaternion p = YawPitchQuaternion(0.3, 0.2);
  EXPECT_NEAR(p.w * p.w + p.x * p.x + p.y * p.y + p.z * p.z, 1.0, 1e-12);
}

TEST(RosMessages, OdometryIsOdomToBaseLink) {
  OdometryValue v;
  v.x_m = 1.5;
  v.y_m = -0.25;
  v.heading_rad = kPi;
  v.forward_mps = 0.3;
  v.turn_radps = -0.1;
  const nav_msgs::Odometry m = ToOdometry(v, ros::Time(3));
  EXPECT_EQ(m.header.frame_id, "odom");
  EXPECT_EQ(m.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(m.pose.pose.position.x, 1.5);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.y, -0.25);
  EXPECT_NEAR(std::abs(m.pose.pose.orientation.z), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.twist.twist.linear.x, 0.3);
  EXPECT_DOUBLE_EQ(m.twist.twist.angular.z, -0.1);
  EXPECT_GT(m.pose.covariance[0], 0.0);
  const geometry_msgs::TransformStamped t = ToOdomTransform(v, ros::Time(3));
  EXPECT_EQ(t.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(t.transform.translation.x, 1.5);
}

TEST(RosMessages, Mounts) {
  Mount m{"sonar_0", 0.12, 0.14, 0.2, kPi / 2, 0};
  const geometry_msgs::TransformStamped t = ToMountTransform(m, ros::Time(1));
  EXPECT_EQ(t.header.frame_id, "base_link");
  EXPECT_EQ(t.child_frame_id, "sonar_0");
  EXPECT_DOUBLE_EQ(t.transform.translation.z, 0.2);
}

TEST(RosMessages, ImagesAreDenseBgr8AndJpegsKeepTheirBytes) {
  // A 3x2 image inside rows of 16 bytes: the message has rows of exactly 9.
  std::vector<std::uint8_t> pixels(32, 0);
  for (int y = 0; y < 2; ++y)
    for (int i = 0; i < 9; ++i)
      pixels[static_cast<std::size_t>(y * 16 + i)] = static_cast<std::uint8_t>(10 * y + i);
  ImageValue v;
  v.width = 3;
  v.height = 2;
  v.bgr = pixels.data();
  v.step_bytes = 16;
  const sensor_msgs::Image m = ToImage(v, "camera", ros::Time(1));
  EXPECT_EQ(m.encoding, "bgr8");
  EXPECT_EQ(m.step, 9u);
  ASSERT_EQ(m.data.size(), 18u);
  EXPECT_EQ(m.data[8], 8);
  EXPECT_EQ(m.data[9], 10);
  EXPECT_EQ(m.data[17], 18);
  const sensor_msgs::CompressedImage j = ToJpeg({0xFF, 0xD8, 0xFF, 0xD9}, "camera", ros::Time(1));
  EXPECT_EQ(j.data.size(), 4u);
  EXPECT_NE(j.format.find("jpeg"), std::string::npos);
}

TEST(RosMessages, LandmarkAndDecisionArraysAreLabelled) {
  LandmarkValue l;
  l.source = "detected";
  l.left_u = -0.1;
  l.right_u = 0.1;
  l.range_m = 3.2;
  l.has_position = true;
  l.x_m = 3.3;
  const std_msgs::Float32MultiArray a = ToLandmarkArray(l);
  ASSERT_EQ(a.data.size(), 11u);
  EXPECT_EQ(a.layout.dim.at(0).size, 11u);
  EXPECT_FLOAT_EQ(a.data[5], 3.2f);
  EXPECT_FLOAT_EQ(a.data[7], 1.0f);
  EXPECT_FLOAT_EQ(a.data[10], -1.0f);  // no lone circle
  l.source = "predicted";
  l.single_circle = true;
  l.lone_u = 0.2;
  l.lone_depth_m = 2.1;
  const std_msgs::Float32MultiArray lone = ToLandmarkArray(l);
  EXPECT_FLOAT_EQ(lone.data[6], 1.0f);
  EXPECT_FLOAT_EQ(lone.data[8], 0.2f);
  EXPECT_FLOAT_EQ(lone.data[10], 2.1f);
  EXPECT_NE(lone.layout.dim.at(0).label.find(",lone_depth_m"), std::string::npos);
  EXPECT_DOUBLE_EQ(ToLandmarkPoint(l, ros::Time(1)).point.x, 3.3);
  DecisionValue d;
  d.inputs.assign(36, 0.5f);
  d.forward_mps = 0.4;
  d.safety_acted = true;
  const std_msgs::Float32MultiArray b = ToDecisionArray(d);
  ASSERT_EQ(b.data.size(), 41u);
  EXPECT_FLOAT_EQ(b.data[37], 0.4f);
  EXPECT_FLOAT_EQ(b.data[39], 1.0f);
  EXPECT_NE(b.layout.dim.at(0).label.find("inputs[36]"), std::string::npos);
}

TEST(RosMessages, HostileTwistsNeverReachTheWheels) {
  geometry_msgs::Twist t = ToTwist(0.3, -0.2);
  t.linear.y = 5;  // ignored: the robot is planar and cannot strafe
  const std::optional<TwistValue> v = FromTwist(t);
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ(v->forward_mps, 0.3);
  EXPECT_DOUBLE_EQ(v->turn_radps, -0.2);
  t.linear.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FromTwist(t).has_value());
  t.linear.x = 0;
  t.angular.z = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(FromTwist(t).has_value());
}

}  // namespace
}  // namespace sv::rosport
