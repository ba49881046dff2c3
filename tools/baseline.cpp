// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp baseline: fits the geometric traversability model on a rover dataset's training terrains
// and evaluates it on a split, like lmp eval does for a network.

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/model/geometric_json.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/model/geometric_model.hpp>
#include <lmp/robots/rover.hpp>

#include "commands.hpp"

namespace lmp::cli {

namespace {

struct Labelled {
  std::vector<std::array<double, 5>> features;
  std::vector<bool> success;
  std::vector<double> duration;
};

Labelled features_of(const data::Dataset& d, data::Split split, double footprint_radius) {
  Labelled out;
  std::vector<std::unique_ptr<Heightmap>> terrains(d.manifest.terrains.size());
  std::vector<std::unique_ptr<TraversabilityMaps>> maps(d.manifest.terrains.size());
  for (const auto& r : d.motions) {
    if (d.manifest.terrains[r.terrain].split != split) continue;
    if (!maps[r.terrain]) {
      terrains[r.terrain] = std::make_unique<Heightmap>(d.manifest.terrains[r.terrain].make());
      maps[r.terrain] = std::make_unique<TraversabilityMaps>(*terrains[r.terrain], footprint_radius);
    }
    const Pose2<double> start{r.x, r.y, r.theta};
    const double c = std::cos(r.theta), s = std::sin(r.theta);  // the target is in the robot's frame
    const Eigen::Vector2d target = start.position() + Eigen::Vector2d(c * r.motion[0] - s * r.motion[1], s * r.motion[0] + c * r.motion[1]);
    out.features.push_back(geometric_features(*maps[r.terrain], start, target));
    out.success.push_back(r.success);
    out.duration.push_back(r.regression);
  }
  return out;
}

}  // namespace

Command baseline_command() {
  Command c("baseline", "Fits the geometric baseline, a classic elevation-map traversability model (worst\n"
                        "slope, roughness and step height over the footprint along the motion, its length\n"
                        "and turn, combined by logistic regression), on a rover dataset's training\n"
                        "terrains, and reports its AUC and calibration on a split, as lmp eval does.");
  c.required("data", "DIR", "rover dataset directory (lmp collect)")
      .option("footprint", "M", "radius of the robot's footprint in metres", "0.3")
      .option("split", "train|validation|evaluation", "terrains to evaluate on", "evaluation")
      .required("out", "MODEL.json", "fitted parameters and their figures to write");
  return c;
}

int run_baseline(const Command& c) {
  const data::Dataset d = data::read_dataset(c.text("data"));
  if (d.manifest.setup != RoverSetup::name && d.manifest.setup != RoverSe2Setup::name) {
    c.fail("the geometric baseline is for rover and rover-se2 datasets; " + c.text("data") + " holds " + d.manifest.setup + " motions");
  }
  const std::string split_name = c.text("split");
  const auto found = std::find(data::split_names.begin(), data::split_names.end(), split_name);
  if (found == data::split_names.end()) c.fail("--split must be train, validation or evaluation, got '" + split_name + "'");
  GeometricParameters p;
  p.footprint_radius = c.positive("footprint");
  const Labelled train = features_of(d, data::Split::train, p.footprint_radius);
  fit_geometric(train.features, train.success, train.duration, p);
  const Labelled test = features_of(d, data::Split(found - data::split_names.begin()), p.footprint_radius);
  if (test.features.empty()) c.fail("the dataset has no " + split_name + " terrains");
  std::vector<double> scores;
  double abs_error = 0;
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < test.features.size(); ++i) {
    const MotionEstimate e = GeometricModel::predict(p, test.features[i]);
    scores.push_back(e.success);
    if (test.success[i]) abs_error += std::abs(e.duration - test.duration[i]), ++labelled;
  }
  const auto table = calibration(scores, test.success, 20);
  const double auc = roc_auc(scores, test.success), ece = expected_calibration_error(table);
  write_json(c.text("out"), {{"model", "geometric traversability (slope, roughness, step, length, turn)"},
                             {"data", c.text("data")},
                             {"footprint_radius", p.footprint_radius},
                             {"success", p.success},
                             {"duration", p.duration},
                             {"split", split_name},
                             {"auc", auc},
                             {"ece", ece},
                             {"duration_mae", labelled ? abs_error / double(labelled) : 0.0}});
  std::cout << split_name << ": " << test.features.size() << " motions: AUC " << auc << ", ECE " << ece
            << ", duration MAE " << (labelled ? abs_error / double(labelled) : 0.0) << " s\nwrote " << c.text("out") << "\n";
  return 0;
}

}  // namespace lmp::cli
