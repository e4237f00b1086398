#include "sonarvision/shapes/cascade_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/vision/cascade_detect.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A photo with a dark box on a lit floor.
cv::Mat Photo(int shade) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(180, 190, 200));
  cv::rectangle(img, cv::Rect(40, 30, 64, 48), cv::Scalar(shade, shade, shade), cv::FILLED);
  cv::randu(img(cv::Rect(0, 100, 160, 20)), 0, 255);
  return img;
}

TEST(CascadeFiles, AnnotatedPhotosGiveMirroredSamplesAndEqualisedBackgrounds) {
  const fs::path d = FreshDir("sv_cascade_files");
  fs::create_directories(d / "photos");
  fs::create_directories(d / "bg");
  cv::imwrite((d / "photos" / "a.png").string(), Photo(30));
  cv::imwrite((d / "photos" / "b.png").string(), Photo(60));
  std::ofstream(d / "photos" / "info.txt")
      << "a.png 1 40 30 64 48\nb.png 2 40 30 64 48 0 0 32 24\n";
  for (int i = 0; i < 3; ++i)
    cv::imwrite((d / "bg" / (std::to_string(i) + ".png")).string(), Photo(i * 50));
  const SampleCounts n =
      WriteAnnotatedSamples(d / "photos" / "info.txt", d / "bg", 32, 24, d / "out");
  EXPECT_EQ(n.positives, 6);
  EXPECT_EQ(n.negatives, 3);
  const auto pos = ImagesIn(d / "out" / "pos");
  ASSERT_EQ(pos.size(), 6u);
  EXPECT_EQ(pos[0].filename(), "00000.png");
  EXPECT_EQ(ImagesIn(d / "out" / "neg")[2].filename(), "0002.png");
  // The second sample is the first mirrored.
  const cv::Mat a = cv::imread(pos[0].string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(pos[1].string(), cv::IMREAD_GRAYSCALE);
  cv::Mat flipped;
  cv::flip(a, flipped, 1);
  ASSERT_EQ(a.size(), cv::Size(32, 24));
  EXPECT_EQ(cv::countNonZero(flipped != b), 0);
}

TEST(CascadeFiles, FoldersWithoutImagesAndWrongSizesAreOneLine) {
  const fs::path d = FreshDir("sv_cascade_files_bad");
  EXPECT_THROW_WITH(ImagesIn(d / "missing"), InputError, "missing: not a directory");
  EXPECT_THROW_WITH(ImagesIn(d), InputError, "sv_cascade_files_bad: no images");
  fs::create_directories(d / "pos");
  cv::imwrite((d / "pos" / "x.png").string(), Photo(0));  // 160 x 120, not the window
  try {
    TrainCascadeOnFolders(CascadeTrainConfig{}, d / "pos", d / "pos", d / "c.xml", false, {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png: 160x120, expected 32x24"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW_WITH(OpenCascade((d / "none.xml").string()), InputError,
                    "none.xml: not a loadable cascade");
}

TEST(CascadeFiles, DetectionInAFileIsTheDetectorsAndCanBeDrawn) {
  const fs::path d = FreshDir("sv_cascade_files_detect");
  cv::CascadeClassifier c = OpenCascade((DataDir() / "cascades" / "shapes.xml").string());
  const cv::Mat img = Photo(20);
  cv::imwrite((d / "p.png").string(), img);
  const auto hits = DetectInImageFile(c, (d / "p.png").string(), 3, 1.1, (d / "ann").string());
  EXPECT_EQ(hits.size(), DetectObjects(c, img, 3, 1.1).size());
  EXPECT_TRUE(fs::exists(d / "ann" / "p_det.png"));
}

}  // namespace
}  // namespace sv
