#pragma once
// Camera frames from a V4L2 device, a video file or a folder of images, through OpenCV's
// VideoCapture, as the robot interface's FrameSource: processor A and the recognition
// pipeline take them as they take the simulator's.
//
// Specs: "v4l2:/dev/video0" (or "v4l2:0"), "file:run.avi", "dir:photos/" (images in name
// order), "live-file:run.avi" (a file read as a device is: for replays and tests),
// "mjpeg:HOST:PORT[/PATH]" (a motion-JPEG HTTP stream: network cameras, `sim serve
// --camera-port`). Files and
// folders give one frame per TakeFrame(), stamped by the injected clock then; devices are read
// by a thread as frames arrive (stamped on arrival) and TakeFrame() returns the newest, a
// frame replaced before it was taken counting as dropped.
//
// @code
//   WallClock clock;
//   auto cam = OpenCameraSource("file:approach.avi", clock);
//   while (auto f = cam->TakeFrame()) Process(f->image);
// @endcode

#include <functional>
#include <memory>
#include <string>

#include "sonarvision/core/time.h"
#include "sonarvision/robot/robot.h"

namespace sv {

class CameraSource : public FrameSource {
 public:
  /// Frames read from the source but not returned (a live device outpacing the caller).
  virtual std::uint64_t dropped() const = 0;
  /// True once a file or folder has no more frames (or a stream has ended).
  virtual bool finished() const = 0;
  /// Why a live source ended early ("" if it did not).
  virtual std::string error() const { return ""; }
};

/// Opens a source; throws InputError naming the spec when it is missing or unreadable.
std::unique_ptr<CameraSource> OpenCameraSource(const std::string& spec, const Clock& clock);

/// A camera's frames with the robot's odometry read as each is taken (a webcam knows nothing of
/// wheels), for processor A; `on_frame`, when given, sees every frame (a log). No camera (null):
/// no frames.
class CameraWithOdometry final : public FrameSource {
 public:
  CameraWithOdometry(CameraSource* camera, const OdometrySource& odometry,
                     std::function<void(const CameraFrame&)> on_frame = {})
      : camera_(camera), odometry_(odometry), on_frame_(std::move(on_frame)) {}
  std::optional<CameraFrame> TakeFrame() override {
    if (camera_ == nullptr) return std::nullopt;
    std::optional<CameraFrame> f = camera_->TakeFrame();
    if (f) {
      f->odometry = odometry_.Odometry();
      if (on_frame_) on_frame_(*f);
    }
    return f;
  }

 private:
  CameraSource* camera_;
  const OdometrySource& odometry_;
  std::function<void(const CameraFrame&)> on_frame_;
};

}  // namespace sv
