#pragma once
// A small owned 8-bit BGR image (the layout of OpenCV's CV_8UC3), so that modules can pass
// frames without depending on OpenCV; vision wraps it in a cv::Mat without copying.

#include <cstdint>
#include <vector>

namespace sv {

struct ImageBgr {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  ///< row-major, 3 bytes per pixel, no padding

  ImageBgr() = default;
  ImageBgr(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* pixel(int x, int y) {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
  const std::uint8_t* pixel(int x, int y) const {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
  bool empty() const { return width <= 0 || height <= 0; }
};

}  // namespace sv
