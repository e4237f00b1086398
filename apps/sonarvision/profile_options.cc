#include "profile_options.h"

#include <iostream>

#include "commands.h"
#include "sonarvision/core/error.h"

namespace sv::cli {

void AddProfileOptions(CLI::App* app, ProfileOptions* options) {
  app->add_option("--profile", options->profile,
                  "Controller profile: a shipped name (default, paper) or a YAML file "
                  "(`nav profile show` prints every key)");
  app->add_option("--set", options->sets,
                  "Change one profile key, KEY=VALUE (repeatable; e.g. safety.door_guard_m=0.4)")
      ->allow_extra_args(false);
}

void NoteInputMismatches(const NavController& controller, const ControllerProfile& profile) {
  for (const std::string& line : InputProfileMismatches(controller, profile))
    std::cerr << "note: " << controller.model.string() << ": " << line
              << " (the network's inputs differ)\n";
}

void AddProfileCommands(CLI::App* nav, Action* action) {
  CLI::App* profile = nav->add_subcommand("profile", "Show or compare controller profiles");
  profile->require_subcommand(1);

  auto show = std::make_shared<ProfileOptions>();
  auto model = std::make_shared<std::string>();
  CLI::App* s = profile->add_subcommand(
      "show", "Print the effective profile as YAML (every key, with its doc)");
  AddProfileOptions(s, show.get());
  s->add_option("--model", *model, "Print the profile this model file was trained with");
  s->callback([=] {
    *action = [=] {
      if (!model->empty()) {
        if (!show->profile.empty() || !show->sets.empty())
          throw InputError("--model: give it alone, without --profile or --set");
        const MlpPolicy m = MlpPolicy::Load(*model);
        const std::optional<ControllerProfile> p = TrainingProfile(m, *model);
        if (!p) throw InputError(*model + ": the model records no profile");
        std::cout << ProfileToYaml(*p);
        return 0;
      }
      std::cout << ProfileToYaml(show->Resolve());
      return 0;
    };
  });

  auto names = std::make_shared<std::vector<std::string>>();
  CLI::App* d =
      profile->add_subcommand("diff", "Print the keys whose values two profiles differ in");
  d->add_option("A B", *names, "Two profiles: shipped names or YAML files")
      ->required()
      ->expected(2);
  d->callback([=] {
    *action = [=] {
      const ControllerProfile a = LoadProfile((*names)[0]), b = LoadProfile((*names)[1]);
      const std::vector<ProfileDifference> diff = DiffProfiles(a, b);
      for (const ProfileDifference& x : diff)
        std::cout << x.key << ": " << x.a << " -> " << x.b << (x.input ? "  (network input)" : "")
                  << "\n";
      if (diff.empty()) std::cout << "the profiles are the same\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
