#pragma once
// Running a trained Haar cascade (vision/cascade.h) on a colour frame the way its samples were
// made: the frame grey and histogram-equalised, then cv::CascadeClassifier::detectMultiScale.
//
// @code
//   cv::CascadeClassifier c("cascade.xml");
//   std::vector<cv::Rect> boxes = DetectObjects(c, bgr, /*min_neighbors=*/3, /*scale=*/1.1);
// @endcode

#include <opencv2/core.hpp>
#include <vector>

namespace cv {
class CascadeClassifier;
}

namespace sv {

/// The detector's input of a BGR frame: grey (cv::COLOR_BGR2GRAY), then cv::equalizeHist.
cv::Mat CascadeInput(const cv::Mat& bgr);

/// The grouped detections of `cascade` in a BGR frame (detectMultiScale with the given
/// scale factor and minNeighbors).
std::vector<cv::Rect> DetectObjects(cv::CascadeClassifier& cascade, const cv::Mat& bgr,
                                    int min_neighbors, double scale_factor);

}  // namespace sv
