#include "sonarvision/shapes/cascade_files.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/vision/cascade_detect.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv {

namespace fs = std::filesystem;

namespace {

cv::Mat ReadGray(const fs::path& p) {
  cv::Mat g;
  cv::cvtColor(ReadImageBgr(p.string()), g, cv::COLOR_BGR2GRAY);
  return g;
}

void SavePng(const fs::path& p, const cv::Mat& m) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", m, buf)) throw InputError(p.string() + ": cannot encode");
  WriteFileAtomic(p, std::string(buf.begin(), buf.end()));
}

// out/pos/NNNNN.png for the next positive.
void SavePositive(const fs::path& out, const cv::Mat& m, SampleCounts* n) {
  char name[32];
  std::snprintf(name, sizeof name, "%05d.png", n->positives++);
  SavePng(out / "pos" / name, m);
}

// out/neg/NNNN.png for the next negative.
void SaveNegative(const fs::path& out, const cv::Mat& m, SampleCounts* n) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", n->negatives++);
  SavePng(out / "neg" / name, m);
}

void CreateSampleFolders(const fs::path& out) {
  fs::create_directories(out / "pos");
  fs::create_directories(out / "neg");
}

}  // namespace

std::vector<fs::path> ImagesIn(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a directory");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir.string() + ": no images");
  return out;
}

SampleCounts WriteRenderedSamples(const CascadeSampleConfig& config, const fs::path& out,
                                  const std::function<void(int, int)>& progress) {
  CreateSampleFolders(out);
  const CascadeSamples s = MakeCascadeSamples(config, progress);
  SampleCounts n;
  for (const cv::Mat& p : s.positives) SavePositive(out, p, &n);
  for (const cv::Mat& m : s.negatives) SaveNegative(out, m, &n);
  return n;
}

SampleCounts WriteAnnotatedSamples(const fs::path& info, const fs::path& backgrounds, int width,
                                   int height, const fs::path& out) {
  CreateSampleFolders(out);
  SampleCounts n;
  for (const auto& [img, boxes] : ReadAnnotations(info)) {
    const cv::Mat bgr = ReadImageBgr(img.string());
    for (const cv::Rect& b : boxes) {
      const cv::Mat p = PrepareSample(bgr, b, width, height);
      cv::Mat m;
      cv::flip(p, m, 1);
      SavePositive(out, p, &n);
      SavePositive(out, m, &n);
    }
  }
  for (const fs::path& p : ImagesIn(backgrounds)) {
    cv::Mat e;
    cv::equalizeHist(ReadGray(p), e);
    SaveNegative(out, e, &n);
  }
  return n;
}

TrainSummary TrainCascadeOnFolders(const CascadeTrainConfig& config, const fs::path& positives,
                                   const fs::path& negatives, const fs::path& out, bool resume,
                                   const std::function<void(int, int, std::size_t)>& on_start,
                                   const std::function<void(const StageReport&)>& on_stage) {
  std::vector<cv::Mat> pos, neg;
  for (const fs::path& p : ImagesIn(positives)) {
    cv::Mat g = ReadGray(p);
    if (g.cols != config.width || g.rows != config.height) {
      throw InputError(p.string() + ": " + std::to_string(g.cols) + "x" + std::to_string(g.rows) +
                       ", expected " + std::to_string(config.width) + "x" +
                       std::to_string(config.height));
    }
    pos.push_back(g);
  }
  for (const fs::path& p : ImagesIn(negatives)) neg.push_back(ReadGray(p));
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  CascadeTrainer t(config, pos, neg);
  if (on_start)
    on_start(static_cast<int>(pos.size()), static_cast<int>(neg.size()), t.feature_count());
  return t.Train(out, resume, on_stage);
}

cv::CascadeClassifier OpenCascade(const std::string& path) {
  cv::CascadeClassifier c;
  if (!fs::exists(path) || !c.load(path)) throw InputError(path + ": not a loadable cascade");
  return c;
}

std::vector<cv::Rect> DetectInImageFile(cv::CascadeClassifier& cascade, const std::string& path,
                                        int min_neighbors, double scale_factor,
                                        const std::string& annotate_dir) {
  const cv::Mat img = ReadImageBgr(path);
  const std::vector<cv::Rect> hits = DetectObjects(cascade, img, min_neighbors, scale_factor);
  if (!annotate_dir.empty()) {
    fs::create_directories(annotate_dir);
    cv::Mat a = img.clone();
    for (const cv::Rect& r : hits) cv::rectangle(a, r, {0, 255, 0}, 2);
    WriteImage((fs::path(annotate_dir) / (fs::path(path).stem().string() + "_det.png")).string(),
               a);
  }
  return hits;
}

}  // namespace sv
