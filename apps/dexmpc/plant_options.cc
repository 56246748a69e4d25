#include "apps/dexmpc/plant_options.h"

#include <cmath>
#include <cstdio>

namespace dexmpc {

void AddPlantOptions(CLI::App* cmd, PlantOptions* o) {
  cmd->add_option("--plant", o->plant,
                  "world: the world model through the robot and its PD controller; planning: the planning model as its "
                  "own world; distributed: the world through the distributed system's nodes, in one process")
      ->check(CLI::IsMember({"world", "planning", "distributed"}));
  cmd->add_option("--link-loss", o->network.loss, "--plant distributed: each network link loses this fraction")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--link-jitter", o->network.jitter, "--plant distributed: and delays each datagram by up to this (s)")
      ->check(CLI::Range(0.0, 0.1));
  cmd->add_option("--link-duplication", o->network.duplication, "--plant distributed: and duplicates this fraction")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--link-reordering", o->network.reordering,
                  "--plant distributed: and holds this fraction back 2 ms (reordering)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--state", o->state, "the planner's state: estimate (encoders + mocap) or truth (a diagnostic)")
      ->check(CLI::IsMember({"estimate", "truth"}));
  cmd->add_flag("!--no-mass-identification", o->identify_mass,
                "plan with the model's object mass instead of the one the estimator identifies in the fingers");
  cmd->add_flag("!--no-radius-identification", o->identify_radius,
                "plan with the model's object radius instead of the one the estimator identifies in the fingers");
  cmd->add_option("--latency-log", o->latency_log, "record encoders and mocap for `dexmpc calibrate latency`");
  AddWorldOptions(cmd, o);
  AddControllerOptions(cmd, o);
}

void AddWorldOptions(CLI::App* cmd, PlantOptions* o) {
  cmd->add_option("--mocap-latency", o->mocap_latency, "delay of the simulated motion capture (s)")
      ->check(CLI::Range(0.0, 0.2));
  cmd->add_option("--mocap-noise", o->mocap_noise, "noise of the simulated motion capture per coordinate, std (m)")
      ->check(CLI::Range(0.0, 0.01));
  cmd->add_option("--object-mass", o->variation.object_mass, "the world's object mass (kg; default: the world model's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--object-radius-delta", o->variation.object_radius_delta,
                  "added to the world's object radius, lip included (m)")
      ->check(CLI::Range(-0.02, 0.02));
  cmd->add_option("--fingertip-friction", o->variation.fingertip_friction,
                  "sliding friction of the world's fingertip-object contacts (default: the world model's)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--hidden-errors", o->hidden_errors,
                  "the world's hidden kinematic errors: default (drawn from --seed) or none (a diagnostic)")
      ->check(CLI::IsMember({"default", "none"}));
  cmd->add_option("--world", o->world, "world model (default: the task's task:world)");
  cmd->add_option("--seed", o->seed, "seed of the simulated world's random sources");
}

void AddControllerOptions(CLI::App* cmd, PlantOptions* o) {
  cmd->add_option("--pd-gain-scale", o->pd_gain_scale, "scale of the PD gains")->check(CLI::PositiveNumber);
  cmd->add_option("--feedforward", o->feedforward, "fraction of the plan's torques added to the PD torques")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--contact-feedforward", o->contact_feedforward,
                  "fraction of the plan's contact torques added to the PD torques")
      ->check(CLI::Range(0.0, 2.0));
  cmd->add_option("--plan-blend", o->plan_blend,
                  "blend plan switches at the PD controllers over this fraction of the time between plans (0: none)")
      ->check(CLI::Range(0.0, 4.0));
  cmd->add_option("--sphere-cylinder", o->sphere_cylinder,
                  "sphere-cylinder collision of the planner and the world: analytic (exact; default) or mujoco (MuJoCo 2.2.2's MPR)")
      ->check(CLI::IsMember({"mujoco", "analytic"}));
  cmd->add_option("--estimator-latency", o->estimator_latency,
                  "the motion capture's delay the estimator assumes (s; `dexmpc calibrate latency` measures it)")
      ->check(CLI::Range(0.0, 0.2));
  cmd->add_option("--estimator-marker-noise", o->estimator_marker_noise,
                  "the marker noise per coordinate the estimator assumes, std (m)")
      ->check(CLI::Range(1e-5, 0.01));
  AddCalibrationOption(cmd, o);
}

std::vector<std::string> ProcessArguments(const PlantOptions& o) {
  auto number = [](double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return std::string(b);
  };
  std::vector<std::string> a = {"--mocap-latency", number(o.mocap_latency), "--mocap-noise", number(o.mocap_noise),
                                "--hidden-errors", o.hidden_errors, "--seed", std::to_string(o.seed),
                                "--pd-gain-scale", number(o.pd_gain_scale), "--feedforward", number(o.feedforward),
                                "--contact-feedforward", number(o.contact_feedforward), "--plan-blend",
                                number(o.plan_blend), "--sphere-cylinder",
                                o.sphere_cylinder, "--estimator-latency", number(o.estimator_latency),
                                "--estimator-marker-noise", number(o.estimator_marker_noise)};
  const WorldVariation& v = o.variation;
  if (!std::isnan(v.object_mass)) a.insert(a.end(), {"--object-mass", number(v.object_mass)});
  if (v.object_radius_delta != 0) a.insert(a.end(), {"--object-radius-delta", number(v.object_radius_delta)});
  if (!std::isnan(v.fingertip_friction)) a.insert(a.end(), {"--fingertip-friction", number(v.fingertip_friction)});
  if (!o.world.empty()) a.insert(a.end(), {"--world", o.world});
  if (!o.calibration.empty()) a.insert(a.end(), {"--calibration", o.calibration});
  return a;
}

void AddCalibrationOption(CLI::App* cmd, PlantOptions* o) {
  cmd->add_option("--calibration", o->calibration,
                  "kinematic calibration file (from `dexmpc calibrate kinematics`; default: the task's "
                  "task:calibration), or none");
}

}  // namespace dexmpc
