#include "sonarvision/fusion/profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"

namespace sv {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string Yaml(const std::string& text) {
  return ErrorOf([&] { ParseProfileYaml(text, "p.yaml"); });
}

std::string Set(const std::string& setting) {
  return ErrorOf([&] {
    ControllerProfile p;
    ApplyProfileSetting(&p, setting);
  });
}

TEST(Profile, EveryFieldHasAKeyADocAndRoundTripsThroughYamlAndJson) {
  std::set<std::string> keys;
  for (const ProfileField& f : ProfileFields()) {
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    EXPECT_FALSE(f.doc.empty()) << f.key;
    EXPECT_NE(f.key.find('.'), std::string::npos) << f.key;
  }
  EXPECT_GE(keys.size(), 80u);
  // A profile with every field changed to another valid value comes back the same.
  ControllerProfile p;
  ApplyProfileSetting(&p, "safety.door_guard_m=0.4");
  ApplyProfileSetting(&p, "vision.predict=false");
  ApplyProfileSetting(&p, "vision.floor_scan.floor_bgr=10,20,30");
  ApplyProfileSetting(&p, "fusion.max_range_age_s=0.7");
  ApplyProfileSetting(&p, "teacher.avoid_m=2");
  EXPECT_TRUE(DiffProfiles(ParseProfileYaml(ProfileToYaml(p), "x"), p).empty());
  EXPECT_TRUE(DiffProfiles(ProfileFromJson(ProfileToJson(p), "x"), p).empty());
  EXPECT_EQ(p.fusion.safety.door_guard_half_width_m, 0.4);
  EXPECT_FALSE(p.vision.predict);
  EXPECT_EQ(p.vision.floor_scan.floor_bgr, (std::array<int, 3>{10, 20, 30}));
  // Durations in seconds, to the nanosecond: 0.7 s is exactly the default 700 ms.
  EXPECT_EQ(p.fusion.max_range_age, std::chrono::milliseconds(700));
  const std::vector<ProfileDifference> d = DiffProfiles(ControllerProfile{}, p);
  ASSERT_EQ(d.size(), 4u);  // max_range_age_s was set to its default
  EXPECT_EQ(d[0].key, "vision.predict");
  EXPECT_TRUE(d[0].input);
  EXPECT_EQ(d[0].a, "true");
  EXPECT_EQ(d[0].b, "false");
  EXPECT_FALSE(d[1].input);  // the floor colour: the visual sonar, not the network's inputs
}

TEST(Profile, TheShippedDefaultIsTheBuiltInDefaultsInFull) {
  std::ifstream in(DataDir() / "profiles" / "default.yaml");
  ASSERT_TRUE(in) << DataDir();
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), ProfileToYaml(ControllerProfile{}))
      << "regenerate: sonarvision nav profile show > data/profiles/default.yaml";
  EXPECT_TRUE(DiffProfiles(LoadProfile("default"), ControllerProfile{}).empty());
}

TEST(Profile, ThePaperProfileIsTheControllerThePaperDescribes) {
  const ControllerProfile paper = LoadProfile("paper");
  EXPECT_FALSE(paper.vision.predict);
  EXPECT_FALSE(paper.vision.floor_scan.enabled);
  EXPECT_FALSE(paper.fusion.safety.enabled);
  EXPECT_EQ(paper.fusion.safety.door_guard_half_width_m, 0.0);
  EXPECT_EQ(paper.fusion.safety.floor_memory_m, 0.0);
  EXPECT_EQ(paper.sonar.filter.window, 5);  // the paper's min-of-5
}

TEST(Profile, ADocumentChangesOnlyWhatItNamesAndMayStartFromAnother) {
  const ControllerProfile p = ParseProfileYaml("safety:\n  door_guard_m: 0.40\n", "p.yaml");
  const auto d = DiffProfiles(ControllerProfile{}, p);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "safety.door_guard_m");
  EXPECT_EQ(d[0].b, "0.4");
  EXPECT_TRUE(DiffProfiles(ParseProfileYaml("", "empty.yaml"), ControllerProfile{}).empty());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sv_profile_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "wide.yaml") << "base: paper\nsafety:\n  enabled: true\n";
  const ControllerProfile wide = LoadProfile((dir / "wide.yaml").string());
  EXPECT_FALSE(wide.vision.predict);  // from the paper profile
  EXPECT_TRUE(wide.fusion.safety.enabled);
  std::ofstream(dir / "loop.yaml") << "base: loop.yaml\n";
  EXPECT_NE(ErrorOf([&] { LoadProfile((dir / "loop.yaml").string()); }).find("nest more than"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Profile, BadDocumentsGetALocatedOneLineError) {
  EXPECT_EQ(Yaml("speed:\n  max_mps: 0.3\nsafety:\n  door_gard_m: 0.4\n"),
            "p.yaml:4:3: safety.door_gard_m: unknown key (did you mean door_guard_m?)");
  EXPECT_EQ(Yaml("saftey:\n  door_guard_m: 0.4\n"),
            "p.yaml:1:1: saftey: unknown key (did you mean safety?)");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: wide\n"),
            "p.yaml:2:17: safety.door_guard_m: expected a number, got 'wide'");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: .nan\n"),
            "p.yaml:2:17: safety.door_guard_m: expected a number, got '.nan'");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: nan\n"),
            "p.yaml:2:17: safety.door_guard_m: must be a finite number, got 'nan'");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: -1\n"),
            "p.yaml:2:17: safety.door_guard_m: must be >= 0");
  EXPECT_EQ(Yaml("speed:\n  turn_slowdown: 1\n"),
            "p.yaml:2:18: speed.turn_slowdown: must be in [0, 1)");
  EXPECT_EQ(Yaml("vision:\n  predict: maybe\n"),
            "p.yaml:2:12: vision.predict: expected true or false, got 'maybe'");
  EXPECT_EQ(Yaml("sonar:\n  window: 2.5\n"),
            "p.yaml:2:11: sonar.window: expected an integer, got '2.5'");
  EXPECT_EQ(Yaml("safety: 3\n"), "p.yaml:1:9: safety: expected a section of keys");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: [1, 2]\n"),
            "p.yaml:2:17: safety.door_guard_m: expected a number, got '1,2'");
  EXPECT_EQ(Yaml("safety:\n  door_guard_m: 0.3\n  door_guard_m: 0.4\n"),
            "p.yaml:3:3: safety.door_guard_m: given twice");
  EXPECT_EQ(Yaml("vision:\n  floor_scan:\n    floor_bgr: [1, 2]\n"),
            "p.yaml:3:16: vision.floor_scan.floor_bgr: expected three channels B, G, R");
  EXPECT_EQ(Yaml("- a\n- b\n"), "p.yaml:1:1: expected a map of sections");
  const std::string syntax = Yaml("safety:\n  door_guard_m: [0.4\n");
  EXPECT_EQ(syntax.rfind("p.yaml:", 0), 0u) << syntax;
  EXPECT_EQ(syntax.find('\n'), std::string::npos) << syntax;
  EXPECT_EQ(
      ErrorOf([] { LoadProfile("no-such-profile"); }).rfind("--profile: 'no-such-profile'", 0), 0u);
  EXPECT_EQ(ErrorOf([] { LoadProfile("/nonexistent/p.yaml"); }),
            "/nonexistent/p.yaml: cannot read the profile");
  // A base that is no file, or one far too large, is refused before it is read.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sv_profile_base";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "zero.yaml") << "base: /dev/zero\n";
  EXPECT_EQ(ErrorOf([&] { LoadProfile((dir / "zero.yaml").string()); }),
            "/dev/zero: not a regular file (a profile is a YAML file)");
  std::ofstream(dir / "big.yaml") << "# " << std::string(2u << 20, 'x') << "\n";
  std::ofstream(dir / "on-big.yaml") << "base: big.yaml\n";
  EXPECT_EQ(ErrorOf([&] { LoadProfile((dir / "on-big.yaml").string()); }),
            (dir / "big.yaml").string() + ": larger than 1 MiB (a profile is a YAML file)");
  std::filesystem::remove_all(dir);
}

TEST(Profile, BadSettingsNameTheFlagAndTheKey) {
  EXPECT_EQ(Set("safety.door_gard_m=0.4"),
            "--set safety.door_gard_m: unknown key (did you mean door_guard_m?)");
  EXPECT_EQ(Set("safety.door_guard_m=nan"),
            "--set safety.door_guard_m: must be a finite number, got 'nan'");
  EXPECT_EQ(Set("safety.door_guard_m"),
            "--set safety.door_guard_m: expected KEY=VALUE (e.g. safety.door_guard_m=0.4)");
  EXPECT_EQ(Set("safety=1"), "--set safety: a section, not a key (e.g. safety.enabled)");
  EXPECT_EQ(Set("sfety.enabled=1"),
            "--set sfety.enabled: unknown key (did you mean safety.enabled?)");
  // Rules between fields are checked once everything is applied.
  EXPECT_EQ(ErrorOf([] { ResolveProfile("", {"speed.min_mps=0.5"}); }),
            "--profile/--set: speed.min_mps: 0..max_mps");
  EXPECT_NO_THROW(ResolveProfile("", {"speed.min_mps=0.5", "speed.max_mps=0.6"}));
}

TEST(Profile, AProfileRecordedAsJsonIsReadBackAndCheckedAsADocumentIs) {
  ControllerProfile p;
  p.vision.predict = false;
  nlohmann::json j = ProfileToJson(p);
  EXPECT_EQ(j["vision"]["predict"], false);
  EXPECT_EQ(j["safety"]["door_guard_m"], 0.35);
  EXPECT_FALSE(ProfileFromJson(j, "m.json").vision.predict);
  j["vision"]["predikt"] = true;
  EXPECT_EQ(ErrorOf([&] { ProfileFromJson(j, "m.json"); }),
            "m.json: vision.predikt: unknown key (did you mean predict?)");
  j = ProfileToJson(p);
  j["safety"]["door_guard_m"] = "x";
  EXPECT_EQ(ErrorOf([&] { ProfileFromJson(j, "m.json"); }),
            "m.json: safety.door_guard_m: expected a number, got 'x'");
}

}  // namespace
}  // namespace sv
