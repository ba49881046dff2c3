// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/unicycle.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// Motions as relative targets for planning over positions with the heading held fixed (the
/// rover setup, Guzzi et al. 2020 Sec. V-A): the motion from q1 to q2 is encoded as the target
/// (x forward, y left) in metres in the robot frame at `heading`. Targets nearer than
/// min_range or farther than max_range are outside what the data holds: infeasible.
struct FixedHeadingTargets {
  using State = Eigen::Vector2d;
  using Motion = Eigen::Vector2d;
  double heading = 0;
  double min_range = 0.15;
  double max_range = 0.5;

  [[nodiscard]] Pose2<double> pose(const State& q) const { return {q.x(), q.y(), heading}; }
  [[nodiscard]] bool in_range(const State& q1, const Motion& q2) const {
    const double d = (q2 - q1).norm();
    return d >= min_range && d <= max_range;
  }
  [[nodiscard]] Eigen::Vector2d encode(const State& q1, const Motion& q2) const {
    const Eigen::Vector2d d = q2 - q1;
    const double c = std::cos(heading), s = std::sin(heading);
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  }
};

/// Motions as unicycle controls held for a fixed time (the differential-drive setup, Sec. V-B),
/// encoded as (v / speed, omega) so that both inputs lie in [-1, 1]. Controls beyond the
/// limits the data was collected with are infeasible.
struct UnicycleControls {
  using State = Pose2<double>;
  using Motion = Twist;
  UnicycleLimits limits{};

  [[nodiscard]] Pose2<double> pose(const State& q) const { return q; }
  [[nodiscard]] bool in_range(const State&, const Motion& u) const {
    return std::abs(u.v) <= limits.speed * (1 + 1e-12) && std::abs(u.omega) <= limits.max_turn_rate * (1 + 1e-12);
  }
  [[nodiscard]] Eigen::Vector2d encode(const State&, const Motion& u) const { return {u.v / limits.speed, u.omega}; }
};

/// A local-motion model backed by a LocalMotionNet (Guzzi et al. 2020, Fig. 5): features(q)
/// cuts the robot-centred patch at q's pose from the heightmap and runs the network's trunk;
/// estimate() encodes the motion and runs the head (batched over many motions from one start).
/// A motion outside the encoding's range gets success 0 without a network call.
///
/// Copies share the network and the map (read-only) and each own their scratch buffers:
/// give every thread its own copy (planners copy the model they are given).
template <class Net, class Encoding>
class CnnModel {
 public:
  using State = typename Encoding::State;
  using Motion = typename Encoding::Motion;
  using Features = typename Net::Features;
  static constexpr int patch_size = Net::patch_size;

  /// \throws lmp::Error if the network or the map is missing.
  CnnModel(std::shared_ptr<const Net> net, std::shared_ptr<const Heightmap> map, PatchGeometry geometry,
           Encoding encoding = {})
      : net_(std::move(net)), map_(std::move(map)), geometry_(geometry), encoding_(std::move(encoding)) {
    if (!net_) throw Error("CnnModel: no network given");
    if (!map_) throw Error("CnnModel: no heightmap given");
  }
  CnnModel(const CnnModel& other)
      : net_(other.net_), map_(other.map_), geometry_(other.geometry_), encoding_(other.encoding_) {}
  CnnModel(CnnModel&&) noexcept = default;
  CnnModel& operator=(const CnnModel& other) {
    if (this != &other) *this = CnnModel(other);
    return *this;
  }
  CnnModel& operator=(CnnModel&&) noexcept = default;

  [[nodiscard]] const Net& network() const { return *net_; }
  [[nodiscard]] const Heightmap& map() const { return *map_; }
  [[nodiscard]] const PatchGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const Encoding& encoding() const { return encoding_; }

  /// The network's trunk on the patch at q's pose.
  [[nodiscard]] Features features(const State& q) const {
    const Pose2<double> p = encoding_.pose(q);
    extract_patch<patch_size>(*map_, {p.x, p.y}, p.theta, geometry_, scratch_->patch);
    return net_->features(scratch_->patch.data(), scratch_->workspace);
  }

  [[nodiscard]] bool in_range(const State& q, const Motion& u) const { return encoding_.in_range(q, u); }

  [[nodiscard]] MotionEstimate estimate(const Features& f, const State& q, const Motion& u) const {
    if (!encoding_.in_range(q, u)) return {0, 0};
    const auto e = net_->head(f, encoding_.encode(q, u).template cast<typename Net::Scalar>());
    return {double(e.success), double(e.regression)};
  }

  /// All motions from q in one batched head call.
  void estimate(const Features& f, const State& q, std::span<const Motion> motions, std::span<MotionEstimate> out) const {
    if (out.size() < motions.size()) throw Error("CnnModel::estimate: the output span is shorter than the motions");
    auto& inputs = scratch_->motions;
    auto& outputs = scratch_->estimates;
    inputs.clear();
    for (const Motion& u : motions) inputs.push_back(encoding_.encode(q, u).template cast<typename Net::Scalar>());
    outputs.resize(inputs.size());
    net_->head(f, inputs, outputs);
    for (std::size_t i = 0; i < motions.size(); ++i) {
      out[i] = encoding_.in_range(q, motions[i]) ? MotionEstimate{double(outputs[i].success), double(outputs[i].regression)}
                                                 : MotionEstimate{0, 0};
    }
  }

 private:
  struct Scratch {
    Patch<patch_size> patch;
    typename Net::Workspace workspace;
    std::vector<typename Net::Motion> motions;
    std::vector<nn::Estimate<typename Net::Scalar>> estimates;
  };

  std::shared_ptr<const Net> net_;
  std::shared_ptr<const Heightmap> map_;
  PatchGeometry geometry_;
  Encoding encoding_;
  std::unique_ptr<Scratch> scratch_ = std::make_unique<Scratch>();
};

}  // namespace lmp
