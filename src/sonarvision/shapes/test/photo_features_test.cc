#include "sonarvision/shapes/photo_features.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

TEST(PhotoFeatures, APhotoIsResizedRunAndItsStagesWritten) {
  const fs::path d = fs::temp_directory_path() / "sv_photo_features";
  fs::remove_all(d);
  fs::create_directories(d);
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(230, 235, 240));
  cv::rectangle(img, cv::Rect(200, 150, 240, 180), cv::Scalar(30, 30, 30), cv::FILLED);
  cv::imwrite((d / "box.png").string(), img);
  const auto fast = MakeShapePipeline("fast", "auto", 0xffffffffULL);
  const PhotoFeatures p = PhotoShapeFeatures(*fast, (d / "box.png").string(), d / "stages");
  EXPECT_TRUE(p.resized);
  EXPECT_EQ(p.features.size(), 13u);
  EXPECT_EQ(p.stages.cells.size(), cv::Size(16, 12));
  EXPECT_TRUE(p.stages.inverted);  // the dark object
  for (const char* s : {"a_colour", "b_gray", "c_kmeans", "d_binary", "e_dilated", "f_cells"})
    EXPECT_TRUE(fs::exists(d / "stages" / (std::string("box_") + s + ".png"))) << s;
  const nlohmann::json j = ToJson(p, "fast");
  EXPECT_EQ(j["features"].get<std::vector<int>>(), p.features);
  EXPECT_EQ(j["object"], "dark");
  EXPECT_EQ(j["cells"].size(), 12u);
  EXPECT_EQ(j["cells"][0].get<std::string>().size(), 16u);
  EXPECT_TRUE(j.contains("kmeans_iterations"));
  // The OpenCV composition gives the same features and does not count iterations.
  const auto ref = MakeShapePipeline("reference", "auto", 0xffffffffULL);
  const PhotoFeatures r = PhotoShapeFeatures(*ref, (d / "box.png").string(), {});
  EXPECT_EQ(r.features, p.features);
  EXPECT_FALSE(ToJson(r, "reference").contains("kmeans_iterations"));
}

TEST(PhotoFeatures, UnknownPipelinesAndPolaritiesAreOneLine) {
  try {
    MakeShapePipeline("slow", "sideways", 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--impl: must be fast or reference, not 'slow'");
  }
  EXPECT_THROW_WITH(MakeShapePipeline("fast", "sideways", 1), InputError,
                    "--polarity: must be auto, dark or bright, not 'sideways'");
  EXPECT_NE(MakeShapePipeline("fast", "dark", 1), nullptr);
}

}  // namespace
}  // namespace sv
