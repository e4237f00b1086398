// Reading a run log back: what `log replay` draws, and Base64.
#include <cmath>
#include <nlohmann/json.hpp>

#include "sonarvision/log/cdr.h"
#include "sonarvision/log/run_log.h"

namespace sv {

using nlohmann::json;

namespace {

std::string MessageName(const std::filesystem::path& path, const McapMessageView& m) {
  return path.string() + ": " + m.channel->topic + " message " + std::to_string(m.sequence);
}

void ReadJsonMessage(const std::filesystem::path& path, const McapMessageView& m, double t,
                     RunLogReplay* out) {
  const std::string& topic = m.channel->topic;
  if (topic != run_topics::kPose && topic != run_topics::kSonarRaw && topic != run_topics::kSafety)
    return;
  json j;
  try {
    j = json::parse(m.data);
  } catch (const json::exception& e) {
    throw InputError(MessageName(path, m) + ": not JSON (" + e.what() + ")");
  }
  try {
    if (topic == run_topics::kPose) {
      const auto& p = j.at("pose");
      const double z = p.at("orientation").at("z").get<double>(),
                   w = p.at("orientation").at("w").get<double>();
      out->poses.push_back({t,
                            {p.at("position").at("x").get<double>(),
                             p.at("position").at("y").get<double>(), 2 * std::atan2(z, w)}});
    } else if (topic == run_topics::kSonarRaw) {
      RangeReading rr;
      rr.transducer = j.at("transducer").get<int>();
      rr.range_m = j.at("range_m").get<double>();
      rr.echo = j.at("echo").get<bool>();
      out->ranges.emplace_back(t, rr);
    } else {
      ++out->safety_events;
    }
  } catch (const json::exception& e) {
    throw InputError(MessageName(path, m) + ": missing or wrong field (" + e.what() + ")");
  }
}

// The ros2 profile's pose (PoseStamped), ranges (Range, frame sonar_K) and safety (/rosout).
void ReadRos2Message(const std::filesystem::path& path, const McapMessageView& m, double t,
                     double max_range_m, RunLogReplay* out) {
  const std::string& topic = m.channel->topic;
  const bool pose = topic == run_topics::kPose, rosout = topic == "/rosout";
  const bool range = topic.rfind("/sonar/range_", 0) == 0;
  if (!pose && !rosout && !range) return;
  CdrReader c(m.data, MessageName(path, m));
  if (rosout) {
    c.Time("stamp");
    c.U8("level");
    if (c.Str("name") == "safety") ++out->safety_events;
    return;
  }
  c.Time("header.stamp");
  const std::string frame = c.Str("header.frame_id");
  if (pose) {
    const double x = c.F64("position.x"), y = c.F64("position.y");
    c.F64("position.z");
    c.F64("orientation.x");
    c.F64("orientation.y");
    const double z = c.F64("orientation.z"), w = c.F64("orientation.w");
    out->poses.push_back({t, {x, y, 2 * std::atan2(z, w)}});
    return;
  }
  RangeReading rr;
  rr.transducer = std::atoi(topic.c_str() + 13);
  c.U8("radiation_type");
  c.F32("field_of_view");
  c.F32("min_range");
  const float max_range = c.F32("max_range"), r = c.F32("range");
  rr.echo = std::isfinite(r);
  rr.range_m = rr.echo ? r : (std::isfinite(max_range) ? max_range : max_range_m);
  out->ranges.emplace_back(t, rr);
}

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

RunLogReplay ReadRunLog(const std::filesystem::path& path) {
  const McapReader r(path, McapReadMode::kPrefix);
  RunLogReplay out;
  out.profile = r.info().profile;
  out.problem = r.info().problem;
  if (out.profile != "" && out.profile != "ros2")
    throw McapError(path.string() + ": offset 8: header profile '" + out.profile +
                    "': run logs are json (no profile) or ros2");
  if (auto y = r.Attachment("world.yaml")) out.world_yaml = *y;
  const bool ros2 = out.profile == "ros2";
  r.ForEachMessage([&](const McapMessageView& m) {
    const double t = static_cast<double>(m.log_time_ns) / 1e9;
    if (ros2)
      ReadRos2Message(path, m, t, 5.0, &out);
    else
      ReadJsonMessage(path, m, t, &out);
  });
  return out;
}

McapRecovery RecoverMcap(const std::filesystem::path& in, const std::filesystem::path& out) {
  const McapReader r(in, McapReadMode::kPrefix);
  McapRecovery rec;
  rec.in = r.info();
  McapWriterOptions o;
  o.profile = rec.in.profile;
  o.library = rec.in.library;
  McapWriter w(out, o);
  std::map<std::uint16_t, std::uint16_t> schemas, channels;  // theirs -> ours
  for (const McapChannelInfo& c : rec.in.channels) {
    std::uint16_t schema = 0;
    if (c.schema_id != 0) {
      auto it = schemas.find(c.schema_id);
      if (it == schemas.end())
        it = schemas
                 .emplace(c.schema_id, w.AddSchema(c.schema_name, c.schema_encoding, c.schema_data))
                 .first;
      schema = it->second;
    }
    channels[c.id] = w.AddChannel(c.topic, schema, c.message_encoding, c.metadata);
  }
  for (const McapAttachment& a : r.Attachments())
    w.Attach(a.name, a.media_type, a.data, a.log_time_ns);
  r.ForEachMessage([&](const McapMessageView& m) {
    w.Write(channels.at(m.channel->id), m.log_time_ns, m.publish_time_ns, m.data);
  });
  w.Close();
  rec.messages = w.stats().messages;
  rec.bytes = w.stats().bytes;
  return rec;
}

}  // namespace sv
