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

}  // namespace sv
