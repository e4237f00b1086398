#pragma once
// Test helper: a simulator whose sonar reads the plain distance along each transducer's axis.

#include "sonarvision/sim/robot_body.h"
#include "sonarvision/sim/simulator.h"

namespace sv {

/// A SimConfig for `body` with one axis ray per firing, every hit echoing and no noise, dropout,
/// false echoes or edge echoes: a reading is the distance along the transducer's axis.
inline SimConfig AxisSonarConfig(const RobotBody& body) {
  SimConfig c;
  c.body = body;
  c.sonar.rays = 1;
  c.sonar.incidence_model = false;
  c.sonar.dropout_prob = 0;
  c.sonar.noise_sigma_m = 0;
  c.sonar.false_echo_rate_per_m = 0;
  c.sonar.edge_echoes = false;
  return c;
}

}  // namespace sv
