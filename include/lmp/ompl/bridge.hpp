// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// lmp models in OMPL planners (target lmp::ompl, built where OMPL is found: Debian libompl-dev).
// Not part of lmp/lmp.hpp: it needs OMPL's headers and library.

#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/unicycle.hpp>

namespace lmp::ompl {

namespace ob = ::ompl::base;
namespace oc = ::ompl::control;

/// An OMPL state as lmp's: R^2 states as Eigen::Vector2d, SE(2) states as Pose2.
inline Eigen::Vector2d to_vector2(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}
inline Pose2<double> to_pose2(const ob::State* s) {
  const auto* q = s->as<ob::SE2StateSpace::StateType>();
  return {q->getX(), q->getY(), q->getYaw()};
}

/// A local-motion model seen from OMPL: the estimate of the motion between two OMPL states,
/// with the last answer kept, so that a planner that checks a motion and then asks its cost
/// (OMPL's RRT*, PRM*) pays for one model call, not two. One per planner: not thread-safe.
template <class Model, class State = typename Model::State>
class MotionEstimator {
 public:
  using Convert = std::function<State(const ob::State*)>;

  MotionEstimator(Model model, Convert convert) : model_(std::move(model)), convert_(std::move(convert)) {}

  /// The estimate of the motion from a to b (directional: a to b, not b to a).
  MotionEstimate operator()(const ob::State* a, const ob::State* b) const {
    const State qa = convert_(a), qb = convert_(b);
    if (has_last_ && qa == last_a_ && qb == last_b_) return last_;
    ++model_calls_;
    last_ = in_range(model_, qa, qb) ? model_.estimate(model_.features(qa), qa, qb) : MotionEstimate{0, 0};
    last_a_ = qa, last_b_ = qb, has_last_ = true;
    return last_;
  }

  [[nodiscard]] std::size_t model_calls() const { return model_calls_; }
  [[nodiscard]] const Model& model() const { return model_; }

 private:
  Model model_;
  Convert convert_;
  mutable State last_a_{}, last_b_{};
  mutable MotionEstimate last_{};
  mutable bool has_last_ = false;
  mutable std::size_t model_calls_ = 0;
};

/// OMPL's motion validity from an lmp model: a motion is valid if its success probability
/// exceeds tau (Guzzi et al. 2020: edges below the threshold are discarded).
template <class Estimator>
class MotionValidator : public ob::MotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<Estimator> estimator, double tau)
      : ob::MotionValidator(si), estimator_(std::move(estimator)), tau_(tau) {}

  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = (*estimator_)(a, b).success > tau_;
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  /// A local motion succeeds or fails as a whole: the last valid state of a failed one is its start.
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last.first) si_->copyState(last.first, a);
      last.second = 0;
    }
    return ok;
  }

 private:
  std::shared_ptr<Estimator> estimator_;
  double tau_;
};

/// OMPL's optimisation objective from an lmp model and an lmp edge cost (SurvivalRisk: -log p,
/// ExpectedDuration): the cost of a path is the sum of its motions' costs. Not symmetric, since
/// local motions are directional.
template <class Estimator, EdgeCost Cost = SurvivalRisk>
class Objective : public ob::OptimizationObjective {
 public:
  Objective(const ob::SpaceInformationPtr& si, std::shared_ptr<Estimator> estimator, Cost cost = {})
      : ob::OptimizationObjective(si), estimator_(std::move(estimator)), cost_(std::move(cost)) {
    description_ = "lmp local-motion cost";
  }
  bool isSymmetric() const override { return false; }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    const MotionEstimate e = (*estimator_)(a, b);
    return ob::Cost(e.success > 0 ? cost_(e, 0.0) : std::numeric_limits<double>::infinity());
  }

 private:
  std::shared_ptr<Estimator> estimator_;
  Cost cost_;
};

/// OMPL control planners (SST, RRT, KPIECE) with a unicycle model of lmp (the diffdrive's
/// CnnModel, controls (v, omega) held for `duration`): propagates the exact arc, and marks a
/// motion whose success probability is not above tau invalid by leaving its end unset (NaN
/// position), which OMPL's state validity checker (`valid_end`) rejects. v is snapped to
/// +-speed, the two speeds lmp's data holds.
template <class Model>
class UnicyclePropagator : public oc::StatePropagator {
 public:
  UnicyclePropagator(const oc::SpaceInformationPtr& si, Model model, double tau, UnicycleLimits limits = {})
      : oc::StatePropagator(si), model_(std::move(model)), tau_(tau), limits_(limits) {}

  void propagate(const ob::State* from, const oc::Control* control, double, ob::State* to) const override {
    const Pose2<double> q = to_pose2(from);
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    const Twist twist{u[0] < 0 ? -limits_.speed : limits_.speed, u[1]};
    ++model_calls_;
    const bool feasible = model_.estimate(model_.features(q), q, twist).success > tau_;
    const Pose2<double> end = unicycle_arc(q, twist, limits_.duration);
    auto* t = to->as<ob::SE2StateSpace::StateType>();
    t->setXY(feasible ? end.x : std::numeric_limits<double>::quiet_NaN(), end.y);
    t->setYaw(end.theta);
  }
  bool canPropagateBackward() const override { return false; }

  /// For setStateValidityChecker: within the bounds and not marked infeasible.
  static bool valid_end(const ob::SpaceInformation& si, const ob::State* s) {
    return std::isfinite(s->as<ob::SE2StateSpace::StateType>()->getX()) && si.satisfiesBounds(s);
  }

  [[nodiscard]] std::size_t model_calls() const { return model_calls_; }

 private:
  Model model_;
  double tau_;
  UnicycleLimits limits_;
  mutable std::size_t model_calls_ = 0;
};

}  // namespace lmp::ompl
