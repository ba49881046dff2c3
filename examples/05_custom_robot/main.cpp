// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// A robot lmp has never heard of, defined entirely in this file, through the whole pipeline:
// it collects a dataset in its own simulator, trains a network of its own shape, plans with
// RRT, writes and reads back its plan file, and runs the paper's path experiment.
//
// The crawler turns in place to face its next waypoint, then crawls straight to it. It climbs
// smooth slopes but tips over on a step higher than about 4 cm. So a motion's outcome depends
// on the heading the crawler arrives with: the planner's states carry it (its own space), the
// network sees the patch in that heading and the target as a turn and a distance (its own
// encoding and its own network: 32 x 32 patches, two convolutions, 3 motion inputs).
//
//   lmp_example_custom_robot DIR [MOTIONS [ITERATIONS]]   (the dataset is written to DIR/data)
#include <lmp/cost/edge_costs.hpp>
#include <lmp/data/collect.hpp>
#include <lmp/data/training_set.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/experiment/pairs.hpp>
#include <lmp/experiment/paths.hpp>
#include <lmp/model/cnn_model.hpp>
#include <lmp/model/setup.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/parallel.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/random.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/so2.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

namespace crawler {

// ---- The robot's states and its space --------------------------------------------------------

/// Where the crawler is and which way it faces: the heading it arrived with.
struct State {
  double x = 0, y = 0, theta = 0;
  [[nodiscard]] Eigen::Vector2d position() const { return {x, y}; }
};

/// States over a rectangle, compared by position (the crawler turns on the spot, so a heading
/// costs no distance); steering towards a state arrives facing the direction of travel.
struct Space {
  using Scalar = double;
  using State = crawler::State;
  static constexpr int dimension = 2;
  static constexpr int embedding_dimension = 2;
  static constexpr bool embedding_is_isometric = true;
  lmp::Box<double, 2> box;

  [[nodiscard]] double distance(const State& a, const State& b) const { return (a.position() - b.position()).norm(); }
  [[nodiscard]] State steer(const State& from, const State& to, double length) const {
    const Eigen::Vector2d d = to.position() - from.position();
    const double n = d.norm();
    if (n == 0) return from;
    const Eigen::Vector2d p = from.position() + std::min(1.0, length / n) * d;
    return {p.x(), p.y(), std::atan2(d.y(), d.x())};
  }
  [[nodiscard]] State sample(lmp::Rng& rng) const {
    return {lmp::uniform(rng, box.lower().x(), box.upper().x()), lmp::uniform(rng, box.lower().y(), box.upper().y()),
            lmp::uniform(rng, -M_PI, M_PI)};
  }
  [[nodiscard]] bool contains(const State& q) const { return box.contains(q.position()); }
  [[nodiscard]] Eigen::Vector2d embed(const State& q) const { return q.position(); }
};

// ---- Its simulator --------------------------------------------------------------------------

inline constexpr std::array<std::string_view, 3> failure_names{"none", "tipped", "off_map"};

/// The crawler's physics, kinematically: turning at 1 rad/s, crawling at 0.1 m/s plus 20 s per
/// metre climbed, tipping over where the ground rises or falls more than 2 cm within 1 cm.
struct Simulator {
  const lmp::Heightmap& map;

  [[nodiscard]] lmp::sim::SegmentRun move(const State& from, const Eigen::Vector2d& to) const {
    const Eigen::Vector2d d = to - from.position();
    const double heading = std::atan2(d.y(), d.x()), length = d.norm();
    lmp::sim::SegmentRun out{false, 0, std::abs(lmp::angle_difference(from.theta, heading)), {from.x, from.y, heading}};
    const int steps = std::max(1, int(std::ceil(length / 0.01)));
    double previous = map.height_at(from.x, from.y);
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Vector2d p = from.position() + (double(k) / steps) * d;
      if (!map.contains(p.x(), p.y())) return out.failure = 2, out;
      const double h = map.height_at(p.x(), p.y());
      if (std::abs(h - previous) > 0.02) return out.failure = 1, out;
      out.duration += length / steps / 0.1 + 20 * std::max(0.0, h - previous);
      out.end = {p.x(), p.y(), heading};
      previous = h;
    }
    out.success = true;
    return out;
  }

  /// Runs a path from its first state, waypoint by waypoint, until a motion fails.
  [[nodiscard]] lmp::sim::PlanRun run(const std::vector<State>& path) const {
    lmp::sim::PlanRun run{.segments = {}, .planned = path.size() - 1};
    State at = path.front();
    for (std::size_t k = 1; k < path.size(); ++k) {
      run.segments.push_back(move(at, path[k].position()));
      if (!run.segments.back().success) break;
      at = {run.segments.back().end.x, run.segments.back().end.y, run.segments.back().end.theta};
    }
    return run;
  }
};

// ---- Its motion encoding and network --------------------------------------------------------

/// A motion to a nearby state, as the network sees it: the turn (its cosine and sine) and the
/// distance, from the crawler's heading. Targets 5-30 cm away, as in the data.
struct Targets {
  using State = crawler::State;
  using Motion = crawler::State;
  [[nodiscard]] lmp::Pose2<double> pose(const State& q) const { return {q.x, q.y, q.theta}; }
  [[nodiscard]] bool in_range(const State& q1, const Motion& q2) const {
    const double d = (q2.position() - q1.position()).norm();
    return d >= 0.05 && d <= 0.3;
  }
  [[nodiscard]] Eigen::Vector3d encode(const State& q1, const Motion& q2) const {
    const Eigen::Vector2d d = q2.position() - q1.position();
    const double turn = lmp::angle_difference(q1.theta, std::atan2(d.y(), d.x()));
    return {std::cos(turn), std::sin(turn), d.norm()};
  }
};

/// 32 x 32 patches (2 cm) -> conv 3x3 (8) -> pool -> ReLU -> conv 3x3 (8) -> pool -> ReLU
/// -> fc 32 -> ReLU; the head takes the 3 motion inputs.
struct NetArch {
  static constexpr std::string_view name = "CrawlerNet";
  static constexpr int patch_size = 32;
  static constexpr int motion_size = 3;
  using Conv1 = lmp::nn::Conv2d<lmp::nn::Shape<1, 32, 32>, 8, 3>;
  using Pool1 = lmp::nn::MaxPool2d<Conv1::Out, 2>;
  using Conv2 = lmp::nn::Conv2d<Pool1::Out, 8, 3>;
  using Pool2 = lmp::nn::MaxPool2d<Conv2::Out, 2>;
  using Trunk = lmp::nn::Sequential<Conv1, Pool1, lmp::nn::Relu<Pool1::Out>, Conv2, Pool2, lmp::nn::Relu<Pool2::Out>,
                                    lmp::nn::Flatten<Pool2::Out>, lmp::nn::Linear<Pool2::Out::size, 32>,
                                    lmp::nn::Relu<lmp::nn::Shape<32>>>;
  static constexpr std::array<std::string_view, 3> trunk_names{"conv1", "conv2", "fc"};
  static constexpr int hidden1 = 32;
  static constexpr int hidden2 = 16;
  static constexpr int head_dropout_percent = 0;
};

// ---- The setup: what lmp needs to know about the robot --------------------------------------

struct Setup {
  static constexpr std::string_view name = "crawler";
  using Net = lmp::nn::LocalMotionNet<NetArch, float>;
  using Model = lmp::CnnModel<Net, Targets>;
  using Space = crawler::Space;
  static constexpr lmp::PatchGeometry geometry{.resolution = 0.02, .subtract_centre_height = true};
  static constexpr double tau = 0.9;
  static constexpr double goal_tolerance = 0.15;
  static constexpr std::array<std::string_view, 3> state_fields{"x", "y", "heading"};
  static constexpr std::size_t motion_values = 2;  // recorded: the target, x forward and y left
  static constexpr std::string_view motion_meaning = "target x forward, y left (m, crawler frame)";
  static constexpr std::string_view regression_meaning = "duration (s), 0 on failure";
  static constexpr bool regression_on_failure = false;
  static constexpr auto failure_names = crawler::failure_names;
  static constexpr bool mirror_symmetric = true;  // it meets the mirrored step as the step

  static Net::Motion network_motion(std::span<const double> target) {
    const double turn = std::atan2(target[1], target[0]);
    return Eigen::Vector3d(std::cos(turn), std::sin(turn), std::hypot(target[0], target[1])).cast<float>();
  }
  static Net::Motion mirror(const Net::Motion& m) { return {m[0], -m[1], m[2]}; }
  // The duration's squared error (durations of 0.5-6 s) weighs a tenth against the cross-entropy.
  static constexpr lmp::TrainingDefaults training{.regression_weight = 0.1};
};
static_assert(lmp::RobotSetup<Setup>);

const lmp::PlanFields<State> plan_fields{{Setup::state_fields.begin(), Setup::state_fields.end()},
                                         [](const State& q) { return std::vector<double>{q.x, q.y, q.theta}; }};

// ---- Its data -------------------------------------------------------------------------------

/// Six 3 m terraced terrains, their steps 4-10 cm high.
std::vector<lmp::data::TerrainRef> terrains() {
  std::vector<lmp::data::TerrainRef> out;
  const auto splits = lmp::data::split_terrains(6);
  for (std::size_t t = 0; t < 6; ++t) {
    lmp::data::TerrainRef ref{.generator = "family", .split = splits[t]};
    ref.family = {.family = lmp::TerrainFamily::steps, .size = 3, .cells = 150, .max_height = t % 2 ? 0.3 : 0.2,
                  .seed = 100 + t};
    out.push_back(ref);
  }
  return out;
}

/// The collection protocol (a data::ChunkCollector): random poses 0.4 m inside the map,
/// targets 5-30 cm away in any direction.
std::vector<lmp::data::MotionRecord> collect(const lmp::Heightmap& map, const lmp::data::Manifest& m, std::size_t c) {
  lmp::Rng rng(m.chunk_seed(c));
  const Simulator simulator{map};
  std::vector<lmp::data::MotionRecord> records;
  for (std::size_t i = 0; i < m.chunk_size(c); ++i) {
    const State q{lmp::uniform(rng, 0.4, 2.6), lmp::uniform(rng, 0.4, 2.6), lmp::uniform(rng, -M_PI, M_PI)};
    const double d = lmp::uniform(rng, 0.05, 0.3), a = lmp::uniform(rng, -M_PI, M_PI);
    const auto o = simulator.move(q, q.position() + d * Eigen::Vector2d(std::cos(q.theta + a), std::sin(q.theta + a)));
    records.push_back({std::uint32_t(m.chunk_terrain(c)), q.x, q.y, q.theta, {d * std::cos(a), d * std::sin(a)},
                       o.success, o.success ? o.duration : 0.0, o.failure});
  }
  return records;
}

}  // namespace crawler

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [MOTIONS [ITERATIONS]]\n", argv[0]);
    return 2;
  }
  using Setup = crawler::Setup;
  const std::filesystem::path dir = argv[1];
  const std::size_t motions = argc > 2 ? std::size_t(std::atoll(argv[2])) : 12'000;
  const std::size_t iterations = argc > 3 ? std::size_t(std::atoll(argv[3])) : 10000;
  const int threads = 2;

  // 1. Collect: resumable chunks, any thread count, the same bytes for the same seed.
  lmp::data::Manifest manifest = lmp::data::Manifest::of<Setup>();
  manifest.seed = 1;
  manifest.motions = motions;
  manifest.motions_per_chunk = 500;
  manifest.terrains = crawler::terrains();
  const lmp::data::DatasetDirectory data(dir / "data");
  data.create_or_check(manifest);
  lmp::data::collect_chunks(data, manifest, lmp::data::plan_shard(data, manifest).missing, threads, crawler::collect);
  const lmp::data::Dataset dataset = lmp::data::read_dataset(dir / "data");
  std::size_t successes = 0;
  for (const auto& r : dataset.motions) successes += r.success;
  std::printf("collected %zu crawler motions, %.1f%% successful\n", dataset.motions.size(),
              100.0 * double(successes) / double(dataset.motions.size()));

  // 2. Train, and measure on the terrains it never saw.
  const lmp::data::TrainingSet<Setup> set(dataset);
  auto net = std::make_shared<Setup::Net>();
  const auto epochs = lmp::data::fit<Setup>(*net, set, {.epochs = 8, .seed = 1, .threads = threads}, {}, {});
  const auto evaluation = set.split(lmp::data::Split::evaluation);
  const auto scores = lmp::data::score<Setup>(*net, set, evaluation, threads).second;
  std::vector<bool> labels;
  for (const std::size_t i : evaluation) labels.push_back(dataset.motions[i].success);
  const double auc = lmp::roc_auc(scores, labels);
  std::printf("trained %s (%zu parameters, %zu epochs): evaluation AUC %.3f\n", Setup::Net::Arch::name.data(),
              Setup::Net::parameter_count, epochs.size(), auc);

  // 3. Plan on an evaluation terrain. RRT, not RRT*: rewiring would change a node's heading
  // and so the estimates of the motions from it.
  auto map = std::make_shared<const lmp::Heightmap>(manifest.terrains[4].make());  // evaluation, steps of 3-7 cm
  const Setup::Model model(net, map, Setup::geometry);
  const Setup::Space space{lmp::Box<double, 2>({0.4, 0.4}, {2.6, 2.6})};
  using Planner = lmp::Rrt<Setup::Space, Setup::Model, lmp::SurvivalRisk>;
  const auto plan_between = [&](const crawler::State& start, const Eigen::Vector2d& goal, std::uint64_t seed) {
    Planner rrt(space, model, {},
                {.range = 0.25, .tau = Setup::tau, .seed = seed,
                 .budget = {.max_iterations = iterations, .stop_at_first_solution = false}});
    return rrt.solve(start, {{goal.x(), goal.y(), 0}, Setup::goal_tolerance});
  };
  const auto plan = plan_between({0.5, 0.5, 0}, {2.5, 2.5}, 1);
  if (!plan.solved) {
    std::printf("no path found within the budget\n");
    return 3;
  }

  // 4. Its plan file, written and read back.
  lmp::write_json(dir / "plan.json", lmp::plan_json(Setup::name, plan, crawler::plan_fields));
  const lmp::PlanFile file = lmp::read_plan_json(dir / "plan.json");
  const crawler::Simulator simulator{*map};
  std::vector<crawler::State> read_back;
  for (const auto& s : file.states) read_back.push_back({s[0], s[1], s[2]});
  if (file.setup != Setup::name || read_back.size() != plan.states.size()) {
    std::fprintf(stderr, "the plan file did not read back as written\n");
    return 1;
  }
  const bool ran = simulator.run(read_back).success();
  std::printf("path of %zu motions: success probability %.3f; plan.json read back as %zu %s states of (%s, %s, %s); "
              "the path %s in the simulator\n",
              plan.estimates.size(), plan.success_probability(), file.states.size(), file.setup.c_str(),
              file.state_fields[0].c_str(), file.state_fields[1].c_str(), file.state_fields[2].c_str(),
              ran ? "succeeded" : "failed");

  // 5. The path experiment: random pairs, each planned and run; Table I and the calibration.
  lmp::Rng rng(7);
  const auto pairs = lmp::experiment::random_pairs(*map, lmp::experiment::inside_margin(*map, 0.4), 16, 1.2, rng);
  std::vector<lmp::experiment::PathTrial> trials(pairs.size());
  lmp::parallel_for(pairs.size(), threads, [&](std::size_t i) {
    const auto& [start, goal] = pairs[i];
    trials[i] = lmp::experiment::path_trial(plan_between({start.x(), start.y(), 0}, goal, 10 + i),
                                            [&](const auto& p) { return simulator.run(p.states); });
  });
  const auto report = lmp::experiment::analyse(trials);
  double predicted = 0;
  for (const double p : report.path_predicted) predicted += p;
  std::printf("experiment: %zu of %zu pairs solved, executed success %.0f%% (predicted %.0f%%), motion AUC %s\n",
              report.solved, report.trials, 100 * report.executed_success_rate(),
              report.solved ? 100 * predicted / double(report.solved) : 0.0,
              report.motions.auc ? std::to_string(*report.motions.auc).c_str() : "n/a (every motion alike)");
  if (auc < 0.8) {
    std::fprintf(stderr, "the trained network does not tell the crawler's steps apart (AUC %.3f < 0.8)\n", auc);
    return 1;
  }
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
