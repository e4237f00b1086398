#pragma once
// The ROS 1 messages of the port's values (C++17, ROS headers: ros_port.cc and its test only).
// Conventions: REP 103 (x forward, y left, z up; counter-clockwise yaw), REP 105 (map, odom,
// base_link), REP 117 (a sonar without an echo reads +inf).

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Float32MultiArray.h>

#include <optional>
#include <string>

#include "sonarvision/ros/ros_port.h"

namespace sv::rosport {

/// A quaternion of a rotation by yaw about z, then pitch about the new y (positive down).
geometry_msgs::Quaternion YawPitchQuaternion(double yaw_rad, double pitch_rad);

sensor_msgs::Range ToRange(const RangeValue& v, const std::string& frame_id, ros::Time stamp);
/// odom -> base_link, with the velocities in base_link.
nav_msgs::Odometry ToOdometry(const OdometryValue& v, ros::Time stamp);
geometry_msgs::TransformStamped ToOdomTransform(const OdometryValue& v, ros::Time stamp);
geometry_msgs::TransformStamped ToMountTransform(const Mount& m, ros::Time stamp);
/// bgr8, rows copied densely (step = width * 3).
sensor_msgs::Image ToImage(const ImageValue& v, const std::string& frame_id, ros::Time stamp);
sensor_msgs::CompressedImage ToJpeg(const std::vector<std::uint8_t>& jpeg,
                                    const std::string& frame_id, ros::Time stamp);
geometry_msgs::PointStamped ToLandmarkPoint(const LandmarkValue& v, ros::Time stamp);
/// [left_u, left_v, right_u, right_v, depth_m, range_m, single_circle, detected (1) or not
/// (0: predicted, or a lone circle only), lone_u, lone_v, lone_depth_m (-1: no lone circle)],
/// labelled in the layout.
std_msgs::Float32MultiArray ToLandmarkArray(const LandmarkValue& v);
/// The 36 inputs, then the policy's turn, the command's forward and turn, safety_acted, path_m.
std_msgs::Float32MultiArray ToDecisionArray(const DecisionValue& v);
geometry_msgs::Twist ToTwist(double forward_mps, double turn_radps);
/// A Twist as a drive command: linear.x and angular.z; nothing when either is NaN or infinite
/// (hostile input never reaches the wheels). Other components are ignored (a planar robot).
std::optional<TwistValue> FromTwist(const geometry_msgs::Twist& t);

}  // namespace sv::rosport
