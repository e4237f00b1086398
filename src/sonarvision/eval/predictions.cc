#include "sonarvision/eval/predictions.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sv {
namespace {

nlohmann::json RowJson(const RowPrediction& r) {
  nlohmann::json j = {{"row", r.row}, {"distribution", r.distribution}};
  if (r.predicted) j["predicted"] = *r.predicted;
  return j;
}

}  // namespace

Predictions PredictRows(const Mlp& net, const Dataset& d) {
  Predictions p;
  for (std::size_t i = 0; i < d.size(); ++i) {
    RowPrediction r{i, net.Distribution(d.rows[i]), std::nullopt};
    if (d.class_attribute().nominal) {
      const auto& dist = r.distribution;
      const auto best =
          static_cast<std::size_t>(std::max_element(dist.begin(), dist.end()) - dist.begin());
      r.predicted = d.class_attribute().values[best];
      if (!Dataset::IsMissing(d.ClassValue(i))) {
        ++p.labelled;
        p.correct += best == static_cast<std::size_t>(d.ClassValue(i));
      }
    }
    p.rows.push_back(std::move(r));
  }
  return p;
}

std::string PredictionsJson(const Predictions& p) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RowPrediction& r : p.rows) rows.push_back(RowJson(r));
  return nlohmann::json{{"predictions", rows}, {"correct", p.correct}, {"labelled", p.labelled}}
             .dump(2) +
         "\n";
}

std::string PredictionsText(const Predictions& p) {
  std::ostringstream o;
  for (const RowPrediction& r : p.rows) o << RowJson(r).dump() << "\n";
  if (p.labelled) o << p.correct << " of " << p.labelled << " correct\n";
  return o.str();
}

}  // namespace sv
