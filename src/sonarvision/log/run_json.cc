// The JSON profile: Foxglove's JSON channels with JSON Schemas
// (docs/logging.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "sonarvision/log/json_writer.h"
#include "sonarvision/log/run_channels.h"
#include "sonarvision/log/run_json_scene.h"
#include "sonarvision/log/run_log.h"

namespace sv {
namespace {

using logjson::Json;
using nlohmann::json;

// JSON Schemas of the channels. Foxglove's message types are described by their
// published field names; ours are documented in docs/logging.md.
const char* kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0}}})";

std::string Obj(const std::string& title, const std::string& props) {
  return R"({"$schema":"https://json-schema.org/draft/2020-12/schema","title":")" + title +
         R"(","type":"object","properties":{)" + props + "}}";
}

std::string Vec3Props() {
  return R"("x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"})";
}
std::string PoseSchema() {
  return R"({"type":"object","properties":{"position":{"type":"object","properties":{)" +
         Vec3Props() + R"(}},"orientation":{"type":"object","properties":{)" + Vec3Props() +
         R"(,"w":{"type":"number"}}}}})";
}
std::string ColorSchema() {
  return R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
}

json Time(double t_s) {
  const double s = std::max(0.0, t_s);
  const auto sec = static_cast<std::int64_t>(std::floor(s));
  return {{"sec", sec},
          {"nsec", static_cast<std::int64_t>(std::llround((s - sec) * 1e9)) % 1000000000}};
}

json PoseJson(double x, double y, double z, double heading) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation",
           {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(heading / 2)}, {"w", std::cos(heading / 2)}}}};
}
json ColorJson(const LogColor& c, double a = 1.0) {
  return {{"r", c.r / 255.0}, {"g", c.g / 255.0}, {"b", c.b / 255.0}, {"a", a}};
}

// A disc in the wall plane: a cylinder of small height whose axis is the facing
// normal, turned from z onto the normal (a quarter turn about the wall's
// direction).
json DiscJson(const RunLogScene::Disc& d) {
  const double yaw = std::atan2(d.facing.y, d.facing.x);
  const double hx = std::sin(M_PI / 4) * -std::sin(yaw), hy = std::sin(M_PI / 4) * std::cos(yaw);
  return {{"pose",
           {{"position", {{"x", d.center.x}, {"y", d.center.y}, {"z", d.height_m}}},
            {"orientation", {{"x", hx}, {"y", hy}, {"z", 0.0}, {"w", std::cos(M_PI / 4)}}}}},
          {"size", {{"x", 2 * d.radius_m}, {"y", 2 * d.radius_m}, {"z", 0.01}}},
          {"bottom_scale", 1.0},
          {"top_scale", 1.0},
          {"color", ColorJson(d.color)}};
}

// The world as a SceneUpdate: walls and boxes as cubes, landmark circles as
// flat cylinders.
json SceneUpdateFor(const RunLogScene& w) {
  json cubes = json::array(), cylinders = json::array();
  for (const RunLogScene::Wall& wall : w.walls) {
    const Vec2 mid = (wall.a + wall.b) * 0.5;
    const double len = (wall.b - wall.a).Norm(),
                 heading = std::atan2(wall.b.y - wall.a.y, wall.b.x - wall.a.x);
    cubes.push_back({{"pose", PoseJson(mid.x, mid.y, wall.height_m / 2, heading)},
                     {"size", {{"x", len}, {"y", 0.05}, {"z", wall.height_m}}},
                     {"color", ColorJson(wall.color)}});
  }
  for (const RunLogScene::Block& box : w.blocks) {
    cubes.push_back(
        {{"pose", PoseJson(box.pose.x_m, box.pose.y_m, box.height_m / 2, box.pose.heading_rad)},
         {"size", {{"x", box.length_m}, {"y", box.width_m}, {"z", box.height_m}}},
         {"color", ColorJson(box.color)}});
  }
  for (const RunLogScene::Disc& d : w.discs) cylinders.push_back(DiscJson(d));
  json entity = {{"timestamp", Time(0)},
                 {"frame_id", "world"},
                 {"id", "world"},
                 {"lifetime", Time(0)},
                 {"frame_locked", false},
                 {"metadata", json::array({{{"key", "name"}, {"value", w.name}}})},
                 {"arrows", json::array()},
                 {"cubes", cubes},
                 {"spheres", json::array()},
                 {"cylinders", cylinders},
                 {"lines", json::array()},
                 {"triangles", json::array()},
                 {"texts", json::array()},
                 {"models", json::array()}};
  return {{"deletions", json::array()}, {"entities", json::array({entity})}};
}

int LevelCode(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return 1;
    case LogLevel::kInfo:
      return 2;
    case LogLevel::kWarning:
      return 3;
    case LogLevel::kError:
      return 4;
    default:
      return 0;
  }
}

std::string LogSchema() {
  const std::string time = std::string(R"("timestamp":)") + kTimeSchema;
  return Obj(
      "foxglove.Log",
      time +
          R"(,"level":{"type":"integer","minimum":0,"maximum":5},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer"})");
}

class JsonEncoder final : public RunEncoder {
 public:
  JsonEncoder(const RunLogScene& scene, const RunEncoderOptions& options)
      : scene_(scene), options_(options), calibration_(scene.rig) {
    AddChannels();
  }

  void Start(MessageSink& out) override {
    out.Put(ch_.world, 0, SceneUpdateFor(scene_).dump());
    out.Put(ch_.tf_static, 0, logjson::StaticTransforms(scene_.rig).dump());
  }
  void Pose(double t, const Pose2& p, MessageSink& out) override;
  void Odometry(double t, const OdometryReading& o, MessageSink& out) override;
  void Range(double t, const RangeReading& r, MessageSink& out) override;
  void Filtered(double t, const RangeFix& f, MessageSink& out) override;
  void Jpeg(double t, std::string_view jpeg, MessageSink& out) override;
  void Landmark(double t, const LandmarkFix& f, MessageSink& out) override;
  void Fusion(double t, const FusionStep& s, MessageSink& out) override;
  void Command(double t, const DriveCommand& c, MessageSink& out) override;
  void Event(double t, LogLevel level, const std::string& name, const std::string& message,
             MessageSink& out) override;

 private:
  void AddChannels();
  std::size_t Channel(const char* topic, const std::string& type, const std::string& schema) {
    return AddChannel({topic, type, "jsonschema", schema, "json", {}});
  }
  struct Ids {
    std::size_t world, pose, odometry, raw, filtered, image, landmark, fusion, cmd, safety, events;
    std::size_t tf_static, tf, cones, points, calibration, annotations;
  };
  RunLogScene scene_;
  RunEncoderOptions options_;
  logjson::CalibrationJson calibration_;
  Ids ch_{};
  std::vector<RangeReading> latest_;  // each transducer's last reading, for the 3-D scene
  double next_cones_s_ = 0.0;
};

void JsonEncoder::AddChannels() {
  const std::string time = std::string(R"("timestamp":)") + kTimeSchema;
  ch_.world = Channel(
      run_topics::kWorld, "foxglove.SceneUpdate",
      Obj("foxglove.SceneUpdate",
          R"("deletions":{"type":"array"},"entities":{"type":"array","items":{"type":"object","properties":{"frame_id":{"type":"string"},"id":{"type":"string"},"cubes":{"type":"array","items":{"type":"object","properties":{"pose":)" +
              PoseSchema() + R"(,"size":{"type":"object"},"color":)" + ColorSchema() +
              R"(}}},"cylinders":{"type":"array"}}}})"));
  ch_.pose = Channel(run_topics::kPose, "foxglove.PoseInFrame",
                     Obj("foxglove.PoseInFrame",
                         time + R"(,"frame_id":{"type":"string"},"pose":)" + PoseSchema()));
  ch_.odometry = Channel(
      run_topics::kOdometry, "sv.Odometry",
      Obj("sv.Odometry",
          R"("t_s":{"type":"number"},"x_m":{"type":"number"},"y_m":{"type":"number"},"heading_rad":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"},"stalled":{"type":"boolean"})"));
  ch_.raw = Channel(
      run_topics::kSonarRaw, "sv.RangeReading",
      Obj("sv.RangeReading",
          R"("t_s":{"type":"number"},"transducer":{"type":"integer"},"range_m":{"type":"number"},"echo":{"type":"boolean"})"));
  ch_.filtered = Channel(
      run_topics::kSonarFiltered, "sv.RangeFix",
      Obj("sv.RangeFix",
          R"("t_s":{"type":"number"},"range_m":{"type":"array","items":{"type":"number"}},"valid":{"type":"array","items":{"type":"boolean"}})"));
  ch_.image = Channel(
      run_topics::kImage, "foxglove.CompressedImage",
      Obj("foxglove.CompressedImage",
          time +
              R"(,"frame_id":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"},"format":{"type":"string"})"));
  ch_.landmark = Channel(
      run_topics::kLandmark, "sv.LandmarkFix",
      Obj("sv.LandmarkFix",
          R"("t_s":{"type":"number"},"source":{"type":"string"},"single_circle":{"type":"boolean"},"left_uv":{"type":"array"},"right_uv":{"type":"array"},"depth_m":{"type":"number"},"range_m":{"type":"number"},"lone_uv":{"type":"array"},"lone_depth_m":{"type":"number"})"));
  ch_.fusion = Channel(
      run_topics::kFusion, "sv.FusionStep",
      Obj("sv.FusionStep",
          R"("t_s":{"type":"number"},"inputs":{"type":"array","items":{"type":"number"},"minItems":36,"maxItems":36},"policy_turn_radps":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"},"path_m":{"type":"number"},"ranges_fresh":{"type":"boolean"},"landmark_fresh":{"type":"boolean"},"safety_acted":{"type":"boolean"})"));
  ch_.cmd = Channel(
      run_topics::kCmdVel, "sv.DriveCommand",
      Obj("sv.DriveCommand",
          R"("t_s":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"})"));
  ch_.safety = Channel(run_topics::kSafety, "foxglove.Log", LogSchema());
  ch_.events = Channel(run_topics::kEvents, "foxglove.Log", LogSchema());
  const std::string tfs = Obj("foxglove.FrameTransforms", R"("transforms":{"type":"array"})");
  ch_.tf_static = Channel("/tf_static", "foxglove.FrameTransforms", tfs);
  ch_.tf = Channel("/tf", "foxglove.FrameTransforms", tfs);
  ch_.cones = Channel(
      "/sonar/cones", "foxglove.SceneUpdate",
      Obj("foxglove.SceneUpdate", R"("deletions":{"type":"array"},"entities":{"type":"array"})"));
  ch_.points = Channel(
      "/sonar/points", "foxglove.PointCloud",
      Obj("foxglove.PointCloud",
          time + R"(,"frame_id":{"type":"string"},"pose":)" + PoseSchema() +
              R"(,"point_stride":{"type":"integer"},"fields":{"type":"array"},"data":{"type":"string","contentEncoding":"base64"})"));
  ch_.calibration = Channel(
      "/camera/calibration", "foxglove.CameraCalibration",
      Obj("foxglove.CameraCalibration",
          time +
              R"(,"frame_id":{"type":"string"},"width":{"type":"integer"},"height":{"type":"integer"},"distortion_model":{"type":"string"},"D":{"type":"array"},"K":{"type":"array","minItems":9,"maxItems":9},"R":{"type":"array","minItems":9,"maxItems":9},"P":{"type":"array","minItems":12,"maxItems":12})"));
  ch_.annotations = Channel(
      "/camera/annotations", "foxglove.ImageAnnotations",
      Obj("foxglove.ImageAnnotations",
          R"("circles":{"type":"array"},"points":{"type":"array"},"texts":{"type":"array"})"));
}

void JsonEncoder::Pose(double t, const Pose2& p, MessageSink& out) {
  std::string m = Json()
                      .Key("timestamp")
                      .Time(t)
                      .Key("frame_id")
                      .Str(options_.pose_frame)
                      .Key("pose")
                      .Pose(p.x_m, p.y_m, p.heading_rad)
                      .Done();
  out.Put(ch_.pose, LogTimeNs(t), m);
  // The frame tree (by the fast writer: a message per pose) and, in base_link, the sonar
  // ring's latest cones and echo points.
  const std::string tf = Json()
                             .Key("transforms")
                             .Raw("[{\"timestamp\":")
                             .Time(t)
                             .Raw(",\"parent_frame_id\":")
                             .Str(options_.pose_frame)
                             .Raw(",\"child_frame_id\":\"base_link\",\"translation\":{\"x\":")
                             .Num(p.x_m)
                             .Raw(",\"y\":")
                             .Num(p.y_m)
                             .Raw(",\"z\":0},\"rotation\":{\"x\":0,\"y\":0,\"z\":")
                             .Num(std::sin(p.heading_rad / 2))
                             .Raw(",\"w\":")
                             .Num(std::cos(p.heading_rad / 2))
                             .Raw("}}]")
                             .Done();
  out.Put(ch_.tf, LogTimeNs(t), tf);
  // The ring's scene once a simulated second: each transducer fires about three times in it,
  // enough to watch; the cones were half the bytes of a bare run's log at 2 Hz.
  if (latest_.empty() || t < next_cones_s_) return;
  next_cones_s_ = t + 1.0;
  out.Put(ch_.cones, LogTimeNs(t), logjson::SonarCones(t, scene_.rig, latest_));
  out.Put(ch_.points, LogTimeNs(t), logjson::EchoPoints(t, scene_.rig, latest_));
}

void JsonEncoder::Odometry(double t, const OdometryReading& o, MessageSink& out) {
  std::string m = Json()
                      .Key("t_s")
                      .Num(t)
                      .Key("x_m")
                      .Num(o.pose.x_m)
                      .Key("y_m")
                      .Num(o.pose.y_m)
                      .Key("heading_rad")
                      .Num(o.pose.heading_rad)
                      .Key("forward_mps")
                      .Num(o.forward_mps)
                      .Key("turn_radps")
                      .Num(o.turn_radps)
                      .Key("stalled")
                      .Bool(o.stalled)
                      .Done();
  out.Put(ch_.odometry, LogTimeNs(t), m);
}

void JsonEncoder::Range(double t, const RangeReading& r, MessageSink& out) {
  std::string m = Json()
                      .Key("t_s")
                      .Num(t)
                      .Key("transducer")
                      .Int(r.transducer)
                      .Key("range_m")
                      .Num(r.range_m)
                      .Key("echo")
                      .Bool(r.echo)
                      .Done();
  out.Put(ch_.raw, LogTimeNs(t), m);
  if (r.transducer >= 0 && static_cast<std::size_t>(r.transducer) < scene_.rig.sonars.size()) {
    if (latest_.empty()) {
      latest_.resize(scene_.rig.sonars.size());
      for (RangeReading& x : latest_) x.echo = false;
    }
    latest_[static_cast<std::size_t>(r.transducer)] = r;
  }
}

void JsonEncoder::Filtered(double t, const RangeFix& f, MessageSink& out) {
  Json j;
  j.Key("t_s").Num(t).Key("range_m").Raw("[");
  for (std::size_t i = 0; i < f.range_m.size(); ++i) j.Raw(i ? "," : "").Num(f.range_m[i]);
  j.Raw("]").Key("valid").Raw("[");
  for (std::size_t i = 0; i < f.valid.size(); ++i) j.Raw(i ? "," : "").Bool(f.valid[i]);
  std::string m = j.Raw("]").Done();
  out.Put(ch_.filtered, LogTimeNs(t), m);
}

void JsonEncoder::Jpeg(double t, std::string_view jpeg, MessageSink& out) {
  std::string m = Json()
                      .Key("timestamp")
                      .Time(t)
                      .Key("frame_id")
                      .Str("camera")
                      .Key("data")
                      .Str(Base64(jpeg))
                      .Key("format")
                      .Str("jpeg")
                      .Done();
  out.Put(ch_.image, LogTimeNs(t), m);
  out.Put(ch_.calibration, LogTimeNs(t), calibration_.At(t));
}

void JsonEncoder::Landmark(double t, const LandmarkFix& f, MessageSink& out) {
  const json j = {{"t_s", t},
                  {"source", ToString(f.source)},
                  {"single_circle", f.single_circle},
                  {"left_uv", {f.left_uv.x, f.left_uv.y}},
                  {"right_uv", {f.right_uv.x, f.right_uv.y}},
                  {"depth_m", f.depth_m},
                  {"range_m", f.range_m},
                  {"lone_uv", {f.lone_uv.x, f.lone_uv.y}},
                  {"lone_depth_m", f.lone_depth_m}};
  out.Put(ch_.landmark, LogTimeNs(t), j.dump());
  out.Put(ch_.annotations, LogTimeNs(t), logjson::LandmarkAnnotations(t, scene_.rig, f));
}

void JsonEncoder::Fusion(double t, const FusionStep& s, MessageSink& out) {
  Json j;
  j.Key("t_s").Num(t).Key("inputs").Raw("[");
  for (std::size_t i = 0; i < s.inputs.size(); ++i) j.Raw(i ? "," : "").Num(s.inputs[i]);
  const double path = std::isfinite(s.path_m) ? s.path_m : 99.0;
  j.Raw("]")
      .Key("policy_turn_radps")
      .Num(s.policy_turn_radps)
      .Key("forward_mps")
      .Num(s.command.forward_mps)
      .Key("turn_radps")
      .Num(s.command.turn_radps)
      .Key("path_m")
      .Num(path)
      .Key("ranges_fresh")
      .Bool(s.ranges_fresh)
      .Key("landmark_fresh")
      .Bool(s.landmark_fresh)
      .Key("safety_acted")
      .Bool(s.safety_acted);
  std::string m = j.Done();
  out.Put(ch_.fusion, LogTimeNs(t), m);
  if (s.safety_acted) {
    const json e = {
        {"timestamp", Time(t)},
        {"level", 3},
        {"name", "safety"},
        {"message", "the safety layer overrode the policy (path " + std::to_string(path) + " m)"},
        {"file", ""},
        {"line", 0}};
    out.Put(ch_.safety, LogTimeNs(t), e.dump());
  }
}

void JsonEncoder::Command(double t, const DriveCommand& c, MessageSink& out) {
  std::string m = Json()
                      .Key("t_s")
                      .Num(t)
                      .Key("forward_mps")
                      .Num(c.forward_mps)
                      .Key("turn_radps")
                      .Num(c.turn_radps)
                      .Done();
  out.Put(ch_.cmd, LogTimeNs(t), m);
}

void JsonEncoder::Event(double t, LogLevel level, const std::string& name,
                        const std::string& message, MessageSink& out) {
  const json e = {{"timestamp", Time(t)}, {"level", LevelCode(level)},
                  {"name", name},         {"message", message},
                  {"file", ""},           {"line", 0}};
  out.Put(ch_.events, LogTimeNs(t), e.dump());
}

}  // namespace

std::unique_ptr<RunEncoder> MakeJsonRunEncoder(const RunLogScene& scene,
                                               const RunEncoderOptions& options) {
  return std::make_unique<JsonEncoder>(scene, options);
}

}  // namespace sv
