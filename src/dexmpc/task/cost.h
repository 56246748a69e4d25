/// \file
/// A task's cost, declared in the model's XML and evaluated from MuJoCo's sensors.
///
/// Each `<custom><text name="cost:NAME" data="..."/>` of the model is one term:
/// ```
///   weight * norm(residual)
/// ```
/// where the residual is the selected components of a sensor (or of the difference of two
/// sensors), or of the control vector. docs/task-format.md is the contract for the syntax.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/task/norm.h"

namespace dexmpc {

struct CostTerm {
  std::string name;           ///< NAME of "cost:NAME"
  bool is_control = false;    ///< residual taken from ctrl rather than sensordata
  int sensor = -1;            ///< residual = sensordata of `sensor` ...
  int minus_sensor = -1;      ///< ... minus that of `minus_sensor` (-1: none)
  std::vector<int> indices;   ///< for each residual component: its index in sensordata (or ctrl)
  std::vector<int> minus_indices;  ///< same for minus_sensor, or empty
  NormType norm = NormType::kQuadratic;
  double p = 0;               ///< smoothing of the norm
  double weight = 0;
  std::string description;    ///< the term's data string, for summaries

  int dim() const { return static_cast<int>(indices.size()); }
};

/// Scratch memory for Cost::Derivatives; allocated on first use for a size, reused after.
struct CostWorkspace {
  void Allocate(int nx, int nu);
  Eigen::VectorXd g;
  Eigen::MatrixXd h, jx, ju, hjx, hju;
};

class Cost {
 public:
  /// Reads every cost term of m. Throws InputError naming `file`, the `<text>` element and the
  /// problem (missing sensor, unknown norm, bad component, negative weight, ...).
  static Cost FromModel(const mjModel* m, const std::string& file);

  const std::vector<CostTerm>& terms() const { return terms_; }
  int num_terms() const { return static_cast<int>(terms_.size()); }
  int residual_dim() const { return residual_dim_; }
  int nu() const { return nu_; }

  /// Stacked residuals of every term (residual_dim() values) from sensordata and ctrl.
  void Residuals(const double* sensordata, const double* ctrl, double* residuals) const;

  /// The cost of stacked residuals; each term's weighted value into term_values if not null.
  double Value(const double* residuals, double* term_values) const;

  /// Gradient and Gauss-Newton Hessian of the cost, in the tangent space of the state (nx) and in
  /// the controls (nu), from the residuals and the sensor Jacobians:
  ///   sensor_x: nsensordata x nx, sensor_u: nsensordata x nu, both row-major (the C and D of
  ///   mjd_transitionFD). sensor_u may be null (no sensor depends on the controls).
  /// With include_control false, control terms are left out (the final cost of a trajectory).
  /// The Hessian of the angle norm is projected onto positive semidefinite matrices. No
  /// allocation once the workspace has been used for these sizes.
  void Derivatives(const double* residuals, const double* sensor_x, const double* sensor_u,
                   int nx, bool include_control, CostWorkspace* workspace,
                   Eigen::Ref<Eigen::VectorXd> cx,
                   Eigen::Ref<Eigen::VectorXd> cu, Eigen::Ref<Eigen::MatrixXd> cxx,
                   Eigen::Ref<Eigen::MatrixXd> cuu, Eigen::Ref<Eigen::MatrixXd> cux) const;

  /// As Value, but with control terms left out.
  double FinalValue(const double* residuals, double* term_values) const;

 private:
  std::vector<CostTerm> terms_;
  std::vector<int> offsets_;  // each term's first row in the stacked residuals
  int residual_dim_ = 0;
  int nu_ = 0;
};

}  // namespace dexmpc
