#include "sonarvision/nav/nav_run.h"

#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <utility>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {

void NavFaults::Validate() const {
  if (sonar_dropout_prob > 1.0) throw InputError("--sonar-dropout: must be <= 1");
  if (false_echo_rate_per_m > 1.0) throw InputError("--false-echo-rate: must be <= 1 per m");
  if (dead_transducer < -1 || dead_transducer >= kRingTransducers)
    throw InputError("--dead-transducer: must be -1 (none) or 0..7");
  if (!(frame_loss_prob >= 0 && frame_loss_prob <= 1))
    throw InputError("--frame-loss: must be in [0, 1]");
  if (!(frame_delay_s >= 0 && frame_delay_s <= 10))
    throw InputError("--frame-delay: must be in [0, 10] s");
  if (!(hide.empty() || hide == "left" || hide == "right" || hide == "both"))
    throw InputError("--hide: must be left, right or both");
}

bool NavFaults::any() const {
  return sonar_dropout_prob >= 0 || false_echo_rate_per_m >= 0 || dead_transducer >= 0 ||
         frame_loss_prob > 0 || frame_delay_s > 0 || !hide.empty() || edge_echoes;
}

std::string NavFaults::Describe() const {
  std::string s;
  auto add = [&](const std::string& t) { s += (s.empty() ? "" : ",") + t; };
  char buf[64];
  if (sonar_dropout_prob >= 0) {
    std::snprintf(buf, sizeof buf, "sonar_dropout=%.2f", sonar_dropout_prob);
    add(buf);
  }
  if (false_echo_rate_per_m >= 0) {
    std::snprintf(buf, sizeof buf, "false_echo=%.3f/m", false_echo_rate_per_m);
    add(buf);
  }
  if (dead_transducer >= 0) add("dead_transducer=" + std::to_string(dead_transducer));
  if (frame_loss_prob > 0) {
    std::snprintf(buf, sizeof buf, "frame_loss=%.2f", frame_loss_prob);
    add(buf);
  }
  if (frame_delay_s > 0) {
    std::snprintf(buf, sizeof buf, "frame_delay=%.2fs", frame_delay_s);
    add(buf);
  }
  if (!hide.empty()) add("hide=" + hide);
  if (edge_echoes) add("edge_echoes");
  return s.empty() ? "none" : s;
}

void NavTiming::Validate() const {
  if (!(camera_rate_hz > 0 && camera_rate_hz <= 200)) throw InputError("camera rate: (0, 200] Hz");
  if (!(a_latency_s >= 0 && a_latency_s <= 5)) throw InputError("A latency: [0, 5] s");
  if (!(b_period_s > 0 && b_period_s <= 5)) throw InputError("B period: (0, 5] s");
  if (!(b_latency_s >= 0 && b_latency_s <= 5)) throw InputError("B latency: [0, 5] s");
  if (!(c_period_s > 0 && c_period_s <= 5)) throw InputError("C period: (0, 5] s");
}

SimConfig DefaultNavSimConfig() {
  SimConfig c;
  c.odometry.forward_frac_sigma = 0.01;
  c.odometry.turn_frac_sigma = 0.02;
  c.clearance_radius_m = 1.0;
  // False short echoes are a fault scenario here (NavFaults::false_echo_rate_per_m): ARNL's
  // 0.02 /m is a likelihood-model figure; as a generation rate it puts a phantom echo on
  // ~10 % of the 5 m no-echo readings down a corridor, each held by the min-of-5 filter for
  // five readings. Stage and MobileSim generate none by default.
  c.sonar.false_echo_rate_per_m = 0.0;
  // Edge and corner echoes are a scenario too (NavFaults::edge_echoes): with them the front
  // sonars hear a door's jambs inside their 30 deg cones from 3 m down to 0.75 m, and the
  // speed rule and safety layer, which place each echo on its transducer's axis, read a
  // 0.75 m door as blocked (docs/experiments.md, "Edge echoes").
  c.sonar.edge_echoes = false;
  return c;
}

void NavRunConfig::Validate() const {
  timing.Validate();
  faults.Validate();
  fusion.Validate();
  vision.Validate();
  sonar.Validate();
  sim.Validate();
  camera.Validate();
  if (!(image_noise_sigma >= 0)) throw InputError("image noise: must be >= 0");
  if (!(max_time_s >= 0 && max_time_s <= 24 * 3600)) throw InputError("--max-time: [0, 86400] s");
  if (!(trace_period_s > 0)) throw InputError("trace period: must be > 0");
  if (!(perturb_sigma_radps >= 0)) throw InputError("--perturb: must be >= 0");
  if (!(perturb_period_s > 0)) throw InputError("perturb period: must be > 0");
}

World HideLandmark(World w, const std::string& hide) {
  if (hide.empty() || w.landmarks.empty()) return w;
  std::vector<Landmark> keep;
  for (const Landmark& lm : w.landmarks) {
    if (hide == "both") continue;
    WallDecal d;
    d.shape = WallDecal::Shape::kCircle;
    d.center = hide == "left" ? lm.RightCircle() : lm.LeftCircle();
    d.facing = lm.facing;
    d.height_m = lm.height_m;
    d.radius_m = lm.radius_m;
    d.color = lm.color;
    w.decals.push_back(d);
  }
  w.landmarks = keep;
  return w;
}

SimConfig NavSimConfig(const NavRunConfig& cfg) {
  SimConfig c = cfg.sim;
  if (cfg.faults.sonar_dropout_prob >= 0) c.sonar.dropout_prob = cfg.faults.sonar_dropout_prob;
  if (cfg.faults.false_echo_rate_per_m >= 0)
    c.sonar.false_echo_rate_per_m = cfg.faults.false_echo_rate_per_m;
  if (cfg.faults.edge_echoes) c.sonar.edge_echoes = true;
  return c;
}

VisionProcessorConfig NavVisionConfig(const NavRunConfig& cfg) {
  VisionProcessorConfig v = cfg.vision;
  v.intrinsics = {cfg.camera.focal_px(), cfg.camera.cx(), cfg.camera.cy()};
  v.camera_forward_m = cfg.camera.forward_m;
  v.camera_height_m = cfg.camera.height_m;
  // The visual sonar reads depth from the image row of a level camera only.
  if (cfg.camera.pitch.radians() != 0.0) v.floor_scan.enabled = false;
  return v;
}

void ApplyTransducerFault(const NavFaults& f, double max_range_m, RangeReading* r) {
  if (r->transducer != f.dead_transducer) return;
  r->range_m = max_range_m;
  r->echo = false;
}

NavRig::NavRig(const World& world, const NavRunConfig& cfg, SteeringPolicy& policy)
    : config(cfg),
      rng(cfg.seed),
      fault_rng(rng.Fork(11)),
      image_rng(rng.Fork(12)),
      perturb_rng(rng.Fork(13)),
      sim(world, NavSimConfig(cfg), rng.Fork(10).NextU64()),
      camera(sim.world(), cfg.camera),
      a(NavVisionConfig(cfg)),
      b(cfg.sonar),
      c(cfg.fusion, &policy) {
  effects.noise_sigma = cfg.image_noise_sigma;
}

bool NavRig::Capture(ImageBgr* frame) {
  if (config.faults.frame_loss_prob > 0 && fault_rng.Bernoulli(config.faults.frame_loss_prob))
    return false;
  camera.Render(sim.truth(0).pose, ToSeconds(sim.now()), {}, frame);
  camera.ApplyEffects(effects, image_rng, frame);
  return true;
}

DoorWatch::DoorWatch(const World& w, const std::string& world_spec) {
  const std::optional<NavLayout> layout = NavLayoutForSpec(world_spec);
  if (layout && !layout->landmark) return;
  if (w.doors.empty() || w.landmarks.empty()) return;
  // The door a run should pass: the one nearest to the first landmark (within 3 m).
  const Landmark& lm = w.landmarks.front();
  const Door* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Door& d : w.doors) {
    const double dist = (d.center - lm.center).Norm();
    if (dist < best_d) best_d = dist, best = &d;
  }
  if (best == nullptr || best_d > 3.0) return;
  present_ = true;
  center_ = best->center;
  along_ = best->along;
  width_m_ = best->width_m;
  normal_ = {-best->along.y, best->along.x};
  // The landmark faces the side the robot comes from; "through" is the other way.
  if (Dot(normal_, lm.facing) > 0) normal_ = normal_ * -1.0;
}

bool DoorWatch::Update(const Pose2& pose, double t_s) {
  if (!present_ || passed_) return false;
  const Vec2 rel = pose.position() - center_;
  const double depth = Dot(rel, normal_), lateral = Dot(rel, along_);
  if (rel.Norm() < 1.0) reached_ = true;
  if (!crossed_plane_ && depth > 0 && std::abs(lateral) < width_m_ / 2) crossed_plane_ = true;
  if (crossed_plane_ && depth > 0.55) {
    passed_ = true;
    pass_time_s_ = t_s;
    return true;
  }
  if (depth < 0) crossed_plane_ = false;
  return false;
}

NavRunOutput RunNavigation(const std::string& world_spec, SteeringPolicy& driver,
                           SteeringPolicy* labeler, const NavRunConfig& cfg, RunLog* log) {
  cfg.Validate();
  NavRunOutput out;
  std::set<std::pair<long, long>> feet_cells;  // the 5 cm cells floor_feet_world_m has
  const std::optional<NavLayout> layout = NavLayoutForSpec(world_spec);
  World world = LoadWorld(world_spec);
  DoorWatch door(world, world_spec);
  world = HideLandmark(std::move(world), cfg.faults.hide);
  if (world.robots.empty()) throw InputError(world_spec + ": the world has no robot");

  NavRig rig(world, cfg, driver);
  Simulator& sim = rig.sim;
  VisionProcessor& a = rig.a;
  SonarProcessor& b = rig.b;
  FusionProcessor& c = rig.c;

  NavRunMetrics& m = out.metrics;
  m.world = world_spec;
  m.controller = driver.name();
  m.faults = cfg.faults.Describe();
  m.seed = cfg.seed;
  m.has_door = door.present();
  double max_time = cfg.max_time_s;
  if (max_time <= 0) max_time = (layout ? layout->length_m : 15.0) / 0.25 + 20.0;

  const NavTiming& T = cfg.timing;
  const Duration b_period = FromSeconds(T.b_period_s), c_period = FromSeconds(T.c_period_s);
  const Duration frame_period = FromSeconds(1.0 / T.camera_rate_hz);
  const Duration a_latency = FromSeconds(T.a_latency_s);
  const Duration a_delay = FromSeconds(T.a_latency_s + cfg.faults.frame_delay_s);
  const Duration b_latency = FromSeconds(T.b_latency_s);
  const Duration trace_period = FromSeconds(cfg.trace_period_s);

  const TimePoint start = sim.now();
  TimePoint next_b = start, next_c = start, next_frame = start, a_free = start, next_trace = start,
            next_perturb = start;
  std::deque<std::pair<TimePoint, RangeFix>> b_pending;
  std::deque<std::pair<TimePoint, LandmarkFix>> a_pending;
  std::optional<RangeFix> b_out;
  std::optional<LandmarkFix> a_out;
  LatestRanges latest(kRingTransducers);
  double perturb = 0.0;
  bool obstacle_seen_appear = false;
  double centre_sum = 0.0;
  int centre_n = 0;
  ImageBgr frame;
  std::deque<std::pair<double, Vec2>> progress;  // (t, position) for the stuck test
  out.trace.robots.resize(1);

  for (;;) {
    const TimePoint now = sim.now();
    const double t = ToSeconds(now - start);
    const RobotTruth& truth = sim.truth(0);
    // Sonar readings, through the faults, to B.
    for (RangeReading r : sim.robot(0).TakeRanges()) {
      ApplyTransducerFault(cfg.faults, cfg.sim.sonar.max_range_m, &r);
      latest.Add(r);
      b.Add(r);
      if (log) log->Range(ToSeconds(r.stamp - start), r);
    }
    if (now >= next_b) {
      RangeFix fix = b.Fix(now);
      fix.odometry_pose = sim.robot(0).Odometry().pose;
      b_pending.emplace_back(now + b_latency, fix);
      if (log) log->Filtered(t, b_pending.back().second);
      next_b += b_period;
    }
    while (!b_pending.empty() && b_pending.front().first <= now) {
      b_out = b_pending.front().second;
      b_pending.pop_front();
    }
    // Camera frames to A, when A is free.
    if (now >= next_frame && now >= a_free) {
      next_frame = now + frame_period;
      if (rig.Capture(&frame)) {
        const cv::Mat mat(frame.height, frame.width, CV_8UC3, frame.data.data());
        const LandmarkFix fix = a.Process(mat, sim.robot(0).Odometry(), now);
        if (cfg.record_floor_feet) {
          for (const Vec2& p : fix.floor.points_m) {
            const Vec2 w = truth.pose.Transform(p);
            const auto cell = std::make_pair(static_cast<long>(std::floor(w.x / 0.05)),
                                             static_cast<long>(std::floor(w.y / 0.05)));
            if (feet_cells.insert(cell).second) out.floor_feet_world_m.push_back(w);
          }
        }
        if (log) {
          log->Image(t, frame);
          log->Landmark(t, fix);
        }
        if (fix.source == LandmarkSource::kDetected && m.first_detection_m < 0 &&
            !sim.world().landmarks.empty()) {
          m.first_detection_m =
              (rig.camera.CameraPose(truth.pose).position() - sim.world().landmarks[0].center)
                  .Norm();
        }
        a_pending.emplace_back(now + a_delay, fix);
        a_free = now + a_latency;
      }
    }
    while (!a_pending.empty() && a_pending.front().first <= now) {
      a_out = a_pending.front().second;
      a_pending.pop_front();
    }
    // C.
    if (now >= next_c) {
      if (cfg.perturb_sigma_radps > 0 && now >= next_perturb) {
        perturb = rig.perturb_rng.Normal(0.0, cfg.perturb_sigma_radps);
        next_perturb = now + FromSeconds(cfg.perturb_period_s);
      }
      const FusionStep s = c.Step(b_out, a_out, now, labeler, perturb);
      sim.robot(0).Drive(s.command);
      if (log) {
        log->Fusion(t, s);
        log->Command(t, s.command);
        log->Pose(t, truth.pose);
        log->Odometry(t, sim.robot(0).Odometry());
      }
      if (cfg.record_ticks) {
        NavTick k;
        k.t_s = t;
        k.pose = truth.pose;
        if (s.landmark_fresh && a_out) {
          k.landmark = a_out->source;
          k.left_uv = a_out->left_uv;
          k.right_uv = a_out->right_uv;
        }
        k.landmark_age_s = a_out ? ToSeconds(now - a_out->stamp) : -1.0;
        k.ranges_age_s = b_out ? ToSeconds(now - b_out->stamp) : -1.0;
        k.path_m = s.path_m;
        k.policy_turn_radps = s.policy_turn_radps;
        k.command = s.command;
        k.safety_acted = s.safety_acted;
        k.contacts = truth.collisions;
        if (b_out) {
          for (int i = 0; i < kRingTransducers; ++i) {
            const auto u = static_cast<std::size_t>(i);
            k.ranges_m[u] = b_out->valid[u] ? b_out->range_m[u] : -1.0;
          }
        }
        out.ticks.push_back(k);
      }
      if (cfg.record_samples && (s.ranges_fresh || !cfg.fusion.use_sonar))
        out.samples.push_back({s.inputs, labeler ? s.label_radps : s.policy_turn_radps});
      next_c += c_period;
      if (layout && !layout->landmark) {
        const double x = truth.pose.x_m;
        if (x > 2.0 && x < layout->length_m - 2.0) {
          centre_sum += std::abs(truth.pose.y_m - layout->CentreLineY());
          ++centre_n;
        }
      }
    }
    if (layout && layout->obstacle && !obstacle_seen_appear && t >= layout->obstacle_appear_s) {
      obstacle_seen_appear = true;
      m.obstacle_appear_distance_m = (truth.pose.position() - layout->obstacle_center).Norm();
    }
    if (now >= next_trace) {
      TraceSample ts;
      ts.t_s = t;
      ts.pose = truth.pose;
      for (const auto& r : latest.latest()) {
        ts.ranges_m.push_back(r ? r->range_m : cfg.sim.sonar.max_range_m);
        ts.echoes.push_back(r ? r->echo : false);
      }
      out.trace.robots[0].trace.push_back(std::move(ts));
      next_trace += trace_period;
    }
    // Ends: through the door, at the end of a plain corridor, stuck, or out of time.
    if (door.present()) {
      const bool passed_now = door.Update(truth.pose, t);
      m.door_reached = door.reached();
      if (passed_now) {
        m.door_passed = true;
        m.door_time_s = t;
        m.end = "door";
        break;
      }
    }
    if (layout && !layout->landmark && truth.pose.x_m > layout->length_m - 1.2) {
      m.end = "end";
      break;
    }
    progress.emplace_back(t, truth.pose.position());
    while (!progress.empty() && progress.front().first < t - 20.0) progress.pop_front();
    if (t > 25.0 && (progress.front().second - truth.pose.position()).Norm() < 0.3) {
      m.end = "stuck";
      break;
    }
    if (t >= max_time) {
      m.end = "time";
      break;
    }
    sim.Step();
  }
  const RobotTruth& truth = sim.truth(0);
  if (log) {
    log->Pose(ToSeconds(sim.now() - start), truth.pose);
    log->Event(ToSeconds(sim.now() - start), truth.collisions > 0 ? "warning" : "info", "run",
               "end: " + m.end + ", " + std::to_string(truth.collisions) + " collisions" +
                   (door.present() ? (door.passed() ? ", door passed" : ", door not passed") : ""));
  }
  m.collisions = truth.collisions;
  m.min_clearance_m = truth.min_clearance_m;
  m.path_length_m = truth.distance_m;
  m.time_s = ToSeconds(sim.now() - start);
  m.safety_interventions = c.safety_interventions();
  m.centre_offset_mean_m = centre_n > 0 ? centre_sum / centre_n : -1.0;
  m.frames = a.frames();
  m.detections = a.detections();
  out.trace.sim_time_s = m.time_s;
  out.trace.steps = sim.robot_steps();
  out.trace.rays = sim.rays_cast();
  out.trace.robots[0].name = truth.name;
  out.trace.robots[0].distance_m = truth.distance_m;
  out.trace.robots[0].collisions = truth.collisions;
  out.trace.robots[0].min_clearance_m = truth.min_clearance_m;
  out.world = sim.world();
  return out;
}

std::string NavTicksCsv(const std::vector<NavTick>& ticks) {
  std::string out =
      "t_s,x_m,y_m,heading_rad,landmark,ul,vl,ur,vr,landmark_age_s,ranges_age_s,path_m,"
      "policy_turn_radps,forward_mps,turn_radps,safety,contacts";
  for (int i = 0; i < kRingTransducers; ++i) out += ",range" + std::to_string(i) + "_m";
  out += "\n";
  char buf[512];
  for (const NavTick& k : ticks) {
    std::snprintf(buf, sizeof buf,
                  "%.2f,%.4f,%.4f,%.4f,%s,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%d,%d",
                  k.t_s, k.pose.x_m, k.pose.y_m, k.pose.heading_rad, ToString(k.landmark),
                  k.left_uv.x, k.left_uv.y, k.right_uv.x, k.right_uv.y, k.landmark_age_s,
                  k.ranges_age_s, std::isinf(k.path_m) ? 99.0 : k.path_m, k.policy_turn_radps,
                  k.command.forward_mps, k.command.turn_radps, k.safety_acted ? 1 : 0, k.contacts);
    out += buf;
    for (double r : k.ranges_m) {
      std::snprintf(buf, sizeof buf, ",%.3f", r);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace sv
