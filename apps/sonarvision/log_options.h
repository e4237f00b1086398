#pragma once
// `--log-profile json|ros2` beside every `--log`.

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "sonarvision/log/run_channels.h"

namespace sv::cli {

/// Adds --log-profile to `app`, filling `profile` (json stays the default).
inline void AddLogProfileOption(CLI::App* app, LogProfile* profile) {
  const std::map<std::string, LogProfile> names{{"json", LogProfile::kJson},
                                                {"ros2", LogProfile::kRos2}};
  app->add_option("--log-profile", *profile,
                  "Channels of the --log file: json (Foxglove's JSON types) or ros2 (ROS 2 "
                  "standard types in CDR, as rosbag2 writes)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->default_str("json");
}

}  // namespace sv::cli
