#pragma once
// The shape pipeline on photo files (`sonarvision shapes features`): each image read, resized
// to 320 x 240 (INTER_AREA) when it is not that size, run through a pipeline, and its 13 image
// features; optionally every stage written as PNG (the paper's Fig. 4 a-f).
//
// @code
//   const FastShapePipeline pipe;
//   const PhotoFeatures p = PhotoShapeFeatures(pipe, "photo.jpg", "stages");
//   std::cout << ToJson(p, "fast").dump(2);
// @endcode

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sonarvision/vision/shape_pipeline.h"

namespace sv {

/// The default pipeline with the given polarity and k-means seed, of `impl`: "fast"
/// (FastShapePipeline) or "reference" (ReferenceShapePipeline). InputError naming --impl or
/// --polarity (auto, dark or bright), in that order, when one is unknown.
std::unique_ptr<ShapePipeline> MakeShapePipeline(const std::string& impl,
                                                 const std::string& polarity,
                                                 std::uint64_t kmeans_seed);

struct PhotoFeatures {
  std::string image;          ///< the file
  bool resized = false;       ///< it was not 320 x 240
  ShapeStages stages;         ///< of the (resized) frame
  std::vector<int> features;  ///< ImageShapeFeatures of the cells
};

/// Runs `pipe` on the image file; with `stages_dir`, writes its stages there
/// (WriteShapeStages, named after the file's stem).
PhotoFeatures PhotoShapeFeatures(const ShapePipeline& pipe, const std::string& path,
                                 const std::filesystem::path& stages_dir);

/// Fig. 4 a-f of one frame as dir/STEM_a_colour.png .. STEM_f_cells.png (the cells 20 times
/// enlarged).
void WriteShapeStages(const std::filesystem::path& dir, const std::string& stem,
                      const cv::Mat& frame, const ShapeStages& stages);

/// {image, impl, resized, features, kmeans_centres, threshold, object (dark|bright), cells (rows
/// of '0'/'1'), kmeans_iterations when the pipeline counts them}.
nlohmann::json ToJson(const PhotoFeatures& p, const std::string& impl);

}  // namespace sv
