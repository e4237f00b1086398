#include "sonarvision/nav/run_log.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <type_traits>

namespace sv {
namespace {

using nlohmann::json;

// JSON Schemas of the channels. Foxglove's message types are described by their published
// field names; ours are documented in docs/logging.md.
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
std::uint64_t Ns(double t_s) {
  return static_cast<std::uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
}

json PoseJson(double x, double y, double z, double heading) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation",
           {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(heading / 2)}, {"w", std::cos(heading / 2)}}}};
}
json ColorJson(const Rgb& c, double a = 1.0) {
  return {{"r", c.r / 255.0}, {"g", c.g / 255.0}, {"b", c.b / 255.0}, {"a", a}};
}

int LevelCode(const std::string& level) {
  if (level == "debug") return 1;
  if (level == "info") return 2;
  if (level == "warning" || level == "warn") return 3;
  if (level == "error") return 4;
  return 0;
}

// The world as a SceneUpdate: walls and boxes as cubes, landmark circles as flat cylinders.
json SceneUpdateFor(const World& w) {
  json cubes = json::array(), cylinders = json::array();
  for (const Wall& wall : w.walls) {
    if (wall.box >= 0) continue;
    const Vec2 a = wall.segment.a, b = wall.segment.b;
    const Vec2 mid = (a + b) * 0.5;
    const double len = (b - a).Norm(), heading = std::atan2(b.y - a.y, b.x - a.x);
    cubes.push_back({{"pose", PoseJson(mid.x, mid.y, wall.height_m / 2, heading)},
                     {"size", {{"x", len}, {"y", 0.05}, {"z", wall.height_m}}},
                     {"color", ColorJson(wall.color)}});
  }
  for (const Box& box : w.boxes) {
    cubes.push_back(
        {{"pose", PoseJson(box.pose.x_m, box.pose.y_m, box.height_m / 2, box.pose.heading_rad)},
         {"size", {{"x", box.length_m}, {"y", box.width_m}, {"z", box.height_m}}},
         {"color", ColorJson(box.color)}});
  }
  for (const Landmark& lm : w.landmarks) {
    for (const Vec2 c : {lm.LeftCircle(), lm.RightCircle()}) {
      // A disc in the wall plane: a cylinder of small height whose axis is the facing normal,
      // turned from z onto the normal (a quarter turn about the wall's direction).
      const double yaw = std::atan2(lm.facing.y, lm.facing.x);
      const double hx = std::sin(M_PI / 4) * -std::sin(yaw),
                   hy = std::sin(M_PI / 4) * std::cos(yaw);
      cylinders.push_back(
          {{"pose",
            {{"position", {{"x", c.x}, {"y", c.y}, {"z", lm.height_m}}},
             {"orientation", {{"x", hx}, {"y", hy}, {"z", 0.0}, {"w", std::cos(M_PI / 4)}}}}},
           {"size", {{"x", 2 * lm.radius_m}, {"y", 2 * lm.radius_m}, {"z", 0.01}}},
           {"bottom_scale", 1.0},
           {"top_scale", 1.0},
           {"color", ColorJson(lm.color)}});
    }
  }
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

// A small JSON writer for the per-reading messages: numbers by std::to_chars (the shortest
// form that reads back exactly), nothing allocated beyond the output. Non-finite numbers are
// written as null (JSON has no NaN).
class Json {
 public:
  Json() {
    s_.reserve(192);
    s_.push_back('{');
  }
  Json& Key(std::string_view k) {
    if (s_.size() > 1) s_.push_back(',');
    s_.push_back('"');
    s_.append(k);
    s_.append("\":");
    return *this;
  }
  // Six decimals (micrometres, microradians, microseconds), by integer arithmetic with the
  // trailing zeros dropped: a fifth of the instructions of the shortest round-trip form,
  // which only magnitudes from 1e12 up still get.
  Json& Num(double v) {
    if (!std::isfinite(v)) {
      s_.append("null");
      return *this;
    }
    char buf[32];
    if (std::fabs(v) >= 1e12) {
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      s_.append(buf, r.ptr);
      return *this;
    }
    long long q = std::llround(v * 1e6);
    if (q < 0) {
      s_.push_back('-');
      q = -q;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, q / 1000000);
    s_.append(buf, r.ptr);
    long long frac = q % 1000000;
    if (frac != 0) {
      char digits[7] = {'.', '0', '0', '0', '0', '0', '0'};
      int last = 6;
      for (int i = 6; i >= 1; --i, frac /= 10) digits[i] = static_cast<char>('0' + frac % 10);
      while (digits[last] == '0') --last;
      s_.append(digits, static_cast<std::size_t>(last) + 1);
    }
    return *this;
  }
  Json& Int(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  Json& Bool(bool v) {
    s_.append(v ? "true" : "false");
    return *this;
  }
  Json& Raw(std::string_view v) {
    s_.append(v);
    return *this;
  }
  Json& Str(std::string_view v) {  // names and base64 only: nothing to escape
    s_.push_back('"');
    s_.append(v);
    s_.push_back('"');
    return *this;
  }
  Json& Time(double t) {
    const double c = std::max(0.0, t);
    const auto sec = static_cast<long long>(std::floor(c));
    const long long nsec = std::min<long long>(999999999, std::llround((c - sec) * 1e9));
    s_.append("{\"sec\":");
    Int(sec);
    s_.append(",\"nsec\":");
    Int(nsec);
    s_.push_back('}');
    return *this;
  }
  Json& Pose(double x, double y, double heading) {
    s_.append("{\"position\":{\"x\":");
    Num(x);
    s_.append(",\"y\":");
    Num(y);
    s_.append(",\"z\":0},\"orientation\":{\"x\":0,\"y\":0,\"z\":");
    Num(std::sin(heading / 2));
    s_.append(",\"w\":");
    Num(std::cos(heading / 2));
    s_.append("}}");
    return *this;
  }
  std::string Done() {
    s_.push_back('}');
    return std::move(s_);
  }

 private:
  std::string s_;
};

}  // namespace

std::string Base64(std::string_view in) {
  static constexpr char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v =
        (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

struct RunLog::Channels {
  std::uint16_t world, pose, odometry, raw, filtered, image, landmark, fusion, cmd, safety, events;
};

RunLog::RunLog(const std::filesystem::path& path, const World& world, const std::string& world_yaml,
               RunLogOptions options)
    : options_(std::move(options)) {
  McapWriterOptions o;
  o.compression = options_.compression;
  o.zstd_level = options_.zstd_level;
  o.chunk_size = options_.chunk_bytes;
  w_ = std::make_unique<McapWriter>(path, o);
  ch_ = std::make_unique<Channels>();
  const std::string time = std::string(R"("timestamp":)") + kTimeSchema;
  auto channel = [&](const char* topic, const std::string& schema_name, const std::string& schema) {
    return w_->AddChannel(topic, w_->AddSchema(schema_name, "jsonschema", schema), "json");
  };
  ch_->world = channel(
      run_topics::kWorld, "foxglove.SceneUpdate",
      Obj("foxglove.SceneUpdate",
          R"("deletions":{"type":"array"},"entities":{"type":"array","items":{"type":"object","properties":{"frame_id":{"type":"string"},"id":{"type":"string"},"cubes":{"type":"array","items":{"type":"object","properties":{"pose":)" +
              PoseSchema() + R"(,"size":{"type":"object"},"color":)" + ColorSchema() +
              R"(}}},"cylinders":{"type":"array"}}}})"));
  ch_->pose = channel(run_topics::kPose, "foxglove.PoseInFrame",
                      Obj("foxglove.PoseInFrame",
                          time + R"(,"frame_id":{"type":"string"},"pose":)" + PoseSchema()));
  ch_->odometry = channel(
      run_topics::kOdometry, "sv.Odometry",
      Obj("sv.Odometry",
          R"("t_s":{"type":"number"},"x_m":{"type":"number"},"y_m":{"type":"number"},"heading_rad":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"},"stalled":{"type":"boolean"})"));
  ch_->raw = channel(
      run_topics::kSonarRaw, "sv.RangeReading",
      Obj("sv.RangeReading",
          R"("t_s":{"type":"number"},"transducer":{"type":"integer"},"range_m":{"type":"number"},"echo":{"type":"boolean"})"));
  ch_->filtered = channel(
      run_topics::kSonarFiltered, "sv.RangeFix",
      Obj("sv.RangeFix",
          R"("t_s":{"type":"number"},"range_m":{"type":"array","items":{"type":"number"}},"valid":{"type":"array","items":{"type":"boolean"}})"));
  ch_->image = channel(
      run_topics::kImage, "foxglove.CompressedImage",
      Obj("foxglove.CompressedImage",
          time +
              R"(,"frame_id":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"},"format":{"type":"string"})"));
  ch_->landmark = channel(
      run_topics::kLandmark, "sv.LandmarkFix",
      Obj("sv.LandmarkFix",
          R"("t_s":{"type":"number"},"source":{"type":"string"},"single_circle":{"type":"boolean"},"left_uv":{"type":"array"},"right_uv":{"type":"array"},"depth_m":{"type":"number"},"range_m":{"type":"number"},"lone_uv":{"type":"array"},"lone_depth_m":{"type":"number"})"));
  ch_->fusion = channel(
      run_topics::kFusion, "sv.FusionStep",
      Obj("sv.FusionStep",
          R"("t_s":{"type":"number"},"inputs":{"type":"array","items":{"type":"number"},"minItems":36,"maxItems":36},"policy_turn_radps":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"},"path_m":{"type":"number"},"ranges_fresh":{"type":"boolean"},"landmark_fresh":{"type":"boolean"},"safety_acted":{"type":"boolean"})"));
  ch_->cmd = channel(
      run_topics::kCmdVel, "sv.DriveCommand",
      Obj("sv.DriveCommand",
          R"("t_s":{"type":"number"},"forward_mps":{"type":"number"},"turn_radps":{"type":"number"})"));
  const std::string log_schema = Obj(
      "foxglove.Log",
      time +
          R"(,"level":{"type":"integer","minimum":0,"maximum":5},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer"})");
  const std::uint16_t log_schema_id = w_->AddSchema("foxglove.Log", "jsonschema", log_schema);
  ch_->safety = w_->AddChannel(run_topics::kSafety, log_schema_id, "json");
  ch_->events = w_->AddChannel(run_topics::kEvents, log_schema_id, "json");
  if (!world_yaml.empty()) w_->Attach("world.yaml", "application/yaml", world_yaml, 0);
  w_->Write(ch_->world, 0, SceneUpdateFor(world).dump());
  worker_ = std::thread([this] { Work(); });
}

RunLog::~RunLog() {
  // Not closed: stop the writer; the McapWriter then discards its temporary file.
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    pending_.clear();
  }
  ready_.notify_one();
  space_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void RunLog::DoPose(double t, const Pose2& p) {
  std::string m = Json()
                      .Key("timestamp")
                      .Time(t)
                      .Key("frame_id")
                      .Str(options_.pose_frame)
                      .Key("pose")
                      .Pose(p.x_m, p.y_m, p.heading_rad)
                      .Done();
  w_->Write(ch_->pose, Ns(t), m);
}

void RunLog::DoOdometry(double t, const OdometryReading& o) {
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
  w_->Write(ch_->odometry, Ns(t), m);
}

void RunLog::DoRange(double t, const RangeReading& r) {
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
  w_->Write(ch_->raw, Ns(t), m);
}

void RunLog::DoFiltered(double t, const RangeFix& f) {
  Json j;
  j.Key("t_s").Num(t).Key("range_m").Raw("[");
  for (std::size_t i = 0; i < f.range_m.size(); ++i) j.Raw(i ? "," : "").Num(f.range_m[i]);
  j.Raw("]").Key("valid").Raw("[");
  for (std::size_t i = 0; i < f.valid.size(); ++i) j.Raw(i ? "," : "").Bool(f.valid[i]);
  std::string m = j.Raw("]").Done();
  w_->Write(ch_->filtered, Ns(t), m);
}

void RunLog::DoImage(double t, const ImageBgr& img) {
  if (!options_.images || img.width <= 0) return;
  const cv::Mat mat(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", mat, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
  std::string m =
      Json()
          .Key("timestamp")
          .Time(t)
          .Key("frame_id")
          .Str("camera")
          .Key("data")
          .Str(Base64(std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size())))
          .Key("format")
          .Str("jpeg")
          .Done();
  w_->Write(ch_->image, Ns(t), m);
}

void RunLog::DoLandmark(double t, const LandmarkFix& f) {
  const json j = {{"t_s", t},
                  {"source", ToString(f.source)},
                  {"single_circle", f.single_circle},
                  {"left_uv", {f.left_uv.x, f.left_uv.y}},
                  {"right_uv", {f.right_uv.x, f.right_uv.y}},
                  {"depth_m", f.depth_m},
                  {"range_m", f.range_m},
                  {"lone_uv", {f.lone_uv.x, f.lone_uv.y}},
                  {"lone_depth_m", f.lone_depth_m}};
  w_->Write(ch_->landmark, Ns(t), j.dump());
}

void RunLog::DoFusion(double t, const FusionStep& s) {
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
  w_->Write(ch_->fusion, Ns(t), m);
  if (s.safety_acted) {
    const json e = {
        {"timestamp", Time(t)},
        {"level", 3},
        {"name", "safety"},
        {"message", "the safety layer overrode the policy (path " + std::to_string(path) + " m)"},
        {"file", ""},
        {"line", 0}};
    w_->Write(ch_->safety, Ns(t), e.dump());
  }
}

void RunLog::DoCommand(double t, const DriveCommand& c) {
  std::string m = Json()
                      .Key("t_s")
                      .Num(t)
                      .Key("forward_mps")
                      .Num(c.forward_mps)
                      .Key("turn_radps")
                      .Num(c.turn_radps)
                      .Done();
  w_->Write(ch_->cmd, Ns(t), m);
}

void RunLog::DoEvent(double t, const std::string& level, const std::string& name,
                     const std::string& message) {
  const json e = {{"timestamp", Time(t)}, {"level", LevelCode(level)},
                  {"name", name},         {"message", message},
                  {"file", ""},           {"line", 0}};
  w_->Write(ch_->events, Ns(t), e.dump());
}

void RunLog::Post(Item job) {
  std::unique_lock<std::mutex> lock(mu_);
  if (closed_) throw InternalError("RunLog: written after Close()");
  // Backpressure, never loss: a writer that falls far behind holds the run up.
  space_.wait(lock, [&] { return pending_.size() < kMaxPending; });
  pending_.push_back(std::move(job));
  // The writer wakes by itself every 10 ms; only a long queue calls it at once (a wake-up per
  // message would cost the caller a system call each).
  if (pending_.size() == kWakeAt) ready_.notify_one();
}

void RunLog::Work() {
  std::vector<Item> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      ready_.wait_for(lock, std::chrono::milliseconds(10),
                      [&] { return pending_.size() >= kWakeAt || closed_; });
      if (pending_.empty() && closed_) return;
      batch.swap(pending_);
    }
    space_.notify_all();
    for (auto& job : batch) {
      if (error_.empty()) {
        try {
          std::visit(
              [this](auto& x) {
                using T = std::decay_t<decltype(x)>;
                if constexpr (std::is_same_v<T, PoseItem>)
                  DoPose(x.t, x.pose);
                else if constexpr (std::is_same_v<T, OdometryItem>)
                  DoOdometry(x.t, x.odometry);
                else if constexpr (std::is_same_v<T, RangeItem>)
                  DoRange(x.t, x.reading);
                else if constexpr (std::is_same_v<T, FilteredItem>)
                  DoFiltered(x.t, x.fix);
                else if constexpr (std::is_same_v<T, CommandItem>)
                  DoCommand(x.t, x.command);
                else if constexpr (std::is_same_v<T, StepItem>) {
                  DoCommand(x.t, x.command);
                  DoPose(x.t, x.pose);
                  DoOdometry(x.t, x.odometry);
                } else
                  x();
              },
              job);
        } catch (const std::exception& e) {
          error_ = e.what();  // reported by Close()
        }
      }
    }
    batch.clear();
  }
}

void RunLog::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) return;
    closed_ = true;
  }
  ready_.notify_one();
  worker_.join();
  if (!error_.empty()) throw McapError(error_);
  w_->Close();
}

void RunLog::Pose(double t, const Pose2& p) { Post(PoseItem{t, p}); }
void RunLog::Odometry(double t, const OdometryReading& o) { Post(OdometryItem{t, o}); }
void RunLog::Range(double t, const RangeReading& r) { Post(RangeItem{t, r}); }
void RunLog::Filtered(double t, const RangeFix& f) { Post(FilteredItem{t, f}); }
void RunLog::Image(double t, const ImageBgr& image) {
  if (!options_.images || image.width <= 0) return;
  Post(std::function<void()>([this, t, image] { DoImage(t, image); }));
}
void RunLog::Landmark(double t, const LandmarkFix& f) {
  Post(std::function<void()>([this, t, f] { DoLandmark(t, f); }));
}
void RunLog::Fusion(double t, const FusionStep& s) {
  Post(std::function<void()>([this, t, s] { DoFusion(t, s); }));
}
void RunLog::Command(double t, const DriveCommand& c) { Post(CommandItem{t, c}); }
void RunLog::Step(double t, const DriveCommand& c, const Pose2& p, const OdometryReading& o) {
  Post(StepItem{t, c, p, o});
}
void RunLog::Event(double t, const std::string& level, const std::string& name,
                   const std::string& message) {
  Post(
      std::function<void()>([this, t, level, name, message] { DoEvent(t, level, name, message); }));
}
const McapWriterStats& RunLog::stats() const { return w_->stats(); }

void LogRobotZero(RunOptions* opt, RunLog* log, Simulator& sim) {
  opt->on_range = [log](int i, const RangeReading& r) {
    if (i == 0) log->Range(ToSeconds(r.stamp), r);
  };
  opt->on_command = [log, &sim](int i, const DriveCommand& c) {
    if (i != 0) return;
    log->Step(ToSeconds(sim.now()), c, sim.truth(0).pose, sim.robot(0).Odometry());
  };
}

RunLogReplay ReadRunLog(const std::filesystem::path& path) {
  const McapReader r(path);
  RunLogReplay out;
  if (auto y = r.Attachment("world.yaml")) out.world_yaml = *y;
  r.ForEachMessage([&](const McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    if (topic != run_topics::kPose && topic != run_topics::kSonarRaw &&
        topic != run_topics::kSafety)
      return;
    json j;
    try {
      j = json::parse(m.data);
    } catch (const json::exception& e) {
      throw InputError(path.string() + ": " + topic + " message " + std::to_string(m.sequence) +
                       ": not JSON (" + e.what() + ")");
    }
    const double t = static_cast<double>(m.log_time_ns) / 1e9;
    try {
      if (topic == run_topics::kPose) {
        const auto& p = j.at("pose");
        const double z = p.at("orientation").at("z").get<double>(),
                     w = p.at("orientation").at("w").get<double>();
        out.poses.push_back({t,
                             {p.at("position").at("x").get<double>(),
                              p.at("position").at("y").get<double>(), 2 * std::atan2(z, w)}});
      } else if (topic == run_topics::kSonarRaw) {
        RangeReading rr;
        rr.transducer = j.at("transducer").get<int>();
        rr.range_m = j.at("range_m").get<double>();
        rr.echo = j.at("echo").get<bool>();
        out.ranges.emplace_back(t, rr);
      } else {
        ++out.safety_events;
      }
    } catch (const json::exception& e) {
      throw InputError(path.string() + ": " + topic + " message " + std::to_string(m.sequence) +
                       ": missing or wrong field (" + e.what() + ")");
    }
  });
  return out;
}

}  // namespace sv
