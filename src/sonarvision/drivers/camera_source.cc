#include "sonarvision/drivers/camera_source.h"

#include <algorithm>
#include <atomic>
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

// A live source: a thread reads frames as they come into a one-frame slot; TakeFrame() takes
// the newest, and a frame overwritten before it was taken counts as dropped.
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
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    reader_.join();
  }
  std::optional<CameraFrame> TakeFrame() override {
    std::lock_guard<std::mutex> lock(mu_);
    if (!full_) return std::nullopt;
    full_ = false;
    CameraFrame f;
    f.image = ToImage(slot_, spec_);
    f.stamp = stamp_;
    f.sequence = ++sequence_;
    return f;
  }
  std::uint64_t dropped() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return dropped_;
  }
  bool finished() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return ended_ && !full_;
  }
  /// Frames the reader thread has read so far.
  std::uint64_t read() const {
    std::lock_guard<std::mutex> lock(mu_);
    return read_;
  }

 private:
  void Loop() {
    cv::Mat m;
    int failures = 0;
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (stop_) return;
      }
      if (!cap_.read(m) || m.empty()) {
        if (++failures > 50) {
          std::lock_guard<std::mutex> lock(mu_);
          ended_ = true;
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      failures = 0;
      const TimePoint t = clock_.Now();
      std::lock_guard<std::mutex> lock(mu_);
      if (full_) ++dropped_;
      slot_ = m.clone();
      stamp_ = t;
      full_ = true;
      ++read_;
    }
  }
  std::string spec_;
  const Clock& clock_;
  cv::VideoCapture cap_;
  mutable std::mutex mu_;
  cv::Mat slot_;
  TimePoint stamp_{};
  bool full_ = false, stop_ = false, ended_ = false;
  std::uint64_t dropped_ = 0, read_ = 0, sequence_ = 0;
  std::thread reader_;
};

// A motion-JPEG stream over HTTP ("mjpeg:HOST:PORT[/PATH]"): a thread reads parts as they
// come into a one-frame slot, like a device. A bad stream ends the source (finished(), with
// the reason in error()); an undecodable part is counted as dropped.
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
  std::optional<CameraFrame> TakeFrame() override {
    std::lock_guard<std::mutex> lock(mu_);
    if (!full_) return std::nullopt;
    full_ = false;
    CameraFrame f;
    f.image = std::move(slot_);
    f.stamp = stamp_;
    f.sequence = ++sequence_;
    return f;
  }
  std::uint64_t dropped() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return dropped_;
  }
  bool finished() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return ended_ && !full_;
  }
  std::string error() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return error_;
  }

 private:
  void Loop() {
    MultipartReader parts;
    try {
      while (!stop_) {
        parts.Feed(link_->Read(65536, std::chrono::milliseconds(20)));
        while (auto part = parts.Next()) {
          const cv::Mat m = cv::imdecode(part->body, cv::IMREAD_COLOR);
          const TimePoint t = clock_.Now();
          std::lock_guard<std::mutex> lock(mu_);
          if (m.empty()) {
            ++dropped_;
            continue;
          }
          if (full_) ++dropped_;
          slot_ = ToImage(m, spec_);
          stamp_ = t;
          full_ = true;
        }
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu_);
      error_ = spec_ + ": " + e.what();
    }
    std::lock_guard<std::mutex> lock(mu_);
    ended_ = true;
  }
  std::string spec_;
  const Clock& clock_;
  std::unique_ptr<ByteStream> link_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mu_;
  ImageBgr slot_;
  TimePoint stamp_{};
  bool full_ = false, ended_ = false;
  std::uint64_t dropped_ = 0, sequence_ = 0;
  std::string error_;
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
