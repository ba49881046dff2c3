// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/error.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/nearest/concepts.hpp>
#include <lmp/nearest/kd_tree.hpp>
#include <lmp/planner/budget.hpp>
#include <lmp/planner/core.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/random.hpp>
#include <lmp/space/control.hpp>

namespace lmp {

/// Run-time knobs of Sst.
struct SstParams {
  std::size_t controls = 10;      ///< K: controls drawn at the selected node per iteration
  double selection_radius = 0.2;  ///< best-near selection radius (OMPL's default)
  /// Witness radius (OMPL's default). Keep it below the length of one motion in the space's
  /// metric: a node nearer than that to its parent shares the parent's witness and, costing
  /// more, is always pruned.
  double pruning_radius = 0.1;
  double goal_bias = 0.05;        ///< chance of sampling the goal state
  double tau = 0.98;              ///< feasibility: an edge needs success probability > tau
  std::uint64_t seed = 0;
  Budget budget{.max_iterations = 10'000};
};

/// SST (Li, Littlefield & Bekris 2016) over local motions, in the variant of Guzzi et al. 2020:
/// each iteration samples a state, selects the cheapest active node within the selection radius
/// of it (else the nearest active node), draws K controls there, estimates all K motions from
/// one features() call in one batch, and keeps the feasible motion (success > tau) whose end
/// state lies nearest the sample. The new node survives only if it is the cheapest node near
/// its witness (within the pruning radius); the node it beats turns inactive and, once it has
/// no children, is removed with every inactive ancestor left childless. Anytime: the best
/// solution is kept until the budget ends.
/// \note One planner per thread; the model and the system may be shared read-only.
template <ControlSystem Sys, class M, EdgeCost C, class Nearest = KdTreeIndex<typename Sys::Space>>
  requires MotionModel<M, typename Sys::State, typename Sys::Control> &&
           RemovableNearestIndex<Nearest, typename Sys::Space>
class Sst {
 public:
  using Space = typename Sys::Space;
  using State = typename Sys::State;
  using Control = typename Sys::Control;

  Sst(Sys system, M model, C cost, SstParams params = {})
      : system_(std::move(system)), model_(std::move(model)), cost_(std::move(cost)), params_(params) {
    detail::check_sampling_params(params.goal_bias, params.tau);
    if (params.controls == 0) throw Error("planner: Sst needs at least one control per iteration");
    for (const auto& [value, what] : {std::pair{params.selection_radius, "selection radius"},
                                      std::pair{params.pruning_radius, "pruning radius"}}) {
      if (!std::isfinite(value) || !(value >= 0)) {
        throw Error(std::string("planner: the ") + what + " must be finite and non-negative, got " + std::to_string(value));
      }
    }
  }

  ControlPlan<State, Control> solve(const State& start, const Goal<State>& goal) {
    const Space& space = system_.space();
    detail::check_query(space, start, goal);
    Rng rng(params_.seed);
    tree_.clear();
    free_.clear();
    Nearest active(space), witnesses(space);
    active_node_.clear();
    witness_rep_.clear();
    ControlPlan<State, Control> best;
    PlannerStats stats;
    detail::BudgetTracker tracker(params_.budget);

    add_node(active, {.state = start, .parent = 0});
    witnesses.add(start);
    witness_rep_.push_back(0);
    const auto improve = [&](std::size_t node) {
      if (!reaches(space, goal, node_at(node).state) || !(node_at(node).cost < best.cost)) return;
      if (!best.solved) stats.first_solution_seconds = tracker.wall_seconds();
      best.states.clear(), best.estimates.clear(), best.edge_costs.clear(), best.controls.clear();
      detail::extract_path(tree_, node, best);
      stats.cost_trace.push_back({stats.iterations, tracker.wall_seconds(), best.cost});
    };
    improve(0);

    const auto progress = [&] {
      return PlanningProgress{.iterations = stats.iterations, .tree_size = tree_.size() - free_.size(), .best_cost = best.cost};
    };
    while (!tracker.exhausted(progress())) {
      ++stats.iterations;
      const State sample = detail::sample_with_goal_bias(space, goal, params_.goal_bias, rng);
      const std::size_t from = select(active, sample);
      const auto motion = expand(from, sample, rng, stats);
      if (!motion) continue;
      const auto added = keep_if_cheapest_near_witness(active, witnesses, from, *motion, stats);
      if (added) improve(*added);
    }
    stats.tree_size = tree_.size() - free_.size();
    stats.seconds = tracker.wall_seconds();
    tracker.finish(progress());
    best.stats = stats;
    return best;
  }

  /// The edges of the last solve()'s tree (live nodes only).
  [[nodiscard]] std::vector<TreeEdge<State>> tree_edges() const { return detail::tree_edges(tree_); }

 private:
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  struct Node {
    State state;
    std::size_t parent = 0;
    Control control{};
    MotionEstimate incoming{1, 0};
    double edge_cost = 0;
    double cost = 0;
    std::size_t children = 0;
    std::size_t active_id = none;  ///< its number in the active index while active
    bool alive = true;             ///< false once removed; the slot is then reused
    std::optional<typename M::Features> features{};
  };

  const Node& node_at(std::size_t i) const { return tree_[i]; }

  std::size_t add_node(Nearest& active, Node node) {
    std::size_t id;
    if (free_.empty()) {
      id = tree_.size();
      tree_.push_back(std::move(node));
    } else {
      id = free_.back();
      free_.pop_back();
      tree_[id] = std::move(node);
    }
    if (id != 0) ++tree_[tree_[id].parent].children;
    tree_[id].active_id = active.add(tree_[id].state);
    active_node_.push_back(id);
    return id;
  }

  // The cheapest active node within the selection radius of the sample, else the nearest one.
  std::size_t select(const Nearest& active, const State& sample) {
    active.within(sample, params_.selection_radius, near_);
    if (near_.empty()) return active_node_[active.nearest(sample)];
    std::size_t best = active_node_[near_.front()];
    for (const std::size_t a : near_) {
      if (tree_[active_node_[a]].cost < tree_[best].cost) best = active_node_[a];
    }
    return best;
  }

  /// A candidate motion out of a node: its control, where it ends and its estimate.
  struct Candidate {
    Control control;
    State end;
    MotionEstimate estimate;
  };

  // K controls from node `from`; those that stay in bounds and in the model's range are
  // estimated in one batch, and the feasible one (success > tau) ending nearest the sample wins.
  std::optional<Candidate> expand(std::size_t from, const State& sample, Rng& rng, PlannerStats& stats) {
    const State& q = tree_[from].state;
    controls_.clear(), ends_.clear();
    for (std::size_t k = 0; k < params_.controls; ++k) {
      const Control u = system_.sample_control(rng);
      const State end = system_.propagate(q, u);
      if (!system_.space().contains(end) || !in_range(model_, q, u)) {
        ++stats.rejected_out_of_range;
        continue;
      }
      controls_.push_back(u), ends_.push_back(end);
    }
    if (controls_.empty()) return std::nullopt;
    estimates_.resize(controls_.size());
    estimate_all<M, State, Control>(model_, features(from, stats), q, controls_, estimates_);
    stats.estimate_calls += controls_.size();
    std::optional<Candidate> chosen;
    double chosen_distance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < controls_.size(); ++k) {
      if (!(estimates_[k].success > params_.tau)) {
        ++stats.rejected_infeasible;
        continue;
      }
      const double d = system_.space().distance(ends_[k], sample);
      if (d < chosen_distance) chosen = Candidate{controls_[k], ends_[k], estimates_[k]}, chosen_distance = d;
    }
    return chosen;
  }

  // The witness test: the motion's end joins the tree only if it is the cheapest node near its
  // witness (a new witness if none lies within the pruning radius); the node it beats turns
  // inactive. Returns the new node, if any.
  std::optional<std::size_t> keep_if_cheapest_near_witness(Nearest& active, Nearest& witnesses, std::size_t from,
                                                           const Candidate& m, PlannerStats& stats) {
    const Space& space = system_.space();
    const double edge_cost = cost_(m.estimate, space.distance(tree_[from].state, m.end));
    const double cost = tree_[from].cost + edge_cost;
    std::size_t witness = witnesses.nearest(m.end);
    if (space.distance(m.end, witnesses.state(witness)) > params_.pruning_radius) {
      witness = witnesses.add(m.end);
      witness_rep_.push_back(none);
    }
    const std::size_t rep = witness_rep_[witness];
    if (rep != none && !(cost < tree_[rep].cost)) return std::nullopt;
    const std::size_t added = add_node(active, {.state = m.end, .parent = from, .control = m.control,
                                                .incoming = m.estimate, .edge_cost = edge_cost, .cost = cost});
    witness_rep_[witness] = added;
    if (rep != none) deactivate(active, rep, stats);
    return added;
  }

  const typename M::Features& features(std::size_t i, PlannerStats& stats) {
    return detail::cached_features(tree_[i], model_, stats);
  }

  // Node i loses its witness: it leaves the active set (and is never selected again), and goes
  // with its inactive ancestors as long as they have no children left.
  void deactivate(Nearest& active, std::size_t i, PlannerStats& stats) {
    active.remove(tree_[i].active_id);
    tree_[i].active_id = none;
    tree_[i].features.reset();
    while (i != 0 && tree_[i].children == 0 && tree_[i].active_id == none) {
      const std::size_t parent = tree_[i].parent;
      tree_[i].alive = false;
      free_.push_back(i);
      ++stats.pruned;
      --tree_[parent].children;
      i = parent;
    }
  }

  Sys system_;
  M model_;
  C cost_;
  SstParams params_;
  std::vector<Node> tree_;
  std::vector<std::size_t> free_;         ///< slots of removed nodes
  std::vector<std::size_t> active_node_;  ///< active-index number -> node
  std::vector<std::size_t> witness_rep_;  ///< witness -> its representative node, or none
  // Scratch of one iteration, kept to reuse its memory.
  std::vector<std::size_t> near_;
  std::vector<Control> controls_;
  std::vector<State> ends_;
  std::vector<MotionEstimate> estimates_;
};

}  // namespace lmp
