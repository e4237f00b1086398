#pragma once
// Controller profiles: one schema for everything that configures the fusion controller --
// processor A (vision), processor B (sonar), processor C (fusion: fix ages, input encoding,
// the robot's size), C's speed rule, its safety layer, and the rule-based teacher.
//
// A profile is a YAML document of sections and keys (docs/profiles.md):
//
//   # a wider door guard on top of the defaults
//   safety:
//     door_guard_m: 0.40
//
// Every key that a document leaves out keeps its default (the values of the config structs,
// which data/profiles/default.yaml lists in full); `base: NAME` starts from another profile.
// The shipped profiles are data/profiles/NAME.yaml ("default", "paper"); anything else is a
// file. One-off changes are dotted KEY=VALUE settings (`--set safety.door_guard_m=0.4`).
//
// One table of fields (ProfileFields) serves the loader, the printer, the validator and the
// documentation: each field has its dotted key, its kind, its allowed range and a doc line.
// Bad input throws InputError with one line naming the file, line and column (or the --set
// text), the key and the rule broken, e.g.
//   p.yaml:12:3: safety.door_gard_m: unknown key (did you mean door_guard_m?)
//
// @code
//   ControllerProfile p = ResolveProfile("paper", {"speed.max_mps=0.3"});
//   std::cout << ProfileToYaml(p);
//   NavRunConfig run;  // then: run.vision = p.vision, ... (nav/nav_eval.h: ApplyProfile)
// @endcode

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/mlp_policy.h"
#include "sonarvision/fusion/processors.h"
#include "sonarvision/fusion/teacher.h"

namespace sv {

/// Everything that configures processors A, B and C, the speed rule, the safety layer and the
/// teacher. The member defaults are the default profile.
struct ControllerProfile {
  VisionProcessorConfig vision;  ///< A; its camera geometry comes from the camera, not here
  SonarProcessorConfig sonar;    ///< B
  FusionConfig fusion;           ///< C: fusion.speed, fusion.safety, ages, encoding, body
  TeacherConfig teacher;
  /// Every field's range, then the structs' own rules (which relate fields to each other).
  /// @throws InputError naming the key.
  void Validate() const;
};

/// One field of the schema.
struct ProfileField {
  std::string key;  ///< dotted: "safety.door_guard_m"
  std::string doc;  ///< one line, with the unit
  /// The field changes what the network sees (its 36 inputs): processor A's and B's settings,
  /// the fix ages and the encoding. A model trained under one value reads another's inputs.
  bool input = false;
  /// The value as canonical text (a number in its shortest exact form, true/false, [B, G, R]).
  std::function<std::string(const ControllerProfile&)> get;
  /// Parses and range-checks `text`; throws InputError with the bare rule ("must be >= 0").
  std::function<void(ControllerProfile&, const std::string&)> set;
};

/// The schema, in document order.
const std::vector<ProfileField>& ProfileFields();

/// The path of a shipped profile: DataDir()/profiles/NAME.yaml.
std::filesystem::path ShippedProfilePath(const std::string& name);
/// A shipped profile by name ("default", "paper") or a YAML file.
/// @throws InputError for a missing or bad file (located), an unknown name.
ControllerProfile LoadProfile(const std::string& name_or_file);
/// A YAML document applied on top of `base`; `source` names it in errors (a file's path).
ControllerProfile ParseProfileYaml(const std::string& text, const std::string& source,
                                   ControllerProfile base = {});
/// One KEY=VALUE setting applied to `p`; errors name `flag` and the setting.
void ApplyProfileSetting(ControllerProfile* p, const std::string& key_equals_value,
                         const std::string& flag = "--set");
/// LoadProfile(name) (the default profile when empty) with the settings applied, validated.
ControllerProfile ResolveProfile(const std::string& name_or_file,
                                 const std::vector<std::string>& settings);

/// The whole profile as YAML, every key with its doc line as a comment.
std::string ProfileToYaml(const ControllerProfile& p);
/// The whole profile as a nested JSON object (what a model file records).
nlohmann::json ProfileToJson(const ControllerProfile& p);
/// A profile from ProfileToJson's form (keys left out keep their defaults).
/// @throws InputError naming `source` and the key.
ControllerProfile ProfileFromJson(const nlohmann::json& j, const std::string& source);

/// The profile a model was trained with (its provenance's "profile"), or none when the file
/// records none. @throws InputError naming `source` for a malformed one.
std::optional<ControllerProfile> TrainingProfile(const MlpPolicy& model, const std::string& source);

struct ProfileDifference {
  std::string key, a, b;
  bool input = false;
};
/// The fields whose values differ, in schema order.
std::vector<ProfileDifference> DiffProfiles(const ControllerProfile& a, const ControllerProfile& b);

}  // namespace sv
