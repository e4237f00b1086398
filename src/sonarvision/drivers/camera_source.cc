#include "sonarvision/drivers/camera_source.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <vector>

#include "sonarvision/core/error.h"
#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/drivers/mjpeg.h"

namespace sv {
namespace {

ImageBgr ToImage(const cv::Mat& m, const std::string& what) {
  cv::Mat bgr;
  if (m.channels() == 3) {
    bgr = m;
  } else if (m.channels() == 1) {
    cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
  } else if (m.channels() == 4) {
    cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
  } else {
    throw InputError(what + ": unsupported image format");
  }
  if (bgr.depth() != CV_8U) throw InputError(what + ": not an 8-bit image");
  ImageBgr out(bgr.cols, bgr.rows);
  for (int y = 0; y < bgr.rows; ++y)
    std::memcpy(out.pixel(0, y), bgr.ptr(y), std::size_t(bgr.cols) * 3);
  return out;
}

class Capture final : public CameraSource {
 public:
  Capture(const std::string& spec, const Clock& clock) : spec_(spec), clock_(clock) {
    const std::string target = spec.substr(spec.find(':') + 1);
    if (!std::filesystem::exists(target)) throw InputError(spec + ": no such file");
    if (!cap_.open(target) || !cap_.isOpened())
      throw InputError(spec + ": cannot open as a camera source");
  }
  std::optional<CameraFrame> TakeFrame() override {
    if (finished_) return std::nullopt;
    cv::Mat m;
    if (!cap_.read(m) || m.empty()) {
      finished_ = true;
      return std::nullopt;
    }
    CameraFrame f;
    f.image = ToImage(m, spec_);
    f.stamp = clock_.Now();
    f.sequence = ++sequence_;
    return f;
  }
  std::uint64_t dropped() const override { return dropped_; }
  bool finished() const override { return finished_; }

 private:
  std::string spec_;
  const Clock& clock_;
  cv::VideoCapture cap_;
  bool finished_ = false;
  std::uint64_t dropped_ = 0, sequence_ = 0;
};

// The one-frame slot a live source's reader thread fills and TakeFrame() empties: a frame
// replaced before it was taken counts as dropped; the reader marks the end (with a reason).
class FrameSlot {
 public:
  void Put(ImageBgr image, TimePoint stamp) {
    std::lock_guard<std::mutex> lock(mu_);
    if (full_) ++dropped_;
    slot_ = std::move(image);
    stamp_ = stamp;
    full_ = true;
    ++put_;
  }
  void Drop() {
    std::lock_guard<std::mutex> lock(mu_);
    ++dropped_;
  }
  void End(std::string error) {
    std::lock_guard<std::mutex> lock(mu_);
    ended_ = true;
    error_ = std::move(error);
  }
  std::optional<CameraFrame> Take() {
    std::lock_guard<std::mutex> lock(mu_);
    if (!full_) return std::nullopt;
    full_ = false;
    CameraFrame f;
    f.image = std::move(slot_);
    f.stamp = stamp_;
    f.sequence = ++sequence_;
    return f;
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return dropped_;
  }
  bool finished() const {
    std::lock_guard<std::mutex> lock(mu_);
    return ended_ && !full_;
  }
  std::string error() const {
    std::lock_guard<std::mutex> lock(mu_);
    return error_;
  }
  std::uint64_t put() const {
    std::lock_guard<std::mutex> lock(mu_);
    return put_;
  }

 private:
  mutable std::mutex mu_;
  ImageBgr slot_;
  TimePoint stamp_{};
  bool full_ = false, ended_ = false;
  std::uint64_t dropped_ = 0, put_ = 0, sequence_ = 0;
  std::string error_;
};

// A live source: a thread reads frames from a device (or a file read as one) as they come.
class LiveCapture final : public CameraSource {
 public:
  LiveCapture(const std::string& spec, const Clock& clock) : spec_(spec), clock_(clock) {
    const std::string target = spec.substr(spec.find(':') + 1);
    bool opened = false;
    if (spec.rfind("live-file:", 0) == 0) {
      if (!std::filesystem::exists(target)) throw InputError(spec + ": no such file");
      opened = cap_.open(target);
    } else {
      const bool index = !target.empty() && std::all_of(target.begin(), target.end(), ::isdigit);
      opened = index ? cap_.open(std::stoi(target), cv::CAP_V4L2) : cap_.open(target, cv::CAP_V4L2);
    }
    if (!opened || !cap_.isOpened()) throw InputError(spec + ": cannot open as a camera source");
    reader_ = std::thread([this] { Loop(); });
  }
  ~LiveCapture() override {
    stop_ = true;
    reader_.join();
  }
  std::optional<CameraFrame> TakeFrame() override { return slot_.Take(); }
  std::uint64_t dropped() const override { return slot_.dropped(); }
  bool finished() const override { return slot_.finished(); }
  /// Frames the reader thread has read so far.
  std::uint64_t read() const { return slot_.put(); }

 private:
  void Loop() {
    cv::Mat m;
    int failures = 0;
    while (!stop_) {
      if (!cap_.read(m) || m.empty()) {
        if (++failures > 50) {
          slot_.End("");
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      failures = 0;
      slot_.Put(ToImage(m, spec_), clock_.Now());
    }
  }
  std::string spec_;
  const Clock& clock_;
  cv::VideoCapture cap_;
  FrameSlot slot_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

// A motion-JPEG stream over HTTP ("mjpeg:HOST:PORT[/PATH]"): a thread reads parts as they
// come, like a device. A bad stream, or one that sends no part for 1.5 s, ends the source
// (finished(), with the reason in error()); an undecodable part is counted as dropped.
class MjpegCapture final : public CameraSource {
 public:
  MjpegCapture(const std::string& spec, const Clock& clock) : spec_(spec), clock_(clock) {
    std::string rest = spec.substr(6);
    std::string path = "/";
    if (const auto slash = rest.find('/'); slash != std::string::npos) {
      path = rest.substr(slash);
      rest = rest.substr(0, slash);
    }
    const auto colon = rest.rfind(':');
    int port = -1;
    if (colon != std::string::npos) {
      try {
        port = std::stoi(rest.substr(colon + 1));
      } catch (const std::exception&) {
        port = -1;
      }
    }
    if (colon == std::string::npos || port <= 0 || port > 65535)
      throw InputError("--camera: expected mjpeg:HOST:PORT[/PATH], got '" + spec + "'");
    try {
      link_ = ConnectTcp(rest.substr(0, colon), port, std::chrono::milliseconds(3000));
      const std::string get = "GET " + path + " HTTP/1.0\r\nUser-Agent: sonarvision\r\n\r\n";
      link_->Write(std::vector<std::uint8_t>(get.begin(), get.end()));
    } catch (const IoError& e) {
      throw InputError(spec + ": " + e.what());
    }
    reader_ = std::thread([this] { Loop(); });
  }
  ~MjpegCapture() override {
    stop_ = true;
    reader_.join();
  }
  std::optional<CameraFrame> TakeFrame() override { return slot_.Take(); }
  std::uint64_t dropped() const override { return slot_.dropped(); }
  bool finished() const override { return slot_.finished(); }
  std::string error() const override { return slot_.error(); }

 private:
  // A stream that stays connected but sends no part this long has stalled: the source ends.
  static constexpr std::chrono::milliseconds kStallTimeout{1500};

  void Loop() {
    MultipartReader parts;
    std::string error;
    auto last_part = std::chrono::steady_clock::now();
    try {
      while (!stop_) {
        parts.Feed(link_->Read(65536, std::chrono::milliseconds(20)));
        const auto now = std::chrono::steady_clock::now();
        if (now - last_part > kStallTimeout) {
          char secs[16];
          std::snprintf(secs, sizeof secs, "%.2f",
                        std::chrono::duration<double>(now - last_part).count());
          throw IoError(std::string("no frame for ") + secs + " s (the camera stream stalled)");
        }
        while (auto part = parts.Next()) {
          last_part = now;
          const cv::Mat m = cv::imdecode(part->body, cv::IMREAD_COLOR);
          if (m.empty()) {
            slot_.Drop();
          } else {
            slot_.Put(ToImage(m, spec_), clock_.Now());
          }
        }
      }
    } catch (const std::exception& e) {
      error = spec_ + ": " + e.what();
    }
    slot_.End(error);
  }
  std::string spec_;
  const Clock& clock_;
  std::unique_ptr<ByteStream> link_;
  std::atomic<bool> stop_{false};
  FrameSlot slot_;
  std::thread reader_;
};

class Folder final : public CameraSource {
 public:
  Folder(const std::string& spec, const Clock& clock) : spec_(spec), clock_(clock) {
    const std::filesystem::path dir = spec.substr(4);
    if (!std::filesystem::is_directory(dir)) throw InputError(spec + ": not a directory");
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm")
        files_.push_back(e.path());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw InputError(spec + ": no images in the folder");
  }
  std::optional<CameraFrame> TakeFrame() override {
    if (next_ >= files_.size()) return std::nullopt;
    const std::filesystem::path p = files_[next_++];
    const cv::Mat m = cv::imread(p.string(), cv::IMREAD_COLOR);
    if (m.empty()) throw InputError(p.string() + ": not a readable image");
    CameraFrame f;
    f.image = ToImage(m, p.string());
    f.stamp = clock_.Now();
    f.sequence = next_;
    return f;
  }
  std::uint64_t dropped() const override { return 0; }
  bool finished() const override { return next_ >= files_.size(); }

 private:
  std::string spec_;
  const Clock& clock_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<CameraSource> OpenCameraSource(const std::string& spec, const Clock& clock) {
  if (spec.rfind("v4l2:", 0) == 0 || spec.rfind("live-file:", 0) == 0)
    return std::make_unique<LiveCapture>(spec, clock);
  if (spec.rfind("file:", 0) == 0) return std::make_unique<Capture>(spec, clock);
  if (spec.rfind("mjpeg:", 0) == 0) return std::make_unique<MjpegCapture>(spec, clock);
  if (spec.rfind("dir:", 0) == 0) return std::make_unique<Folder>(spec, clock);
  throw InputError(
      "--camera: expected v4l2:DEVICE, file:VIDEO, live-file:VIDEO, dir:FOLDER or mjpeg:HOST:PORT, "
      "got '" +
      spec + "'");
}

}  // namespace sv
