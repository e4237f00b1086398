// libFuzzer target: the controller-profile loader. The input is a profile document, optionally
// followed by a NUL byte and --set settings, one KEY=VALUE a line (the seed corpus is
// data/profiles/*.yaml). The document goes through ParseProfileYaml and, written to a file,
// through LoadProfile (which also follows `base:`); the settings through ApplyProfileSetting.
// Any input must load or throw InputError; nothing may crash, hang or throw anything else.
// A profile that validates must survive its round trips: ProfileToYaml and ProfileToJson read
// back to the same values.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/fusion/profile.h"

namespace {

void RoundTrip(const sv::ControllerProfile& p) {
  try {
    p.Validate();
  } catch (const sv::InputError&) {
    return;  // only a valid profile is printed
  }
  sv::ControllerProfile yaml, json;
  try {
    yaml = sv::ParseProfileYaml(sv::ProfileToYaml(p), "roundtrip.yaml");
    json = sv::ProfileFromJson(sv::ProfileToJson(p), "roundtrip.json");
  } catch (const sv::InputError&) {
    std::abort();  // the printers wrote what the loaders reject
  }
  if (!sv::DiffProfiles(p, yaml).empty() || !sv::DiffProfiles(p, json).empty()) std::abort();
}

// LoadProfile on `doc` written to a file of its own (removed again: libFuzzer's exit runs no
// clean-up).
void LoadAsFile(const std::string& doc) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("profile_fuzz." + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "fuzz.yaml";
  { std::ofstream(file, std::ios::binary | std::ios::trunc) << doc; }
  try {
    RoundTrip(sv::LoadProfile(file.string()));
  } catch (const sv::InputError&) {
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string doc = input.substr(0, nul);
  const std::string settings = nul == std::string::npos ? "" : input.substr(nul + 1);
  sv::ControllerProfile p;
  try {
    p = sv::ParseProfileYaml(doc, "fuzz.yaml");
  } catch (const sv::InputError&) {
  }
  std::istringstream lines(settings);
  for (std::string line; std::getline(lines, line);) {
    try {
      sv::ApplyProfileSetting(&p, line);
    } catch (const sv::InputError&) {
    }
  }
  RoundTrip(p);
  LoadAsFile(doc);
  return 0;
}
