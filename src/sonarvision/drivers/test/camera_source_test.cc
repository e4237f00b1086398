#include "sonarvision/drivers/camera_source.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

cv::Mat Frame(int k) {
  cv::Mat m(240, 320, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::circle(m, {40 + 20 * k, 120}, 15, cv::Scalar(255, 0, 0), cv::FILLED);
  return m;
}

TEST(CameraSource, VideoFileFramesInOrderWithStamps) {
  const fs::path dir = fs::temp_directory_path() / "sv_camera_video";
  fs::create_directories(dir);
  const fs::path video = dir / "clip.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, {320, 240});
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 10; ++k) w.write(Frame(k));
  }
  SimulatedClock clock;
  auto cam = OpenCameraSource("file:" + video.string(), clock);
  int n = 0;
  while (auto f = cam->TakeFrame()) {
    EXPECT_EQ(f->image.width, 320);
    EXPECT_EQ(f->sequence, static_cast<std::uint64_t>(n + 1));
    EXPECT_EQ(f->stamp, clock.Now());
    // The blue disc moved 20 px per frame: find it.
    const std::uint8_t* px = f->image.pixel(40 + 20 * n, 120);
    EXPECT_GT(px[0], 200);
    EXPECT_LT(px[2], 60);
    clock.Advance(std::chrono::milliseconds(66));
    ++n;
  }
  EXPECT_EQ(n, 10);
  EXPECT_TRUE(cam->finished());
  EXPECT_EQ(cam->dropped(), 0u);
}

TEST(CameraSource, ALiveSourceKeepsTheNewestAndCountsTheRest) {
  const fs::path dir = fs::temp_directory_path() / "sv_camera_live";
  fs::create_directories(dir);
  const fs::path video = dir / "clip.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, {320, 240});
    for (int k = 0; k < 60; ++k) w.write(Frame(k % 12));
  }
  WallClock clock;
  auto cam = OpenCameraSource("live-file:" + video.string(), clock);
  // A slow consumer: the reader outpaces it.
  std::uint64_t taken = 0;
  for (int i = 0; i < 400 && !cam->finished(); ++i) {
    if (cam->TakeFrame()) ++taken;
    std::this_thread::sleep_for(std::chrono::milliseconds(i % 10 == 0 ? 5 : 0));
  }
  while (!cam->finished()) {
    if (cam->TakeFrame()) ++taken;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_GT(taken, 0u);
  EXPECT_EQ(taken + cam->dropped(), 60u);  // every frame either taken or counted
}

TEST(CameraSource, FolderOfImagesAndClearErrors) {
  const fs::path dir = fs::temp_directory_path() / "sv_camera_dir";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 0; k < 3; ++k)
    cv::imwrite((dir / ("f" + std::to_string(k) + ".png")).string(), Frame(k));
  SimulatedClock clock;
  auto cam = OpenCameraSource("dir:" + dir.string(), clock);
  int n = 0;
  while (auto f = cam->TakeFrame()) ++n;
  EXPECT_EQ(n, 3);
  std::ofstream(dir / "z.png") << "not a png";
  auto bad = OpenCameraSource("dir:" + dir.string(), clock);
  for (int k = 0; k < 3; ++k) bad->TakeFrame();
  try {
    bad->TakeFrame();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("z.png: not a readable image"), std::string::npos);
  }
  EXPECT_THROW_WITH(OpenCameraSource("file:/no/such.avi", clock), InputError,
                    "file:/no/such.avi: no such file");
  EXPECT_THROW_WITH(OpenCameraSource("dir:/no/such/dir", clock), InputError,
                    "dir:/no/such/dir: not a directory");
  EXPECT_THROW_WITH(OpenCameraSource("rtsp://x", clock), InputError, "--camera: expected");
  EXPECT_THROW_WITH(OpenCameraSource("rtsp://x", clock), InputError, "got 'rtsp://x'");
  EXPECT_THROW_WITH(OpenCameraSource("v4l2:/dev/no-such-video", clock), InputError,
                    "v4l2:/dev/no-such-video: cannot open as a camera source");
}

}  // namespace
}  // namespace sv
