#include "sonarvision/fusion/controller.h"

#include <cmath>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/fusion/mlp_policy.h"
#include "sonarvision/fusion/teacher.h"

namespace sv {

std::filesystem::path DefaultNavModelPath(const std::string& variant) {
  return DataDir() / "models" / ("nav-" + variant + ".json");
}

NavController MakeNavController(const std::string& name, const std::filesystem::path& model,
                                const ControllerProfile& profile) {
  NavController c;
  c.name = name;
  if (name == "teacher") {
    const TeacherConfig teacher = profile.teacher;
    const FusionConfig geometry = profile.fusion;
    c.make = [teacher, geometry] { return std::make_unique<TeacherPolicy>(teacher, geometry); };
    return c;
  }
  InputSubset(name);  // throws for an unknown name
  c.model = model.empty() ? DefaultNavModelPath(name) : model;
  auto proto = std::make_shared<MlpPolicy>(MlpPolicy::Load(c.model));
  if (proto->variant() != name) {
    throw InputError(c.model.string() + ": a '" + proto->variant() + "' model, not '" + name + "'");
  }
  c.trained_with = TrainingProfile(*proto, c.model.string());
  c.make = [proto] { return std::make_unique<MlpPolicy>(*proto); };
  return c;
}

FusionConfig FusionConfigFor(const std::string& controller, FusionConfig base) {
  base.use_sonar = controller != "vision-only";
  base.use_camera = controller != "sonar-only";
  return base;
}

std::vector<std::string> InputProfileMismatches(const NavController& controller,
                                                const ControllerProfile& profile) {
  std::vector<std::string> out;
  if (!controller.trained_with) return out;
  for (const ProfileDifference& d : DiffProfiles(*controller.trained_with, profile)) {
    if (!d.input) continue;
    out.push_back(d.key + ": the model was trained with " + d.a + ", this run has " + d.b);
  }
  return out;
}

CameraIntrinsics SimulatorCameraIntrinsics() {
  return {(320 / 2.0) / std::tan(Angle::Degrees(48).radians() / 2.0), 160.0, 120.0};
}

VisionProcessorConfig VisionConfigForCamera(VisionProcessorConfig v, const CameraGeometry& camera) {
  v.intrinsics = camera.intrinsics;
  v.camera_forward_m = camera.forward_m;
  v.camera_height_m = camera.height_m;
  // The visual sonar reads depth from the image row of a level camera only.
  if (camera.pitch_rad != 0.0) v.floor_scan.enabled = false;
  return v;
}

ControllerParts::ControllerParts(const ControllerProfile& profile, const std::string& controller,
                                 const CameraGeometry& camera, SteeringPolicy& policy)
    : a(VisionConfigForCamera(profile.vision, camera)),
      b(profile.sonar),
      c(FusionConfigFor(controller, profile.fusion), &policy) {}

RealtimeController::RealtimeController(const NavController& controller,
                                       const ControllerProfile& profile,
                                       const CameraGeometry& camera, const RealtimeLinks& links,
                                       const RealtimeConfig& config)
    : owned_(controller.make()),
      parts_(profile, controller.name, camera, *owned_),
      runner_(links.clock, links.frames, links.ranges, links.drive, parts_.a, parts_.b, parts_.c,
              config) {}

RealtimeController::RealtimeController(SteeringPolicy& policy, const ControllerProfile& profile,
                                       const CameraGeometry& camera, const RealtimeLinks& links,
                                       const RealtimeConfig& config)
    : parts_(profile, policy.name(), camera, policy),
      runner_(links.clock, links.frames, links.ranges, links.drive, parts_.a, parts_.b, parts_.c,
              config) {}

}  // namespace sv
