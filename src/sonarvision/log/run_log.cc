#include "sonarvision/log/run_log.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <type_traits>

namespace sv {

/// The encoder's channel indexes to the file's channel ids.
class RunLog::Sink final : public MessageSink {
 public:
  Sink(McapWriter* w, MessageSink* also) : w_(w), also_(also) {}
  void Put(std::size_t channel, std::uint64_t log_time_ns, std::string_view data) override {
    if (w_) w_->Write(ids_[channel], log_time_ns, data);
    if (also_) also_->Put(channel, log_time_ns, data);
  }
  void Flush() override {
    if (also_) also_->Flush();
  }
  /// Adds the encoder's channels to the file, sharing a schema between channels that have the
  /// same one.
  void AddChannels(const std::vector<ChannelSpec>& channels) {
    if (!w_) return;
    std::vector<std::pair<const ChannelSpec*, std::uint16_t>> schemas;
    for (const ChannelSpec& c : channels) {
      std::uint16_t schema = 0;
      for (const auto& [s, id] : schemas)
        if (s->schema_name == c.schema_name && s->schema_encoding == c.schema_encoding &&
            s->schema == c.schema)
          schema = id;
      if (schema == 0) {
        schema = w_->AddSchema(c.schema_name, c.schema_encoding, c.schema);
        schemas.emplace_back(&c, schema);
      }
      ids_.push_back(w_->AddChannel(c.topic, schema, c.message_encoding, c.metadata));
    }
  }

 private:
  McapWriter* w_;  // null: no file
  MessageSink* also_;
  std::vector<std::uint16_t> ids_;
};

RunLog::RunLog(const std::filesystem::path& path, const RunLogScene& scene,
               const std::string& world_yaml, RunLogOptions options)
    : options_(std::move(options)) {
  McapWriterOptions o;
  o.profile = McapProfileName(options_.profile);
  o.compression = options_.compression;
  o.zstd_level = options_.zstd_level;
  o.chunk_size = options_.chunk_bytes;
  o.in_place = true;
  if (!path.empty()) w_ = std::make_unique<McapWriter>(path, o);  // a bad path throws here
  sink_ = std::make_unique<Sink>(w_.get(), options_.also);
  // The encoder, the file's schemas, channels and world, and the first messages (the world's
  // scene, the static transforms) are made on the writer's thread too: opening costs the
  // caller the file's creation alone. A failure there is Close()'s to report.
  worker_ = std::thread([this, scene, yaml = world_yaml] {
    try {
      RunEncoderOptions eo;
      eo.pose_frame = options_.pose_frame;
      enc_ = MakeRunEncoder(options_.profile, scene, eo);
      sink_->AddChannels(enc_->channels());
      if (w_ && !yaml.empty()) w_->Attach("world.yaml", "application/yaml", yaml, 0);
      enc_->Start(*sink_);
      sink_->Flush();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    Work();
  });
}

RunLog::~RunLog() {
  // Not closed (an exception unwinding the run): the writer writes what is queued, and the
  // file keeps it as completed chunks, without the summary (`log recover` adds it).
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  ready_.notify_one();
  space_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void RunLog::DoPose(double t, const Pose2& p) { enc_->Pose(t, p, *sink_); }
void RunLog::DoOdometry(double t, const OdometryReading& o) { enc_->Odometry(t, o, *sink_); }
void RunLog::DoRange(double t, const RangeReading& r) { enc_->Range(t, r, *sink_); }
void RunLog::DoFiltered(double t, const RangeFix& f) { enc_->Filtered(t, f, *sink_); }
void RunLog::DoLandmark(double t, const LandmarkFix& f) { enc_->Landmark(t, f, *sink_); }
void RunLog::DoFusion(double t, const FusionStep& s) { enc_->Fusion(t, s, *sink_); }
void RunLog::DoCommand(double t, const DriveCommand& c) { enc_->Command(t, c, *sink_); }
void RunLog::DoEvent(double t, const std::string& level, const std::string& name,
                     const std::string& message) {
  enc_->Event(t, ParseLogLevel(level), name, message, *sink_);
}

void RunLog::DoImage(double t, const ImageBgr& img) {
  if (!options_.images || img.width <= 0) return;
  const cv::Mat mat(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", mat, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
  enc_->Jpeg(t, std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size()), *sink_);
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
  auto chunk_opened = std::chrono::steady_clock::now();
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
                else if constexpr (std::is_same_v<T, FusionItem>)
                  DoFusion(x.t, x.step);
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
    sink_->Flush();  // one hand-over of the batch to the live view
    // A slow run's chunk closes after chunk_max_s of wall time, so that a kill loses little.
    const auto now = std::chrono::steady_clock::now();
    if (w_ && error_.empty() &&
        std::chrono::duration<double>(now - chunk_opened).count() >= options_.chunk_max_s) {
      try {
        w_->FinishChunk();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
      chunk_opened = now;
    }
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
  if (w_) w_->Close();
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
void RunLog::Fusion(double t, const FusionStep& s) { Post(FusionItem{t, s}); }
void RunLog::Command(double t, const DriveCommand& c) { Post(CommandItem{t, c}); }
void RunLog::Step(double t, const DriveCommand& c, const Pose2& p, const OdometryReading& o) {
  Post(StepItem{t, c, p, o});
}
void RunLog::Event(double t, const std::string& level, const std::string& name,
                   const std::string& message) {
  Post(
      std::function<void()>([this, t, level, name, message] { DoEvent(t, level, name, message); }));
}
const McapWriterStats& RunLog::stats() const {
  static const McapWriterStats kNone;
  return w_ ? w_->stats() : kNone;
}

}  // namespace sv
