#pragma once
// The trained steering network as a policy, and its model file.
//
// A navigation model is a small versioned JSON file: {"format": "sonarvision-nav-model",
// "version": 1, "variant": "fusion" | "sonar-only" | "vision-only", "inputs": [names of the
// inputs it reads, a subset of FusionInputNames()], "mlp": <the nn model>, "provenance": {...}}.
// The provenance holds how the model was made: the collection and network settings, the rounds,
// and under "profile" the whole controller profile it was trained with (fusion/profile.h).
// The network is 37-15-1 for the fusion variant (36 inputs + bias, 15 hidden, one linear
// output: the turn rate in rad/s); the variants read their part of the inputs only.
//
// @code
//   MlpPolicy p = MlpPolicy::Load("data/models/nav-fusion.json");
//   FusionProcessor c({}, &p);
// @endcode

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sonarvision/core/dataset.h"
#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/nn/mlp.h"

namespace sv {

class MlpPolicy final : public SteeringPolicy {
 public:
  /// `variant` names the input subset (InputSubset()); `net` must have been trained on a
  /// dataset made by NavDatasetHeader(variant).
  MlpPolicy(Mlp net, std::string variant);
  double TurnRadps(const FusionInputs& inputs, const RangeFix* ranges,
                   const LandmarkFix* landmark) override;
  std::string name() const override { return variant_; }
  const Mlp& net() const { return net_; }
  const std::string& variant() const { return variant_; }

  /// Reads a model file; InputError naming the file and the problem when it is not one.
  static MlpPolicy Load(const std::filesystem::path& path);
  static MlpPolicy FromJson(const std::string& text, const std::string& source);
  /// `provenance_json` is a JSON object (e.g. the training command and seed).
  std::string ToJson(const std::string& provenance_json = "{}") const;
  /// The provenance object of the file it was loaded from ("{}" when built in memory).
  const std::string& provenance_json() const { return *provenance_; }
  void Save(const std::filesystem::path& path, const std::string& provenance_json = "{}") const;

 private:
  Mlp net_;
  std::string variant_;
  std::shared_ptr<const std::string> provenance_ = std::make_shared<const std::string>("{}");
  std::vector<int> subset_;
  std::vector<double> row_;
};

/// An empty dataset whose attributes are the variant's inputs and the numeric class "turn".
Dataset NavDatasetHeader(const std::string& variant);
/// A dataset row for the variant from the 36 inputs and the turn label.
std::vector<double> NavDatasetRow(const std::vector<int>& subset, const FusionInputs& inputs,
                                  double turn_radps);

}  // namespace sv
