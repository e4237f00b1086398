#include "sonarvision/recognition/scenarios.h"

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "sonarvision/core/error.h"

namespace sv {

const char* ToString(Scenario s) {
  switch (s) {
    case Scenario::kRu:
      return "ru";
    case Scenario::kRc:
      return "rc";
    case Scenario::kRuc:
      return "ruc";
  }
  return "?";
}

Scenario ParseScenario(const std::string& s) {
  if (s == "ru") return Scenario::kRu;
  if (s == "rc") return Scenario::kRc;
  if (s == "ruc") return Scenario::kRuc;
  throw InputError("--scenario: must be ru, rc or ruc, not '" + s + "'");
}

void ScenarioConfig::Validate() const {
  if (!(cruise_mps > 0 && approach_mps > 0)) throw InputError("scenario: speeds must be > 0");
  if (stop_cm < 1 || stop_cm > 254) throw InputError("scenario: stop_cm must be in [1, 254]");
  if (period <= Duration::zero()) throw InputError("scenario: period must be > 0");
  if (!(max_time_s > 0)) throw InputError("scenario: max_time_s must be > 0");
  if (!(wander_min_s > 0 && wander_max_s >= wander_min_s))
    throw InputError("scenario: wander legs must be 0 < min <= max");
  scan.Validate();
  pipeline.Validate();
  if (rc_min_detections < 1) throw InputError("scenario: rc_min_detections must be >= 1");
  if (!(rc_scale_factor > 1.0)) throw InputError("scenario: rc_scale_factor must be > 1");
}

cv::Mat ToMat(const ImageBgr& image) {
  cv::Mat m(image.height, image.width, CV_8UC3);
  std::memcpy(m.data, image.data.data(), image.data.size());
  return m;
}

TrackedBlob TrackBlob(const FastShapePipeline& pipe, const cv::Mat& bgr, int min_contrast) {
  TrackedBlob b;
  const ShapeStages s = pipe.RunCells(bgr);
  if (std::abs(s.centres[0] - s.centres[1]) < float(min_contrast)) return b;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(s.cells, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > best_area) {
      best_area = area;
      best = i;
    }
  }
  if (best < 0) return b;
  b.seen = true;
  b.cells = best_area;
  b.x = (centroids.at<double>(best, 0) + 0.5) / s.cells.cols * 2.0 - 1.0;
  return b;
}

namespace {

// The random trajectory: straight legs of random length, turns in place by random angles.
class Wander {
 public:
  /// Starts with a straight leg at `now_s`.
  Wander(const ScenarioConfig& c, Rng& rng, double now_s)
      : c_(c), rng_(rng), leg_end_s_(now_s + rng.Uniform(c.wander_min_s, c.wander_max_s)) {}
  DriveCommand Step(double now_s) {
    if (now_s < turn_until_s_) return {0.0, turn_radps_};
    if (now_s >= leg_end_s_) {
      Turn(now_s, rng_.Uniform(0.3, 2.2));
      return {0.0, turn_radps_};
    }
    return {c_.cruise_mps, 0.0};
  }
  /// Turns by about `angle_rad` (random side), then a new leg.
  void Turn(double now_s, double angle_rad) {
    turn_radps_ = rng_.Bernoulli(0.5) ? kTurnRadps : -kTurnRadps;
    turn_until_s_ = now_s + angle_rad / kTurnRadps;
    leg_end_s_ = turn_until_s_ + rng_.Uniform(c_.wander_min_s, c_.wander_max_s);
  }

 private:
  static constexpr double kTurnRadps = 1.0;
  const ScenarioConfig& c_;
  Rng& rng_;
  double leg_end_s_, turn_until_s_ = -1.0, turn_radps_ = 0.0;
};

void PointSensor(NxtInterface& r, Angle pan, Angle tilt) {
  const MountAngles m = r.Mount();
  r.MoveMount(Angle::Radians(pan.radians() - m.pan.radians()),
              Angle::Radians(tilt.radians() - m.tilt.radians()));
}

// Backs off from what stopped the robot and turns away from it.
void TurnAway(NxtInterface& r, Wander& w, Rng& rng) {
  r.Drive({-0.08, 0.0});
  r.Wait(std::chrono::milliseconds(600));
  r.Drive({});
  w.Turn(ToSeconds(r.Now()), rng.Uniform(1.6, 3.0));
}

bool Stopping(const UltrasonicReading& u, const ScenarioConfig& c) {
  return u.echo && u.range_cm <= c.stop_cm;
}

void TakePicture(NxtInterface& r, const ScenarioConfig& c, Acquisition* a) {
  a->frame = ToMat(r.Grab().image);
  a->stages = FastShapePipeline(c.pipeline).Run(a->frame);
  a->features = ImageShapeFeatures(a->stages.cells);
  a->acquired = true;
}

}  // namespace

Acquisition RunScenario(Scenario s, NxtInterface& robot, const ScenarioConfig& c, Rng& rng,
                        cv::CascadeClassifier* cascade) {
  c.Validate();
  if (s == Scenario::kRc && (cascade == nullptr || cascade->empty()))
    throw InputError("scenario rc: needs a trained cascade (--cascade)");
  Acquisition a;
  a.scenario = s;
  const double t0 = ToSeconds(robot.Now());
  Wander wander(c, rng, t0);
  const FastShapePipeline pipe(c.pipeline);
  PointSensor(robot, Angle::Degrees(0), c.drive_tilt);
  double ignore_camera_until_s = -1.0;
  while (ToSeconds(robot.Now()) - t0 < c.max_time_s) {
    const double now = ToSeconds(robot.Now());
    DriveCommand cmd = wander.Step(now);
    if (s == Scenario::kRu) {
      const UltrasonicReading u = robot.Ping();
      if (Stopping(u, c)) {
        robot.Drive({});
        a.stop_reading_cm = u.range_cm;
        a.scan = ScanOutline(c.scan, [&](int col, int row) {
          PointSensor(robot, c.scan.Pan(col), c.scan.Tilt(row));
          return robot.Ping().range_cm;
        });
        PointSensor(robot, Angle::Degrees(0), c.drive_tilt);
        if (a.scan.wide || a.scan.empty) {
          ++a.walls_rejected;
          TurnAway(robot, wander, rng);
          continue;
        }
        a.features = a.scan.features;
        a.acquired = true;
        break;
      }
    } else if (s == Scenario::kRuc) {
      const cv::Mat frame = ToMat(robot.Grab().image);
      ++a.frames;
      const TrackedBlob blob = TrackBlob(pipe, frame, c.min_contrast);
      const UltrasonicReading u = robot.Ping();
      if (Stopping(u, c)) {
        robot.Drive({});
        if (!blob.seen) {
          TurnAway(robot, wander, rng);
          continue;
        }
        a.stop_reading_cm = u.range_cm;
        TakePicture(robot, c, &a);
        break;
      }
      if (blob.seen && now >= ignore_camera_until_s)
        cmd = {c.approach_mps, -c.track_gain_radps * blob.x};
    } else {  // Rc
      const cv::Mat frame = ToMat(robot.Grab().image);
      ++a.frames;
      cv::Mat gray;
      cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
      cv::equalizeHist(gray, gray);
      // Detections grouped as OpenCV groups them, with how many raw hits each group holds.
      std::vector<cv::Rect> groups;
      std::vector<int> hits;
      cascade->detectMultiScale(gray, groups, hits, c.rc_scale_factor, 3);
      int best = -1;
      for (std::size_t i = 0; i < groups.size(); ++i) {
        if (best < 0 || groups[i].area() > groups[static_cast<std::size_t>(best)].area())
          best = static_cast<int>(i);
      }
      if (best >= 0 && now >= ignore_camera_until_s) {
        const cv::Rect& r = groups[static_cast<std::size_t>(best)];
        // "More than 5 positive patterns detected simultaneously": the raw hits on the
        // tracked object, which multiply as it grows in the frame.
        if (hits[static_cast<std::size_t>(best)] >= c.rc_min_detections) {
          robot.Drive({});
          a.rc_detections = hits[static_cast<std::size_t>(best)];
          TakePicture(robot, c, &a);
          break;
        }
        const double x = (r.x + r.width / 2.0) / frame.cols * 2.0 - 1.0;
        cmd = {c.approach_mps, -c.track_gain_radps * x};
      }
    }
    // A bump (the wheels stall: a wall or object the beam missed, met at a glancing angle)
    // ends the leg: back off and turn away.
    if (robot.Odometry().stalled) {
      ++a.bumps;
      TurnAway(robot, wander, rng);
      ignore_camera_until_s = ToSeconds(robot.Now()) + 4.0;  // leave it before tracking again
      continue;
    }
    robot.Drive(cmd);
    robot.Wait(c.period);
  }
  robot.Drive({});
  a.time_s = ToSeconds(robot.Now()) - t0;
  if (!a.acquired) a.failure = "timeout";
  return a;
}

}  // namespace sv
