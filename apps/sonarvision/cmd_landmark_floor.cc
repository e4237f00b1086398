// `sonarvision landmark floor`: processor A's visual sonar on image files (vision/floor_scan.h).

#include <array>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/nav/landmark_eval.h"
#include "sonarvision/vision/floor_scan.h"
#include "sonarvision/vision/landmark_detector.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {

void AddFloorCommand(CLI::App* lm, Action* action) {
  struct FloorArgs {
    std::vector<std::string> images;
    bool json = false;
    std::string annotate;
    double camera_height_m = 0.40;
    double focal_px = 0;
    FloorScanConfig scan;
  };
  auto fa = std::make_shared<FloorArgs>();
  CLI::App* fl = lm->add_subcommand(
      "floor",
      "Processor A's visual sonar: the feet of walls, jambs and pillars on the floor, "
      "with their distances (a level camera)");
  fl->add_option("images", fa->images, "Image files (PNG, JPEG, ...)")->required();
  fl->add_flag("--json", fa->json, "Print one JSON object per image (an array)");
  fl->add_option("--annotate", fa->annotate,
                 "Write the image with the feet drawn (one image: this file; several: a "
                 "directory)");
  fl->add_option("--camera-height", fa->camera_height_m, "Camera height above the floor (m)")
      ->capture_default_str();
  fl->add_option("--focal-px", fa->focal_px,
                 "Focal length in pixels (default: the simulator camera's, scaled to the image "
                 "width)");
  fl->add_option("--floor-bgr", fa->scan.floor_bgr, "The floor's colour, B G R (0-255 each)")
      ->capture_default_str();
  fl->add_option("--tolerance", fa->scan.tolerance,
                 "Grey levels either side of the floor's shaded colour")
      ->capture_default_str();
  fl->add_option("--max-range", fa->scan.max_range_m, "Farthest foot reported (m)")
      ->capture_default_str();
  fl->callback([=] {
    *action = [=] {
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& path : fa->images) {
        const cv::Mat img = ReadImageBgr(path);
        const CameraConfig cc;
        const double f = fa->focal_px > 0 ? fa->focal_px : cc.focal_px() * img.cols / cc.width;
        const CameraIntrinsics k{f, img.cols / 2.0, img.rows / 2.0};
        const FloorScan scan = ScanFloor(img, fa->scan, k, fa->camera_height_m);
        // The colour of the bottom rows' middle third: the floor, when nothing stands near.
        const int rows = std::min(8, img.rows), w3 = std::max(1, img.cols / 3);
        const cv::Scalar bottom =
            cv::mean(img(cv::Rect((img.cols - w3) / 2, img.rows - rows, w3, rows)));
        const std::array<int, 3> bottom_bgr{static_cast<int>(std::lround(bottom[0])),
                                            static_cast<int>(std::lround(bottom[1])),
                                            static_cast<int>(std::lround(bottom[2]))};
        nlohmann::json pts = nlohmann::json::array();
        for (const Vec2& p : scan.points_m) pts.push_back({{"depth_m", p.x}, {"left_m", p.y}});
        all.push_back({{"image", path},
                       {"feet", pts},
                       {"near_columns", scan.near_columns},
                       {"bottom_bgr", bottom_bgr},
                       {"near_depth_m", scan.near_depth_m},
                       {"far_depth_m", scan.far_depth_m}});
        if (!fa->annotate.empty()) {
          std::filesystem::path out = fa->annotate;
          if (fa->images.size() > 1) {
            std::filesystem::create_directories(out);
            out /= std::filesystem::path(path).stem().string() + "_floor.png";
          }
          WriteImage(out.string(), AnnotateFloorScan(img, scan, k, fa->camera_height_m));
        }
        if (!fa->json) {
          double nearest = 0;
          for (const Vec2& p : scan.points_m)
            if (nearest == 0 || p.x < nearest) nearest = p.x;
          std::cout << path << ": " << scan.points_m.size() << " feet";
          if (!scan.points_m.empty()) std::cout << ", the nearest " << nearest << " m ahead";
          std::cout << "; " << scan.near_columns << " columns with something nearer than "
                    << scan.near_depth_m << " m; the bottom rows' colour (B G R) " << bottom_bgr[0]
                    << " " << bottom_bgr[1] << " " << bottom_bgr[2] << "\n";
        }
      }
      if (fa->json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
