#pragma once
// The object detector's files (`sonarvision cascade samples|train|detect`): sample folders of
// PNGs (pos/ the positives, neg/ the backgrounds) written from rendered arenas or from
// annotated photos and read back for training, and detection in image files.
//
// @code
//   SampleCounts n = WriteRenderedSamples(CascadeSampleConfig{}, "samples", {});
//   TrainCascadeOnFolders(CascadeTrainConfig{}, "samples/pos", "samples/neg", "c.xml", false,
//                         {}, {});
//   cv::CascadeClassifier c = OpenCascade("c.xml");
//   std::vector<cv::Rect> boxes = DetectInImageFile(c, "photo.png", 3, 1.1, "annotated");
// @endcode

#include <cstddef>
#include <filesystem>
#include <functional>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "sonarvision/shapes/cascade_samples.h"
#include "sonarvision/vision/cascade.h"

namespace sv {

/// The images (.png, .jpg, .jpeg, .bmp) of a folder, sorted; InputError when it is not a
/// folder or holds none.
std::vector<std::filesystem::path> ImagesIn(const std::filesystem::path& dir);

struct SampleCounts {
  int positives = 0, negatives = 0;
};

/// MakeCascadeSamples, written as out/pos/NNNNN.png and out/neg/NNNN.png.
SampleCounts WriteRenderedSamples(const CascadeSampleConfig& config,
                                  const std::filesystem::path& out,
                                  const std::function<void(int done, int total)>& progress);

/// Every box of an OpenCV info file (ReadAnnotations) as a width x height sample and its
/// mirror image, into out/pos/; every image of `backgrounds` grey and equalised, into out/neg/.
SampleCounts WriteAnnotatedSamples(const std::filesystem::path& info,
                                   const std::filesystem::path& backgrounds, int width, int height,
                                   const std::filesystem::path& out);

/// Trains a cascade on the images of two folders (the positives exactly the config's window;
/// InputError naming the first that is not) and writes `out` as CascadeTrainer::Train does.
/// `on_start` hears the sample and feature counts before the first stage.
TrainSummary TrainCascadeOnFolders(
    const CascadeTrainConfig& config, const std::filesystem::path& positives,
    const std::filesystem::path& negatives, const std::filesystem::path& out, bool resume,
    const std::function<void(int positives, int negatives, std::size_t features)>& on_start,
    const std::function<void(const StageReport&)>& on_stage);

/// A cascade for detection; InputError "PATH: not a loadable cascade" otherwise.
cv::CascadeClassifier OpenCascade(const std::string& path);

/// The detections (DetectObjects) in an image file; with `annotate_dir`, also the image with
/// the boxes drawn, as annotate_dir/STEM_det.png.
std::vector<cv::Rect> DetectInImageFile(cv::CascadeClassifier& cascade, const std::string& path,
                                        int min_neighbors, double scale_factor,
                                        const std::string& annotate_dir);

}  // namespace sv
