// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The Python module `lmp` (pybind11): heightmaps to and from numpy, terrains, batched patches,
// networks with batched predict, planning for each setup, datasets with their patches, and the
// differential drive's simulator. C++ work runs with the GIL released; lmp::Error becomes
// lmp.Error (a ValueError) with lmp's message, and arrays of the wrong shape or kind raise
// before any C++ sees them.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/data/training_set.hpp>
#include <lmp/error.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/sim/diffdrive.hpp>
#include <lmp/sim/failure.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/sim/rover.hpp>
#endif
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/terrain/patch.hpp>
#include <lmp/terrain/terrain_families.hpp>
#include <lmp/version.hpp>

namespace py = pybind11;

namespace {

template <class T>
using Array = py::array_t<T, py::array::c_style | py::array::forcecast>;

// An array of real numbers as a C-contiguous array of T (converted and copied if it is another
// real type or not contiguous), with the given number of dimensions and, where not -1, sizes.
// \throws py::type_error / py::value_error naming the argument.
template <class T>
Array<T> real_array(const py::handle& object, const char* name, std::vector<py::ssize_t> shape) {
  const py::array a = py::array::ensure(object);
  if (!a || !(a.dtype().kind() == 'f' || a.dtype().kind() == 'i' || a.dtype().kind() == 'u')) {
    throw py::type_error(std::string(name) + ": expected an array of real numbers");
  }
  auto out = Array<T>::ensure(a);
  std::string want = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + (shape[i] < 0 ? std::string("n") : std::to_string(shape[i]));
  want += shape.size() == 1 ? ",)" : ")";
  if (out.ndim() != py::ssize_t(shape.size())) throw py::value_error(std::string(name) + ": expected shape " + want);
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] >= 0 && out.shape(py::ssize_t(i)) != shape[i]) throw py::value_error(std::string(name) + ": expected shape " + want);
  }
  return out;
}

template <class T>
void require_finite(const Array<T>& a, const char* name) {
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a.data()[i])) throw py::value_error(std::string(name) + ": non-finite value at flat index " + std::to_string(i));
  }
}

lmp::Heightmap heightmap_from_numpy(const py::handle& heights, double resolution, std::pair<double, double> origin) {
  const auto a = real_array<float>(heights, "heights", {-1, -1});
  lmp::HeightArray h(a.shape(0), a.shape(1));
  std::copy(a.data(), a.data() + a.size(), h.data());
  return lmp::Heightmap(std::move(h), resolution, {origin.first, origin.second});  // checks finiteness
}

py::array_t<float> heights_to_numpy(const lmp::Heightmap& map) {
  py::array_t<float> out({map.rows(), map.cols()});
  std::copy(map.heights().data(), map.heights().data() + map.heights().size(), out.mutable_data());
  return out;
}

// The setups by name.
template <class F>
auto with_setup(const std::string& setup, F f) {
  if (setup == lmp::RoverSetup::name) return f(lmp::RoverSetup{});
  if (setup == lmp::RoverSe2Setup::name) return f(lmp::RoverSe2Setup{});
  if (setup == lmp::DiffDriveSetup::name) return f(lmp::DiffDriveSetup{});
  throw py::value_error("setup must be 'rover', 'rover-se2' or 'diffdrive', got '" + setup + "'");
}

// Robot-centred patches of the setup at poses [n, 3] (x, y, theta), as [n, s, s] float32.
py::array_t<float> patches(const lmp::Heightmap& map, const py::handle& poses, const std::string& setup) {
  const auto q = real_array<double>(poses, "poses", {-1, 3});
  require_finite(q, "poses");
  return with_setup(setup, [&](auto s) {
    using Setup = decltype(s);
    constexpr int size = Setup::Net::patch_size;
    const py::ssize_t n = q.shape(0);
    py::array_t<float> out({n, py::ssize_t(size), py::ssize_t(size)});
    float* dst = out.mutable_data();
    const double* p = q.data();
    {
      py::gil_scoped_release release;
      lmp::Patch<size> patch;
      for (py::ssize_t i = 0; i < n; ++i) {
        lmp::extract_patch<size>(map, {p[3 * i], p[3 * i + 1]}, p[3 * i + 2], Setup::geometry, patch);
        std::copy(patch.data(), patch.data() + size * size, dst + i * size * size);
      }
    }
    return out;
  });
}

// A setup's network with its weights (and their motion scale).
class Network {
 public:
  Network(const std::string& setup, const std::string& weights) : setup_(setup) {
    with_setup(setup, [&](auto s) {
      using Net = typename decltype(s)::Net;
      auto net = std::make_shared<Net>();
      lmp::nn::load_weights(*net, weights);
      net_ = std::shared_ptr<const Net>(net);
      return 0;
    });
  }

  [[nodiscard]] const std::string& setup() const { return setup_; }

  // (success probability, regression) for each of n patches [n, s, s] and motions [n, 2].
  [[nodiscard]] py::array_t<float> predict(const py::handle& patches, const py::handle& motions) const {
    return std::visit([&](const auto& net) {
      using Net = std::remove_const_t<typename std::decay_t<decltype(net)>::element_type>;
      constexpr int s = Net::patch_size;
      const auto p = real_array<float>(patches, "patches", {-1, s, s});
      const auto m = real_array<float>(motions, "motions", {p.shape(0), Net::motion_size});
      require_finite(p, "patches");
      require_finite(m, "motions");
      const py::ssize_t n = p.shape(0);
      py::array_t<float> out({n, py::ssize_t(2)});
      float* y = out.mutable_data();
      {
        py::gil_scoped_release release;
        typename Net::Workspace ws;
        for (py::ssize_t i = 0; i < n; ++i) {
          const auto e = net->evaluate(p.data() + i * s * s, Eigen::Map<const typename Net::Motion>(m.data() + i * Net::motion_size), ws);
          y[2 * i] = e.success, y[2 * i + 1] = e.regression;
        }
      }
      return out;
    }, net_);
  }

  template <class Net>
  [[nodiscard]] std::shared_ptr<const Net> get() const { return std::get<std::shared_ptr<const Net>>(net_); }

 private:
  std::string setup_;
  std::variant<std::shared_ptr<const lmp::RoverSetup::Net>, std::shared_ptr<const lmp::DiffDriveSetup::Net>> net_;
};

py::dict plan_dict(bool solved, const std::vector<lmp::Pose2<double>>& states, const std::vector<lmp::MotionEstimate>& estimates,
                   double cost, const lmp::PlannerStats& stats) {
  py::array_t<double> s({py::ssize_t(states.size()), py::ssize_t(3)});
  for (std::size_t i = 0; i < states.size(); ++i) {
    s.mutable_at(py::ssize_t(i), 0) = states[i].x, s.mutable_at(py::ssize_t(i), 1) = states[i].y;
    s.mutable_at(py::ssize_t(i), 2) = states[i].theta;
  }
  std::vector<double> p, d;
  double product = 1;
  for (const auto& e : estimates) p.push_back(e.success), d.push_back(e.duration), product *= e.success;
  py::dict out;
  out["solved"] = solved;
  out["states"] = s;
  out["p_success"] = p;
  out["regression"] = d;
  out["success_probability"] = solved ? product : 0.0;
  out["cost"] = cost;
  out["iterations"] = stats.iterations;
  out["tree_size"] = stats.tree_size;
  out["features_calls"] = stats.features_calls;
  out["estimate_calls"] = stats.estimate_calls;
  out["rewires"] = stats.rewires;
  return out;
}

// Plans with the setup's planner, the budget in iterations, seconds and/or nodes: rover: RRT* over
// positions with the start's heading held; rover-se2: RRT* over poses, each with the heading the
// rover arrives with (the edge cost of both: the survival risk plus duration_weight per
// predicted second; RRT* rewires within min_radius at least, the setup's when None); diffdrive:
// SST, one unit per edge.
py::dict plan(const Network& network, std::shared_ptr<const lmp::Heightmap> map, std::vector<double> start,
              std::vector<double> goal, std::size_t iterations, double seconds, std::uint64_t seed, double duration_weight,
              std::optional<double> min_radius, std::optional<std::size_t> nodes) {
  if (start.size() != 3 || goal.size() < 2) throw py::value_error("start must be (x, y, theta), goal (x, y)");
  for (const double v : start) {
    if (!std::isfinite(v)) throw py::value_error("start: not finite");
  }
  for (const double v : goal) {
    if (!std::isfinite(v)) throw py::value_error("goal: not finite");
  }
  if (constexpr double max = lmp::RiskAndDuration::max_per_second; !(duration_weight >= 0 && duration_weight <= max)) {
    throw py::value_error("duration_weight must be in [0, " + std::to_string(int(max)) + "], got " +
                          py::str(py::float_(duration_weight)).cast<std::string>());
  }
  if (min_radius && !(*min_radius >= 0 && *min_radius <= lmp::RoverSetup::range)) {
    throw py::value_error("min_radius must be in [0, " + py::str(py::float_(lmp::RoverSetup::range)).cast<std::string>() +
                          "] metres (0 up to the range), got " + py::str(py::float_(*min_radius)).cast<std::string>());
  }
  if (nodes && *nodes == 0) throw py::value_error("nodes must be at least 1 (None: no limit on the tree's size)");
  const lmp::Budget budget{.max_iterations = iterations,
                           .max_tree_size = nodes.value_or(std::numeric_limits<std::size_t>::max()),
                           .max_wall_seconds = seconds > 0 ? seconds : std::numeric_limits<double>::infinity()};
  const auto plan_rover = [&]<class Setup>(Setup) {
    using State = typename Setup::Space::State;
    const auto model = lmp::rover_model<Setup>(network.get<typename Setup::Net>(), map, start[2]);
    lmp::RrtStar<typename Setup::Space, typename Setup::Model, lmp::RiskAndDuration> planner(
        typename Setup::Space(lmp::rover_planning_box(*map)), model, {duration_weight},
        {.range = Setup::range, .tau = Setup::tau, .min_radius = min_radius.value_or(Setup::min_radius), .seed = seed, .budget = budget});
    const auto result = [&] {
      py::gil_scoped_release release;
      return planner.solve(lmp::rover_state<State>({start[0], start[1], start[2]}),
                           {lmp::rover_state<State>({goal[0], goal[1], 0}), Setup::goal_tolerance});
    }();
    std::vector<lmp::Pose2<double>> states;
    for (const auto& q : result.states) states.push_back(lmp::rover_pose(q, start[2]));
    return plan_dict(result.solved, states, result.estimates, result.cost, result.stats);
  };
  if (network.setup() == lmp::RoverSetup::name) return plan_rover(lmp::RoverSetup{});
  if (network.setup() == lmp::RoverSe2Setup::name) return plan_rover(lmp::RoverSe2Setup{});
  if (duration_weight > 0) throw py::value_error("duration_weight is for the rover setups: the differential drive's SST counts edges");
  if (min_radius) throw py::value_error("min_radius is the rover's RRT* rewiring radius: the differential drive plans with SST");
  using Setup = lmp::DiffDriveSetup;
  const Setup::Model model(network.get<Setup::Net>(), map, Setup::geometry);
  const Setup::System system(Setup::Space({map->origin(), map->origin() + map->extent()}, Setup::heading_weight));
  lmp::Sst<Setup::System, Setup::Model, lmp::EdgeCount> sst(system, model, {}, {.tau = Setup::tau, .seed = seed, .budget = budget});
  const auto result = [&] {
    py::gil_scoped_release release;
    return sst.solve({start[0], start[1], start[2]}, {{goal[0], goal[1], 0}, Setup::goal_tolerance});
  }();
  py::dict out = plan_dict(result.solved, result.states, result.estimates, result.cost, result.stats);
  py::array_t<double> controls({py::ssize_t(result.controls.size()), py::ssize_t(2)});
  for (std::size_t i = 0; i < result.controls.size(); ++i) {
    controls.mutable_at(py::ssize_t(i), 0) = result.controls[i].v, controls.mutable_at(py::ssize_t(i), 1) = result.controls[i].omega;
  }
  out["controls"] = controls;
  return out;
}

// A run as Python sees it: success, and per motion that ran its success, duration, failure
// (the name) and end pose.
py::dict run_dict(const lmp::sim::PlanRun& run) {
  std::vector<bool> success;
  std::vector<double> seconds;
  std::vector<std::string> failures;
  py::array_t<double> ends({py::ssize_t(run.segments.size()), py::ssize_t(3)});
  for (std::size_t k = 0; k < run.segments.size(); ++k) {
    const auto& s = run.segments[k];
    success.push_back(s.success), seconds.push_back(s.duration), failures.emplace_back(lmp::sim::failure_names.at(std::size_t(s.failure)));
    const auto row = py::ssize_t(k);
    ends.mutable_at(row, 0) = s.end.x, ends.mutable_at(row, 1) = s.end.y, ends.mutable_at(row, 2) = s.end.theta;
  }
  py::dict out;
  out["success"] = run.success();
  out["motions_success"] = success;
  out["motions_duration"] = seconds;
  out["motions_failure"] = failures;
  out["motions_end"] = ends;
  return out;
}

lmp::Pose2<double> start_pose(const std::vector<double>& start, const lmp::Heightmap& map) {
  if (start.size() != 3) throw py::value_error("start must be (x, y, theta)");
  for (const double v : start) {
    if (!std::isfinite(v)) throw py::value_error("start: not finite");
  }
  if (!map.contains(start[0], start[1])) throw lmp::Error("start lies off the map");
  return {start[0], start[1], start[2]};
}

// Runs controls [n, 2] (v, omega, each held 1 s) from a start pose in the differential drive's
// simulator, until the first contact.
py::dict simulate_diffdrive(const lmp::Heightmap& map, const std::vector<double>& start, const py::handle& controls) {
  const lmp::Pose2<double> from = start_pose(start, map);
  const auto u = real_array<double>(controls, "controls", {-1, 2});
  require_finite(u, "controls");
  std::vector<lmp::Twist> twists;
  for (py::ssize_t i = 0; i < u.shape(0); ++i) twists.push_back({u.at(i, 0), u.at(i, 1)});
  const auto run = [&] {
    py::gil_scoped_release release;
    const lmp::sim::DiffDriveSimulator simulator(map);
    return lmp::sim::execute_controls(simulator, from, twists, lmp::UnicycleLimits{}.duration);
  }();
  return run_dict(run);
}

#ifdef LMP_HAVE_MUJOCO
// Settles the rover (MuJoCo) at states [0] and drives it to each of states [1:] in turn, until
// the first failure, steering "towards_target" (the rover setup's) or "along_line" (rover-se2's).
py::dict simulate_rover(const lmp::Heightmap& map, const py::handle& states, const std::string& steering) {
  lmp::sim::RoverParameters p;
  if (steering == "along_line") {
    p.steering = lmp::sim::RoverSteering::along_line;
  } else if (steering != "towards_target") {
    throw py::value_error("steering must be 'towards_target' or 'along_line'");
  }
  const auto q = real_array<double>(states, "states", {-1, 3});
  require_finite(q, "states");
  if (q.shape(0) < 2) throw py::value_error("states: needs the start and at least one waypoint");
  std::vector<lmp::Pose2<double>> poses;
  for (py::ssize_t i = 0; i < q.shape(0); ++i) {
    if (!map.contains(q.at(i, 0), q.at(i, 1))) throw lmp::Error("states[" + std::to_string(i) + "] lies off the map");
    poses.push_back({q.at(i, 0), q.at(i, 1), q.at(i, 2)});
  }
  lmp::Pose2<double> rest;
  const auto run = [&] {
    py::gil_scoped_release release;
    lmp::sim::RoverSimulator simulator(map, p);
    rest = simulator.settle(poses.front());
    return lmp::sim::drive_waypoints(simulator, poses);
  }();
  py::dict out = run_dict(run);
  out["start"] = py::make_tuple(rest.x, rest.y, rest.theta);  // where it came to rest, not quite states[0]
  return out;
}
#endif

// A dataset: its manifest's facts, the records as numpy columns, and their patches on demand.
class Dataset {
 public:
  explicit Dataset(const std::string& path) : dataset_(lmp::data::read_dataset(path)) {}
  Dataset(const Dataset&) = delete;  // the training sets refer to dataset_
  Dataset& operator=(const Dataset&) = delete;

  [[nodiscard]] std::string setup() const { return dataset_.manifest.setup; }
  [[nodiscard]] std::size_t terrain_count() const { return dataset_.manifest.terrains.size(); }

  // Terrain t as the collector generated it (the records' "terrain" column numbers them).
  [[nodiscard]] std::shared_ptr<lmp::Heightmap> terrain(std::size_t t) const {
    if (t >= terrain_count()) throw py::index_error("terrain " + std::to_string(t) + " of " + std::to_string(terrain_count()));
    const auto& ref = dataset_.manifest.terrains[t];
    py::gil_scoped_release release;
    return std::make_shared<lmp::Heightmap>(ref.make());
  }
  [[nodiscard]] std::string terrain_kind(std::size_t t) const {
    if (t >= terrain_count()) throw py::index_error("terrain " + std::to_string(t) + " of " + std::to_string(terrain_count()));
    return dataset_.manifest.terrains[t].kind();
  }
  [[nodiscard]] std::size_t size() const { return dataset_.motions.size(); }
  [[nodiscard]] py::dict columns() const {
    const std::size_t n = dataset_.motions.size(), k = dataset_.manifest.motion_values;
    py::array_t<double> pose({py::ssize_t(n), py::ssize_t(3)}), motion({py::ssize_t(n), py::ssize_t(k)});
    const auto length = py::ssize_t(n);
    py::array_t<float> regression(length);
    py::array_t<bool> success(length);
    py::array_t<int> terrain(length), split(length), failure(length);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& r = dataset_.motions[i];
      const auto j = py::ssize_t(i);
      pose.mutable_at(j, 0) = r.x, pose.mutable_at(j, 1) = r.y, pose.mutable_at(j, 2) = r.theta;
      for (std::size_t c = 0; c < k; ++c) motion.mutable_at(j, py::ssize_t(c)) = r.motion[c];
      regression.mutable_at(j) = float(r.regression), success.mutable_at(j) = r.success;
      terrain.mutable_at(j) = int(r.terrain), failure.mutable_at(j) = r.failure;
      split.mutable_at(j) = int(dataset_.manifest.terrains[r.terrain].split);
    }
    py::dict out;
    out["pose"] = pose, out["motion"] = motion, out["success"] = success, out["regression"] = regression;
    out["terrain"] = terrain, out["split"] = split, out["failure"] = failure;
    if (dataset_.manifest.end_pose) {  // where each motion ended
      py::array_t<double> end({py::ssize_t(n), py::ssize_t(3)});
      for (std::size_t i = 0; i < n; ++i) {
        const auto& r = dataset_.motions[i];
        end.mutable_at(py::ssize_t(i), 0) = r.end_x, end.mutable_at(py::ssize_t(i), 1) = r.end_y;
        end.mutable_at(py::ssize_t(i), 2) = r.end_theta;
      }
      out["end_pose"] = end;
    }
    out["failure_reasons"] = dataset_.manifest.failure_reasons;
    out["split_names"] = std::vector<std::string>(lmp::data::split_names.begin(), lmp::data::split_names.end());
    return out;
  }

  // The network inputs of records `ids` (ids >= size() are mirrored copies, for symmetric
  // setups): patches [n, s, s] and motions [n, m] as the setup's training uses them.
  [[nodiscard]] py::tuple samples(const std::vector<std::size_t>& ids) const {
    for (const std::size_t i : ids) {
      if (i >= 2 * size()) throw py::index_error("record " + std::to_string(i) + " of " + std::to_string(size()));
    }
    return with_setup(dataset_.manifest.setup, [&](auto s) {
      using Setup = decltype(s);
      using Net = typename Setup::Net;
      for (const std::size_t i : ids) {
        if (i >= size() && !Setup::mirror_symmetric) throw py::index_error("mirrored records need a mirror-symmetric setup");
      }
      std::vector<float> patches;
      std::vector<lmp::nn::TrainingSample<Net>> out;
      const auto& training = set<Setup>();  // made while holding the GIL
      {
        py::gil_scoped_release release;
        training.samples(ids, patches, out);
      }
      py::array_t<float> p({py::ssize_t(ids.size()), py::ssize_t(Net::patch_size), py::ssize_t(Net::patch_size)});
      std::copy(patches.begin(), patches.end(), p.mutable_data());
      py::array_t<float> m({py::ssize_t(ids.size()), py::ssize_t(Net::motion_size)});
      for (std::size_t i = 0; i < out.size(); ++i) {
        for (int c = 0; c < Net::motion_size; ++c) m.mutable_at(py::ssize_t(i), c) = out[i].motion[c];
      }
      return py::make_tuple(p, m);
    });
  }

 private:
  template <class Setup>
  const lmp::data::TrainingSet<Setup>& set() const {
    if (!std::holds_alternative<std::unique_ptr<lmp::data::TrainingSet<Setup>>>(set_)) {
      set_ = std::make_unique<lmp::data::TrainingSet<Setup>>(dataset_);
    }
    return *std::get<std::unique_ptr<lmp::data::TrainingSet<Setup>>>(set_);
  }

  lmp::data::Dataset dataset_;
  mutable std::variant<std::monostate, std::unique_ptr<lmp::data::TrainingSet<lmp::RoverSetup>>,
                       std::unique_ptr<lmp::data::TrainingSet<lmp::RoverSe2Setup>>,
                       std::unique_ptr<lmp::data::TrainingSet<lmp::DiffDriveSetup>>>
      set_;
};

// What a setup is (lmp::RobotSetup), for Python code that trains or plans for it.
py::dict setup_info(const std::string& setup) {
  return with_setup(setup, [](auto s) {
    using Setup = decltype(s);
    py::dict out;
    out["name"] = std::string(Setup::name);
    out["architecture"] = std::string(Setup::Net::Arch::name);
    out["patch_size"] = Setup::Net::patch_size;
    out["motion_size"] = Setup::Net::motion_size;
    out["tau"] = Setup::tau;
    out["goal_tolerance"] = Setup::goal_tolerance;
    out["motion_meaning"] = std::string(Setup::motion_meaning);
    out["regression_meaning"] = std::string(Setup::regression_meaning);
    out["regression_on_failure"] = Setup::regression_on_failure;
    out["mirror_symmetric"] = Setup::mirror_symmetric;
    out["regression_weight"] = lmp::training_defaults<Setup>().regression_weight;
    std::vector<double> scale(std::size_t(Setup::Net::motion_size), 1.0);
    if constexpr (requires { Setup::training_motion_scale; }) {
      scale.assign(Setup::training_motion_scale.begin(), Setup::training_motion_scale.end());
    }
    out["training_motion_scale"] = scale;
    return out;
  });
}

}  // namespace

PYBIND11_MODULE(lmp, m) {
  m.doc() = "lmp: path planning with learned local-motion estimations (Guzzi et al., RA-L 2020)";
  m.attr("__version__") = std::string(lmp::version_string);
  py::register_exception<lmp::Error>(m, "Error", PyExc_ValueError);

  py::class_<lmp::Heightmap, std::shared_ptr<lmp::Heightmap>>(m, "Heightmap", "A grid of heights (metres); row 0 at the smallest y.")
      .def(py::init([](const py::handle& heights, double resolution, std::pair<double, double> origin) {
             return std::make_shared<lmp::Heightmap>(heightmap_from_numpy(heights, resolution, origin));
           }),
           py::arg("heights"), py::arg("resolution"), py::arg("origin") = std::pair<double, double>{0, 0})
      .def_property_readonly("heights", &heights_to_numpy, "the heights as a float32 array [rows, cols] (a copy)")
      .def_property_readonly("resolution", &lmp::Heightmap::resolution)
      .def_property_readonly("origin", [](const lmp::Heightmap& h) { return std::pair{h.origin().x(), h.origin().y()}; })
      .def_property_readonly("extent", [](const lmp::Heightmap& h) { return std::pair{h.extent().x(), h.extent().y()}; });

  m.def("read_heightmap",
        [](const std::string& path, double resolution, double height_scale) {
          return std::make_shared<lmp::Heightmap>(
              lmp::read_heightmap(path, {.resolution = resolution, .height_scale = height_scale}));
        },
        py::arg("path"), py::arg("resolution"), py::arg("height_scale") = 1.0, "A heightmap from a PNG or NPY file.");
  m.def("generate_terrain",
        [](const std::string& family, double size, int cells, double max_height, std::uint64_t seed) {
          const lmp::TerrainParameters p{.family = lmp::terrain_family_from_string(family), .size = size, .cells = cells,
                                         .max_height = max_height, .seed = seed};
          py::gil_scoped_release release;
          return std::make_shared<lmp::Heightmap>(lmp::generate_terrain(p));
        },
        py::arg("family"), py::arg("size") = 10.0, py::arg("cells") = 500, py::arg("max_height") = 0.5, py::arg("seed") = 0,
        "A procedural terrain: bumps, holes, slope_rocks, steps, rails, bars, hills, walls, ramps, pits or mixed.");
  m.def("setup_info", &setup_info, py::arg("setup"),
        "What a setup ('rover', 'rover-se2' or 'diffdrive') is: patch and motion sizes, tau, meanings, training defaults.");
  m.def("patches", &patches, py::arg("map"), py::arg("poses"), py::arg("setup"),
        "Robot-centred patches [n, s, s] (float32) of the setup at poses [n, 3] (x, y, theta).");

  py::class_<Network>(m, "Network", "A setup's network ('rover', 'rover-se2' or 'diffdrive') with weights from a safetensors file.")
      .def(py::init<const std::string&, const std::string&>(), py::arg("setup"), py::arg("weights"))
      .def_property_readonly("setup", &Network::setup)
      .def("predict", &Network::predict, py::arg("patches"), py::arg("motions"),
           "(success probability, regression) [n, 2] for patches [n, s, s] and motions [n, 2] in the setup's units.");

  m.def("plan", &plan, py::arg("network"), py::arg("map"), py::arg("start"), py::arg("goal"), py::arg("iterations") = 10000,
        py::arg("seconds") = 0.0, py::arg("seed") = 0, py::arg("duration_weight") = 0.0, py::arg("min_radius") = py::none(),
        py::arg("nodes") = py::none(),
        "Plans from start (x, y, theta) to goal (x, y) with the network's setup (rover: RRT* at the start's heading; "
        "rover-se2: RRT* over poses with the heading of arrival; diffdrive: SST) until the first of iterations, "
        "seconds (if > 0) and nodes (a tree of that many; SST: live ones) runs out; rover edges cost -log p plus "
        "duration_weight per predicted second, and RRT* rewires within at least min_radius metres (None: the "
        "setup's, the whole 0.45 m range; 0: RRT*'s shrinking radius alone). A dict with solved, states [n, 3], "
        "p_success, regression, success_probability, cost (and controls), and the planner's iterations, tree_size, "
        "features_calls, estimate_calls and rewires.");
  m.def("simulate_diffdrive", &simulate_diffdrive, py::arg("map"), py::arg("start"), py::arg("controls"),
        "Runs controls [n, 2] (v, omega; 1 s each) in the differential drive's simulator: a dict with success and, "
        "per motion that ran, motions_success, motions_duration, motions_failure, motions_end [k, 3].");
#ifdef LMP_HAVE_MUJOCO
  m.def("simulate_rover", &simulate_rover, py::arg("map"), py::arg("states"), py::arg("steering") = "towards_target",
        "Drives the rover (MuJoCo) from states[0] to each of states[1:] (x, y, theta) in turn, steering "
        "'towards_target' (the rover setup) or 'along_line' (rover-se2); the dict of simulate_diffdrive, and start: "
        "the pose where the rover came to rest when put down at states[0].");
#endif

  py::class_<Dataset>(m, "Dataset", "An lmp dataset directory (lmp collect).")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("setup", &Dataset::setup)
      .def("__len__", &Dataset::size)
      .def_property_readonly("terrain_count", &Dataset::terrain_count, "How many terrains the records were collected on.")
      .def("terrain", &Dataset::terrain, py::arg("index"), "Terrain index as the collector generated it (a Heightmap).")
      .def("terrain_kind", &Dataset::terrain_kind, py::arg("index"), "Terrain index's family name, or 'obstacles'.")
      .def("columns", &Dataset::columns, "The records as numpy arrays: pose, motion, success, regression, terrain, split, failure.")
      .def("samples", &Dataset::samples, py::arg("ids"),
           "(patches [n, s, s], motions [n, m]) of records ids as training feeds them (id + len: mirrored).");
}
