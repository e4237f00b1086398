#include "sonarvision/vision/cascade_detect.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace sv {

cv::Mat CascadeInput(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(g, g);
  return g;
}

std::vector<cv::Rect> DetectObjects(cv::CascadeClassifier& cascade, const cv::Mat& bgr,
                                    int min_neighbors, double scale_factor) {
  std::vector<cv::Rect> hits;
  cascade.detectMultiScale(CascadeInput(bgr), hits, scale_factor, min_neighbors);
  return hits;
}

}  // namespace sv
