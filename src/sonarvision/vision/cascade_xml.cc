#include "sonarvision/vision/cascade_xml.h"

#include <algorithm>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

// The features the stumps use, in index order.
std::vector<int> UsedFeatures(const std::vector<CascadeStage>& stages) {
  std::vector<int> used;
  for (const CascadeStage& st : stages)
    for (const CascadeStump& t : st.stumps) used.push_back(t.feature);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  return used;
}

void WriteParams(cv::FileStorage& fs, const CascadeTrainConfig& cfg) {
  fs << "stageType"
     << "BOOST"
     << "featureType"
     << "HAAR";
  fs << "height" << cfg.height << "width" << cfg.width;
  fs << "stageParams"
     << "{"
     << "boostType"
     << "GAB"
     << "minHitRate" << cfg.min_hit_rate << "maxFalseAlarm" << cfg.max_false_alarm
     << "weightTrimRate" << cfg.weight_trim_rate << "maxDepth" << 1 << "maxWeakCount"
     << cfg.max_weak_count << "}";
  fs << "featureParams"
     << "{"
     << "maxCatCount" << 0 << "featSize" << 1 << "mode" << (cfg.extended ? "ALL" : "BASIC") << "}";
}

void WriteStages(cv::FileStorage& fs, const std::vector<CascadeStage>& stages,
                 const std::vector<int>& used) {
  auto index_of = [&](int f) {
    return static_cast<int>(std::lower_bound(used.begin(), used.end(), f) - used.begin());
  };
  fs << "stageNum" << static_cast<int>(stages.size());
  fs << "stages"
     << "[";
  for (const CascadeStage& st : stages) {
    fs << "{"
       << "maxWeakCount" << static_cast<int>(st.stumps.size()) << "stageThreshold" << st.threshold
       << "weakClassifiers"
       << "[";
    for (const CascadeStump& t : st.stumps) {
      fs << "{"
         << "internalNodes"
         << "[:" << 0 << -1 << index_of(t.feature) << t.threshold << "]"
         << "leafValues"
         << "[:" << t.left << t.right << "]"
         << "}";
    }
    fs << "]"
       << "}";
  }
  fs << "]";
}

void WriteFeatures(cv::FileStorage& fs, const std::vector<HaarFeature>& features,
                   const std::vector<int>& used) {
  fs << "features"
     << "[";
  for (int f : used) {
    const HaarFeature& hf = features[static_cast<std::size_t>(f)];
    fs << "{"
       << "rects"
       << "[";
    for (int k = 0; k < hf.count; ++k) {
      const HaarRect& r = hf.rects[static_cast<std::size_t>(k)];
      fs << "[:" << r.x << r.y << r.w << r.h << r.weight << "]";
    }
    fs << "]"
       << "tilted" << 0 << "}";
  }
  fs << "]";
}

bool SameFeature(const HaarFeature& g, const HaarFeature& hf) {
  if (g.count != hf.count || g.tilted != hf.tilted) return false;
  bool same = true;
  for (int k = 0; k < g.count; ++k) {
    const HaarRect &a = g.rects[static_cast<std::size_t>(k)],
                   &b = hf.rects[static_cast<std::size_t>(k)];
    same = same && a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h && a.weight == b.weight;
  }
  return same;
}

// The stored features, each as its index in `features`.
std::vector<int> ReadFeatureIds(const cv::FileNode& root, const std::string& where,
                                const std::vector<HaarFeature>& features) {
  std::vector<int> ids;
  for (const cv::FileNode& fn : root["features"]) {
    HaarFeature hf;
    hf.count = 0;
    hf.tilted = !fn["tilted"].empty() && static_cast<int>(fn["tilted"]) != 0;
    for (const cv::FileNode& r : fn["rects"]) {
      std::vector<float> v;
      r >> v;
      if (v.size() != 5 || hf.count >= 3) throw InputError(where + ": bad feature rect");
      hf.rects[static_cast<std::size_t>(hf.count++)] = {int(v[0]), int(v[1]), int(v[2]), int(v[3]),
                                                        v[4]};
    }
    int found = -1;
    for (std::size_t i = 0; i < features.size() && found < 0; ++i) {
      if (SameFeature(features[i], hf)) found = static_cast<int>(i);
    }
    if (found < 0) throw InputError(where + ": a feature outside the basic set");
    ids.push_back(found);
  }
  return ids;
}

CascadeStage ReadStage(const cv::FileNode& sn, const std::string& where,
                       const std::vector<int>& feature_ids) {
  CascadeStage st;
  st.threshold = static_cast<float>(sn["stageThreshold"]);
  for (const cv::FileNode& wn : sn["weakClassifiers"]) {
    std::vector<float> nodes, leaves;
    wn["internalNodes"] >> nodes;
    wn["leafValues"] >> leaves;
    if (nodes.size() != 4 || leaves.size() != 2)
      throw InputError(where + ": only stumps can be resumed");
    const int idx = static_cast<int>(nodes[2]);
    if (idx < 0 || idx >= static_cast<int>(feature_ids.size()))
      throw InputError(where + ": feature index out of range");
    st.stumps.push_back(
        {feature_ids[static_cast<std::size_t>(idx)], nodes[3], leaves[0], leaves[1]});
  }
  return st;
}

}  // namespace

std::string CascadeXml(const CascadeTrainConfig& cfg, const std::vector<HaarFeature>& features,
                       const std::vector<CascadeStage>& stages) {
  const std::vector<int> used = UsedFeatures(stages);
  cv::FileStorage fs(".xml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "cascade"
     << "{";
  WriteParams(fs, cfg);
  WriteStages(fs, stages, used);
  WriteFeatures(fs, features, used);
  fs << "}";
  return fs.releaseAndGetString();
}

std::vector<CascadeStage> ReadCascadeStages(const std::filesystem::path& xml,
                                            const CascadeTrainConfig& cfg,
                                            const std::vector<HaarFeature>& features) {
  const std::string where = xml.string();
  cv::FileStorage fs(where, cv::FileStorage::READ);
  const cv::FileNode root = fs["cascade"];
  if (root.empty()) throw InputError(where + ": not a cascade file");
  if (static_cast<int>(root["width"]) != cfg.width ||
      static_cast<int>(root["height"]) != cfg.height)
    throw InputError(where + ": its window is not " + std::to_string(cfg.width) + "x" +
                     std::to_string(cfg.height));
  const std::vector<int> feature_ids = ReadFeatureIds(root, where, features);
  std::vector<CascadeStage> stages;
  for (const cv::FileNode& sn : root["stages"]) stages.push_back(ReadStage(sn, where, feature_ids));
  return stages;
}

}  // namespace sv
