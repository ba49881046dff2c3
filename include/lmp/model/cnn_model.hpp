// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/model/encodings.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// What CnnModel asks of its network (LocalMotionNet has it): a trunk that turns a patch into
/// features and a head that turns features and an encoded motion into an estimate, singly and
/// in batches, with a workspace per thread.
template <class N>
concept PatchNetwork = requires(const N& net, const typename N::Scalar* patch, typename N::Workspace& ws,
                                const typename N::Features& f, const typename N::Motion& m,
                                const std::vector<typename N::Motion>& ms,
                                std::vector<nn::Estimate<typename N::Scalar>>& out) {
  requires std::floating_point<typename N::Scalar>;
  { N::patch_size } -> std::convertible_to<int>;
  { net.features(patch, ws) } -> std::convertible_to<typename N::Features>;
  { net.head(f, m) } -> std::same_as<nn::Estimate<typename N::Scalar>>;
  { net.head(f, ms, out) };
};

/// How a CnnModel presents motions to its network: the pose whose patch the network sees, the
/// motions the data covers, and a motion's encoding as the network's motion input.
template <class E, class Net>
concept MotionEncoding = requires(const E& e, const typename E::State& q, const typename E::Motion& m) {
  { e.pose(q) } -> std::same_as<Pose2<double>>;
  { e.in_range(q, m) } -> std::same_as<bool>;
  { e.encode(q, m).template cast<typename Net::Scalar>() } -> std::convertible_to<typename Net::Motion>;
};

/// A local-motion model backed by a LocalMotionNet (Guzzi et al. 2020, Fig. 5): features(q)
/// cuts the robot-centred patch at q's pose from the heightmap and runs the network's trunk;
/// estimate() encodes the motion and runs the head (batched over many motions from one start).
/// A motion outside the encoding's range gets success 0 without a network call.
///
/// Copies share the network and the map (read-only) and each own their scratch buffers:
/// give every thread its own copy (planners copy the model they are given).
template <PatchNetwork Net, MotionEncoding<Net> Encoding>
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
