#include "dexmpc/calibration/dynamics_excitation.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// 0 at 0, 1 at 1, flat at both ends; its derivative in `rate`
double Smoothstep(double s, double* rate) {
  if (s <= 0 || s >= 1) {
    *rate = 0;
    return s <= 0 ? 0 : 1;
  }
  *rate = 6 * s * (1 - s);
  return s * s * (3 - 2 * s);
}

}  // namespace

FourierTrajectory::FourierTrajectory(const ExcitationSettings& settings, uint32_t seed) : settings_(settings) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0, 2 * std::numbers::pi);
  double sum = 0;
  for (int k = 1; k <= settings.harmonics; ++k) sum += 1.0 / k;
  for (int k = 1; k <= settings.harmonics; ++k) {
    std::array<double, kArmJoints> a{}, p{};
    for (int j = 0; j < kArmJoints; ++j) {
      a[j] = settings.amplitude[j] / (k * sum);
      p[j] = phase(rng);
    }
    amplitude_.push_back(a);
    phase_.push_back(p);
  }
}

void FourierTrajectory::Evaluate(double t, double gain, double gain_rate, JointArray* position, JointArray* velocity) const {
  const double w = 2 * std::numbers::pi / settings_.period;
  for (int j = 0; j < kArmJoints; ++j) {
    double q = 0, v = 0;
    for (size_t k = 0; k < amplitude_.size(); ++k) {
      const double kw = (k + 1) * w;
      q += amplitude_[k][j] * std::sin(kw * t + phase_[k][j]);
      v += amplitude_[k][j] * kw * std::cos(kw * t + phase_[k][j]);
    }
    (*position)[j] = settings_.centre[j] + gain * q;
    (*velocity)[j] = gain * v + gain_rate * q;
  }
}

namespace {

std::vector<PdSettings> WithCutoff(std::vector<PdSettings> pd, double cutoff_hz) {
  for (PdSettings& arm : pd) arm.velocity_cutoff_hz = cutoff_hz;
  return pd;
}

}  // namespace

ExcitationRecorder::ExcitationRecorder(Robot* robot, std::vector<PdSettings> pd, const ExcitationSettings& settings)
    : robot_(robot),
      controller_(WithCutoff(std::move(pd), settings.velocity_cutoff_hz)),
      settings_(settings),
      fit_(settings, settings.seed),
      validation_(settings, settings.seed + 1),
      targets_(robot->num_arms()) {
  if (controller_.num_arms() != robot->num_arms()) {
    throw std::invalid_argument("ExcitationRecorder: the robot and the PD settings have different arms");
  }
  if (!(settings.period > 0) || settings.harmonics < 1 || settings.fit_periods < 1 || settings.validation_periods < 1) {
    throw std::invalid_argument("ExcitationSettings: period, harmonics and periods must be positive");
  }
  log_.encoders.resize(robot->num_arms());
  log_.torques.resize(robot->num_arms());
  log_.period = settings.period;
}

double ExcitationRecorder::duration() const {
  return settings_.to_start + (settings_.fit_periods + 3 + settings_.validation_periods + 3) * settings_.period;
}

void ExcitationRecorder::Target(int arm, double t, JointTarget* target) const {
  const double T = settings_.period;
  target->torque = {0, 0, 0};
  if (t < settings_.to_start) {
    double rate = 0;
    const double s = Smoothstep(t / settings_.to_start, &rate);
    for (int j = 0; j < kArmJoints; ++j) {
      const double span = settings_.centre[j] - start_[arm][j];
      target->position[j] = start_[arm][j] + s * span;
      target->velocity[j] = rate / settings_.to_start * span;
    }
    return;
  }
  // each trajectory: ramped in over a period, a period to settle, its recorded periods, ramped out
  const double fit_origin = settings_.to_start;
  const double fit_length = (settings_.fit_periods + 3) * T;
  const bool fitting = t < fit_origin + fit_length;
  const double origin = fitting ? fit_origin : fit_origin + fit_length;
  const double length = fitting ? fit_length : (settings_.validation_periods + 3) * T;
  const double local = t - origin;
  double rate = 0, gain = 1, gain_rate = 0;
  if (local < T) {
    gain = Smoothstep(local / T, &rate), gain_rate = rate / T;
  } else if (local > length - T) {
    gain = Smoothstep((length - local) / T, &rate), gain_rate = -rate / T;
  }
  (fitting ? fit_ : validation_).Evaluate(local, gain, gain_rate, &target->position, &target->velocity);
}

bool ExcitationRecorder::Tick() {
  const double now = robot_->time();
  const int arms = robot_->num_arms();
  if (!started_) {
    // start from where every arm is: wait for a sample of each
    start_.assign(arms, JointArray{});
    for (int i = 0; i < arms; ++i) {
      EncoderSample sample;
      if (!robot_->ReadEncoders(i, &sample)) return true;
      start_[i] = ToModelJoints(CountsToAngles(sample.counts, controller_.arm(i).settings().calibration));
    }
    started_ = true;
    start_time_ = now;
    const double T = settings_.period;
    log_.fit.start = now + settings_.to_start + 2 * T;
    log_.fit.end = log_.fit.start + settings_.fit_periods * T;
    log_.validation.start = log_.fit.end + 3 * T;
    log_.validation.end = log_.validation.start + settings_.validation_periods * T;
  }
  const double t = now - start_time_;
  for (int i = 0; i < arms; ++i) {
    Target(i, t, &targets_[i]);
    EncoderSample sample;
    if (!robot_->ReadEncoders(i, &sample)) continue;
    const MotorCommand command = controller_.arm(i).Update(sample, targets_[i]);
    robot_->SendCommand(i, command);
    if (log_.encoders[i].empty() || sample.time > log_.encoders[i].back().time) {
      log_.encoders[i].push_back(sample);
      log_.torques[i].push_back(command.torque);
    }
  }
  log_.end_time = now;
  return t < duration();
}

}  // namespace dexmpc
