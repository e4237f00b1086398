#include "sonarvision/fusion/mlp_policy.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"

namespace sv {

Dataset NavDatasetHeader(const std::string& variant) {
  const std::vector<int> subset = InputSubset(variant);
  const std::vector<std::string> names = FusionInputNames();
  Dataset d;
  d.relation = "nav-" + variant;
  for (int i : subset) d.attributes.push_back({names[static_cast<std::size_t>(i)], false, {}});
  d.attributes.push_back({"turn", false, {}});
  d.class_index = static_cast<int>(d.attributes.size()) - 1;
  return d;
}

std::vector<double> NavDatasetRow(const std::vector<int>& subset, const FusionInputs& inputs,
                                  double turn_radps) {
  std::vector<double> row;
  row.reserve(subset.size() + 1);
  for (int i : subset) row.push_back(inputs[static_cast<std::size_t>(i)]);
  row.push_back(turn_radps);
  return row;
}

MlpPolicy::MlpPolicy(Mlp net, std::string variant)
    : net_(std::move(net)), variant_(std::move(variant)), subset_(InputSubset(variant_)) {
  const int expect = static_cast<int>(subset_.size());
  if (net_.layers().empty() || net_.layers().front() != expect || net_.layers().back() != 1) {
    throw InputError("nav model: the network has " +
                     std::to_string(net_.layers().empty() ? 0 : net_.layers().front()) +
                     " inputs, the '" + variant_ + "' variant needs " + std::to_string(expect) +
                     " and one numeric output");
  }
  row_.assign(subset_.size() + 1, 0.0);
}

double MlpPolicy::TurnRadps(const FusionInputs& inputs, const RangeFix*, const LandmarkFix*) {
  for (std::size_t k = 0; k < subset_.size(); ++k)
    row_[k] = inputs[static_cast<std::size_t>(subset_[k])];
  return net_.Distribution(row_)[0];
}

std::string MlpPolicy::ToJson(const std::string& provenance_json) const {
  nlohmann::json j;
  j["format"] = "sonarvision-nav-model";
  j["version"] = 1;
  j["variant"] = variant_;
  const std::vector<std::string> names = FusionInputNames();
  for (int i : subset_) j["inputs"].push_back(names[static_cast<std::size_t>(i)]);
  j["mlp"] = nlohmann::json::parse(net_.ToJson());
  j["provenance"] = nlohmann::json::parse(provenance_json);
  return j.dump(1) + "\n";
}

void MlpPolicy::Save(const std::filesystem::path& path, const std::string& provenance) const {
  WriteFileAtomic(path, ToJson(provenance));
}

MlpPolicy MlpPolicy::FromJson(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": not JSON (" + std::string(e.what()) + ")");
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw InputError(source + ": missing '" + key + "'");
    return j[key];
  };
  if (!need("format").is_string() || need("format") != "sonarvision-nav-model")
    throw InputError(source + ": format: not a sonarvision navigation model");
  if (!need("version").is_number_integer() || need("version") != 1)
    throw InputError(source + ": version: only version 1 is known");
  if (!need("variant").is_string()) throw InputError(source + ": variant: must be a string");
  const std::string variant = need("variant").get<std::string>();
  std::vector<int> subset;
  try {
    subset = InputSubset(variant);
  } catch (const InputError& e) {
    throw InputError(source + ": variant: " + e.what());
  }
  const nlohmann::json& inputs = need("inputs");
  const std::vector<std::string> names = FusionInputNames();
  if (!inputs.is_array() || inputs.size() != subset.size())
    throw InputError(source + ": inputs: expected " + std::to_string(subset.size()) + " names");
  for (std::size_t k = 0; k < subset.size(); ++k) {
    if (!inputs[k].is_string() || inputs[k] != names[static_cast<std::size_t>(subset[k])])
      throw InputError(source + ": inputs[" + std::to_string(k) + "]: expected '" +
                       names[static_cast<std::size_t>(subset[k])] + "'");
  }
  Mlp net = Mlp::FromJson(need("mlp").dump(), source + ": mlp");
  try {
    MlpPolicy p(std::move(net), variant);
    if (j.contains("provenance")) {
      if (!j["provenance"].is_object()) throw InputError("provenance: must be an object");
      p.provenance_ = std::make_shared<const std::string>(j["provenance"].dump());
    }
    return p;
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

MlpPolicy MlpPolicy::Load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open model file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (64u << 20)) throw InputError(path.string() + ": model file too large");
  return FromJson(ss.str(), path.string());
}

}  // namespace sv
