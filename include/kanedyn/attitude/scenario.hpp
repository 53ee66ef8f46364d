// An attitude scenario (docs/attitude.md, "Scenario files"): one plant and initial state, the laws
// to compare on it, integration settings and Monte Carlo ranges. Read by io::load_scenario
// (io/attitude_readers.hpp).
#pragma once

#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <string>
#include <vector>

namespace kanedyn::attitude {

struct ControllerSpec {
  std::string name;
  Controller law;
};

struct Scenario {
  std::string file, name;
  Plant plant;
  Quaternion q0_NB;
  Eigen::Vector3d w0_NB_B = Eigen::Vector3d::Zero();
  IntegratorOptions integrator;
  SettlingThreshold settling;
  MonteCarloSpec monte_carlo;  // ranges; runs and seed come from the command line
  std::vector<ControllerSpec> controllers;
};

}  // namespace kanedyn::attitude
