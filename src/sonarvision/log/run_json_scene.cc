// The JSON profile's 3-D messages for Foxglove: the frame tree (foxglove.FrameTransforms), the
// sonar cones (foxglove.SceneUpdate in base_link, coloured by range), the echo points
// (foxglove.PointCloud), the camera's calibration and the landmark's detection drawn on the
// image (foxglove.ImageAnnotations).
#include "sonarvision/log/run_json_scene.h"

#include <cmath>

#include "sonarvision/log/run_log.h"

namespace sv::logjson {
namespace {

using nlohmann::json;

json Vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json YawPitchQuat(double yaw_rad, double pitch_rad) {  // q_z(yaw) * q_y(pitch)
  const double cy = std::cos(yaw_rad / 2), sy = std::sin(yaw_rad / 2);
  const double cp = std::cos(pitch_rad / 2), sp = std::sin(pitch_rad / 2);
  return {{"x", -sy * sp}, {"y", cy * sp}, {"z", sy * cp}, {"w", cy * cp}};
}
json Rgba(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
json IdentityPose() { return {{"position", Vec(0, 0, 0)}, {"orientation", YawPitchQuat(0, 0)}}; }

// Near is red, far is green; no echo is a faint grey.
json RangeColor(double range_m, double max_m, bool echo) {
  if (!echo) return Rgba(0.6, 0.6, 0.6, 0.12);
  const double f = std::clamp(range_m / max_m, 0.0, 1.0);
  return Rgba(1.0 - f, f, 0.2, 0.4);
}

json Empty() { return json::array(); }

}  // namespace

json TimeJson(double t_s) {
  const double s = std::max(0.0, t_s);
  const auto sec = static_cast<std::int64_t>(std::floor(s));
  return {{"sec", sec}, {"nsec", std::min<std::int64_t>(999999999, std::llround((s - sec) * 1e9))}};
}

json Transform(double t, const std::string& parent, const std::string& child, double x, double y,
               double z, double yaw_rad, double pitch_rad) {
  return {{"timestamp", TimeJson(t)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", Vec(x, y, z)},
          {"rotation", YawPitchQuat(yaw_rad, pitch_rad)}};
}

json StaticTransforms(const RunLogRig& rig) {
  json tf = json::array();
  tf.push_back(Transform(0, "base_link", "camera", rig.camera_forward_m, 0, rig.camera_height_m, 0,
                         -rig.camera_pitch_rad));
  for (std::size_t k = 0; k < rig.sonars.size(); ++k)
    tf.push_back(Transform(0, "base_link", "sonar_" + std::to_string(k), rig.sonars[k].position_m.x,
                           rig.sonars[k].position_m.y, rig.sonar_height_m,
                           rig.sonars[k].heading_rad, 0));
  return {{"transforms", tf}};
}

json SonarCones(double t, const RunLogRig& rig, const std::vector<RangeReading>& latest) {
  json entities = json::array();
  for (std::size_t k = 0; k < latest.size() && k < rig.sonars.size(); ++k) {
    const RangeReading& r = latest[k];
    const double range = r.echo && std::isfinite(r.range_m) ? r.range_m : rig.sonar_max_m;
    const Vec2 p = rig.sonars[k].position_m;
    const double h = rig.sonars[k].heading_rad;
    // A cone: a cylinder whose axis (z) is turned onto the transducer's heading, its bottom
    // (scale 0, the apex) at the transducer and its top the cone's base at the range read.
    const double base_m = 2 * range * std::tan(rig.sonar_fov_rad / 2);
    const json cone = {{"pose",
                        {{"position", Vec(p.x + range / 2 * std::cos(h),
                                          p.y + range / 2 * std::sin(h), rig.sonar_height_m)},
                         {"orientation", YawPitchQuat(h, M_PI / 2)}}},
                       {"size", Vec(base_m, base_m, range)},
                       {"bottom_scale", 0.0},
                       {"top_scale", 1.0},
                       {"color", RangeColor(range, rig.sonar_max_m, r.echo)}};
    entities.push_back({{"timestamp", TimeJson(t)},
                        {"frame_id", "base_link"},
                        {"id", "sonar_" + std::to_string(k)},
                        {"lifetime", TimeJson(0)},
                        {"frame_locked", true},
                        {"metadata", Empty()},
                        {"arrows", Empty()},
                        {"cubes", Empty()},
                        {"spheres", Empty()},
                        {"cylinders", json::array({cone})},
                        {"lines", Empty()},
                        {"triangles", Empty()},
                        {"texts", Empty()},
                        {"models", Empty()}});
  }
  return {{"deletions", Empty()}, {"entities", entities}};
}

json EchoPoints(double t, const RunLogRig& rig, const std::vector<RangeReading>& latest) {
  std::string data;
  for (std::size_t k = 0; k < latest.size() && k < rig.sonars.size(); ++k) {
    const RangeReading& r = latest[k];
    if (!r.echo || !std::isfinite(r.range_m)) continue;
    const Vec2 p = rig.sonars[k].position_m;
    const double h = rig.sonars[k].heading_rad;
    for (const double v :
         {p.x + r.range_m * std::cos(h), p.y + r.range_m * std::sin(h), rig.sonar_height_m}) {
      const float f = static_cast<float>(v);
      data.append(reinterpret_cast<const char*>(&f), sizeof f);  // little-endian float32
    }
  }
  json fields = json::array();
  for (int i = 0; i < 3; ++i)
    fields.push_back({{"name", std::string(1, static_cast<char>('x' + i))},
                      {"offset", 4 * i},
                      {"type", 7}});  // FLOAT32
  return {{"timestamp", TimeJson(t)}, {"frame_id", "base_link"}, {"pose", IdentityPose()},
          {"point_stride", 12},       {"fields", fields},        {"data", Base64(data)}};
}

json CameraCalibration(double t, const RunLogRig& rig) {
  const double f = rig.focal_px, cx = rig.cx_px, cy = rig.cy_px;
  return {{"timestamp", TimeJson(t)},
          {"frame_id", "camera"},
          {"width", rig.image_width},
          {"height", rig.image_height},
          {"distortion_model", "plumb_bob"},
          {"D", {0.0, 0.0, 0.0, 0.0, 0.0}},
          {"K", {f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0}},
          {"R", {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}},
          {"P", {f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0}}};
}

json LandmarkAnnotations(double t, const RunLogRig& rig, const LandmarkFix& fix) {
  json circles = json::array(), texts = json::array();
  if (fix.seen()) {
    const bool detected = fix.source == LandmarkSource::kDetected;
    const json outline = detected ? Rgba(0.1, 1.0, 0.1, 1.0) : Rgba(1.0, 0.8, 0.1, 1.0);
    // The circles' apparent size from their depth (0.1 m radius); 20 px when unknown.
    const double diameter = fix.depth_m > 0 ? 2 * 0.1 * rig.focal_px / fix.depth_m : 20.0;
    for (const Vec2 uv : {fix.left_uv, fix.right_uv})
      circles.push_back(
          {{"timestamp", TimeJson(t)},
           {"position",
            {{"x", rig.cx_px + uv.x * rig.focal_px}, {"y", rig.cy_px + uv.y * rig.focal_px}}},
           {"diameter", diameter},
           {"thickness", 2.0},
           {"fill_color", Rgba(0, 0, 0, 0)},
           {"outline_color", outline}});
    const Vec2 mid = (fix.left_uv + fix.right_uv) * 0.5;
    texts.push_back(
        {{"timestamp", TimeJson(t)},
         {"position",
          {{"x", rig.cx_px + mid.x * rig.focal_px},
           {"y", rig.cy_px + mid.y * rig.focal_px - diameter}}},
         {"text", std::string(ToString(fix.source)) +
                      (fix.range_m > 0 ? " " + std::to_string(fix.range_m) + " m" : "")},
         {"font_size", 12.0},
         {"text_color", outline},
         {"background_color", Rgba(0, 0, 0, 0.5)}});
  }
  return {{"circles", circles}, {"points", Empty()}, {"texts", texts}};
}

}  // namespace sv::logjson
