// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp train and lmp eval: a setup's network from a dataset, and its figures on a split.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <ranges>
#include <span>
#include <string>

#include <lmp/data/training_set.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/experiment/report_json.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/nn/bf16_net.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/version.hpp>
#include <lmp/viz/eval_plots.hpp>

#include "commands.hpp"
#include "progress.hpp"
#include "runs.hpp"

namespace lmp::cli {
namespace {

std::string fixed(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// f.template operator()<Setup>() for the dataset's setup with the network named `network`: one of
// the setup's networks (the first, its own, when none is named). A name the setup lacks fails the
// command with `asked_by` (lmp train's option), or, with none, goes to the setup's own network,
// whose loading then names the weight file's mismatch (lmp eval). \throws (Command::fail) for
// another setup.
template <class F>
int with_setup_of(const Command& c, const data::Dataset& d, const std::optional<std::string>& network,
                  const char* asked_by, F&& f) {
  const std::string& setup = d.manifest.setup;
  const auto with = [&]<class Own, class... Wider>() {
    int result = 0;
    const bool ran = ((network == Wider::Net::Arch::name && (result = f.template operator()<Wider>(), true)) || ...);
    if (ran) return result;
    if (!network || *network == Own::Net::Arch::name || !asked_by) return f.template operator()<Own>();
    c.fail(std::string(asked_by) + " must be " + one_of({Own::Net::Arch::name, Wider::Net::Arch::name...}) + " for " +
           setup + " data, got '" + *network + "'");
  };
  if (setup == RoverSetup::name) return with.template operator()<RoverSetup>();
  if (setup == RoverSe2Setup::name) return with.template operator()<RoverSe2Setup, RoverSe2WideSetup, RoverSe2BigHeadSetup>();
  if (setup == DiffDriveSetup::name) return with.template operator()<DiffDriveSetup>();
  c.fail(c.text("data") + " holds " + setup + " motions; this lmp trains and evaluates rover, rover-se2 and diffdrive");
}

void check_setup(const Command& c, const data::Dataset& d) {
  if (c.is_set("setup") && c.text("setup") != d.manifest.setup) {
    c.fail("--setup " + c.text("setup") + " does not match the dataset, which holds " + d.manifest.setup + " motions");
  }
}

/// The shortest text that reads back as x ("0.001", not "0.00100").
std::string shortest(double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  return {text, end};
}

// The failure numbers that --leave-out names (the dataset's failure reasons, comma-separated),
// sorted, each once.
std::vector<int> left_out_failures(const Command& c, const data::Dataset& d) {
  std::vector<int> out;
  if (!c.is_set("leave-out")) return out;
  const auto reasons = std::span(d.manifest.failure_reasons).subspan(1);  // 0, "none", is success
  for (const std::string& name : comma_separated(c.text("leave-out"))) {
    const auto it = std::ranges::find(reasons, name);
    if (it == reasons.end()) {
      c.fail("--leave-out: '" + name + "' is not a reason why the dataset's " + d.manifest.setup + " motions fail (" +
             one_of(reasons) + ")");
    }
    out.push_back(int(it - reasons.begin()) + 1);
  }
  std::ranges::sort(out);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// How many of records `ids` failed for each of `reasons`, by name.
nlohmann::json left_out_counts(const data::Dataset& d, std::span<const std::size_t> ids, std::span<const int> reasons) {
  nlohmann::json counts = nlohmann::json::object();
  for (const int r : reasons) {
    counts[d.manifest.failure_reasons[std::size_t(r)]] =
        std::ranges::count_if(ids, [&](std::size_t i) { return d.motions[i].failure == r; });
  }
  return counts;
}

template <class Setup>
int train_with(const Command& c, const data::Dataset& d) {
  const data::TrainingSet<Setup> set(d);
  data::FitOptions o;
  const auto positive_int = [&](const char* name) { return int(c.count(name, 1'000'000)); };
  o.epochs = positive_int("epochs");
  o.batch = std::size_t(positive_int("batch"));
  o.learning_rate = c.positive("lr");
  o.seed = c.seed("seed");
  o.threads = positive_int("threads");
  o.patience = positive_int("patience");
  o.learning_rate_decay = c.real("lr-decay");
  if (!(o.learning_rate_decay > 0 && o.learning_rate_decay <= 1)) {
    c.fail("--lr-decay must be in (0, 1], got " + c.text("lr-decay"));
  }
  if (c.is_set("regression-weight")) {
    o.regression_weight = c.real("regression-weight");
    if (!(*o.regression_weight >= 0) || !std::isfinite(*o.regression_weight)) {
      c.fail("--regression-weight must be finite and not negative, got " + c.text("regression-weight"));
    }
  }
  if (c.is_set("train-terrains")) {
    const std::int64_t asked = c.integer("train-terrains");
    const auto has = std::count_if(d.manifest.terrains.begin(), d.manifest.terrains.end(),
                                   [](const data::TerrainRef& t) { return t.split == data::Split::train; });
    if (asked < 1 || asked > has) {
      c.fail("--train-terrains must be in [1, " + std::to_string(has) + "] (the dataset's training terrains), got " +
             c.text("train-terrains"));
    }
    o.train_terrains = std::size_t(asked);
  }
  o.left_out_failures = left_out_failures(c, d);
  const auto ids = data::training_ids(set, o);
  const auto& train = ids.first;
  o.checkpoint = c.text("out") + ".checkpoint";
  auto net = std::make_unique<typename Setup::Net>();
  if (std::filesystem::exists(o.checkpoint)) std::cout << "resuming from " << o.checkpoint.string() << "\n";
  std::cout << "training " << Setup::Net::Arch::name << " (" << Setup::Net::parameter_count << " parameters) on "
            << train.size() << " motions"
            << (o.train_terrains ? " of the first " + std::to_string(*o.train_terrains) + " training terrains" : "");
  if (!o.left_out_failures.empty()) {
    auto all = o;
    all.left_out_failures.clear();
    std::cout << " (" << data::training_ids(set, all).first.size() - train.size() << " that failed "
              << data::failure_list(d, o.left_out_failures) << " left out)";
  }
  std::cout << ", validating on " << ids.second.size() << "\n";
  std::unique_ptr<ProgressBar> bar;
  int epoch = 0;
  std::size_t previous = 0;
  const auto reports = data::fit<Setup>(
      *net, set, o,
      [&](std::size_t done, std::size_t total) {
        if (!bar) bar = std::make_unique<ProgressBar>("epoch " + std::to_string(epoch + 1), total), previous = 0;
        bar->add(done - previous);
        previous = done;
      },
      [&](const data::EpochReport& r) {
        if (bar) bar->finish(), bar.reset();
        epoch = r.epoch;
        std::cout << "epoch " << r.epoch << ": train loss " << fixed(r.train_loss) << ", validation loss "
                  << fixed(r.validation_loss) << ", validation AUC " << fixed(r.validation_auc) << " ("
                  << fixed(r.seconds, 1) << " s)" << std::endl;  // flushed: logs show progress
      });
  const auto best = std::min_element(reports.begin(), reports.end(), [](const auto& a, const auto& b) {
    return a.validation_loss < b.validation_loss;
  });
  std::map<std::string, std::string> meta{{"dataset", c.text("data")},
                                          {"setup", d.manifest.setup},
                                          {"epochs", std::to_string(reports.size())},
                                          {"best_epoch", std::to_string(best->epoch)},
                                          {"validation_loss", fixed(best->validation_loss, 6)},
                                          {"validation_auc", fixed(best->validation_auc, 6)},
                                          {"learning_rate", shortest(o.learning_rate)},
                                          {"learning_rate_decay", shortest(o.learning_rate_decay)},
                                          {"regression_weight", fixed(o.regression_weight.value_or(training_defaults<Setup>().regression_weight), 6)},
                                          {"mirrored_training_motions", Setup::mirror_symmetric ? "yes" : "no"},
                                          {"seed", std::to_string(o.seed)},
                                          {"threads", std::to_string(o.threads)},
                                          {"lmp_version", std::string(version_string)}};
  if (o.train_terrains) meta["train_terrains"] = std::to_string(*o.train_terrains);
  if (!o.left_out_failures.empty()) meta["left_out_failures"] = data::failure_list(d, o.left_out_failures);
  nn::save_weights(*net, c.text("out"), meta);
  std::filesystem::remove(o.checkpoint);  // the model holds what it was for
  std::cout << "wrote " << c.text("out") << ": epoch " << best->epoch << " of " << reports.size()
            << ", validation AUC " << fixed(best->validation_auc) << "\n";
  return 0;
}

template <class Setup>
int eval_with(const Command& c, const data::Dataset& d, const std::vector<std::string>& files,
              const std::vector<nn::Safetensors>& weights) {
  using Net = typename Setup::Net;
  std::vector<std::unique_ptr<Net>> nets;  // one, or an ensemble's members
  for (std::size_t k = 0; k < files.size(); ++k) {
    nets.push_back(std::make_unique<Net>());
    nn::load_weights(*nets.back(), weights[k], files[k]);
  }
  const double members = double(nets.size());
  const data::TrainingSet<Setup> set(d);
  const std::string split_name = c.text("split");
  const auto found = std::find(data::split_names.begin(), data::split_names.end(), split_name);
  if (found == data::split_names.end()) c.fail("--split must be train, validation or evaluation, got '" + split_name + "'");
  const auto all = set.split(data::Split(found - data::split_names.begin()));
  if (all.empty()) c.fail("the dataset has no " + split_name + " terrains");
  const auto reasons = left_out_failures(c, d);
  const auto ids = data::without_failures(d, all, reasons);
  if (ids.empty()) c.fail("--leave-out leaves none of the " + split_name + " motions");
  if (const char* same = data::one_outcome(d, ids)) {
    c.fail("the " + split_name + " motions" + (reasons.empty() ? "" : " that --leave-out leaves") + " are all " + same +
           ": an AUC needs both");
  }
  const double tau = c.is_set("tau") ? c.real("tau") : Setup::tau;
  if (!(tau > 0 && tau < 1)) c.fail("--tau must lie in (0, 1), got " + c.text("tau"));
  const bool bf16 = cli::bf16_precision(c);
  using Reduced = nn::Bf16Net<Net>;
  std::vector<std::unique_ptr<Reduced>> reduced;
  if (bf16) {
    for (const auto& net : nets) reduced.push_back(std::make_unique<Reduced>(*net));
    if (!Reduced::accelerated()) {
      std::cerr << "lmp eval: this CPU lacks AVX-512 BF16; the bf16 arithmetic is computed without it (slowly)\n";
    }
  }
  // An ensemble's success probability is its members' mean. Its loss is reported as the mean of
  // the members' (float) losses, under its own name: it is not the loss of the mean.
  double loss = 0;
  std::vector<double> scores(ids.size(), 0.0);
  for (const auto& net : nets) {
    const auto [member_loss, member_scores] = data::score<Setup>(*net, set, ids, 1);
    loss += member_loss / members;
    for (std::size_t k = 0; k < ids.size(); ++k) scores[k] += member_scores[k] / members;
  }
  const std::vector<double> fp32_scores = reduced.empty() ? std::vector<double>{} : scores;
  std::vector<bool> labels;
  double abs_error = 0, largest_difference = 0;
  std::size_t labelled = 0;
  std::vector<double> predicted, truth;
  // The network at the chosen precision (score() keeps only the float network's success).
  std::vector<float> patches;
  std::vector<nn::TrainingSample<Net>> samples;
  typename Net::Workspace ws;
  typename Reduced::Workspace reduced_ws;
  for (std::size_t start = 0, k = 0; start < ids.size(); start += 1024) {
    const auto part = std::span<const std::size_t>(ids).subspan(start, std::min<std::size_t>(1024, ids.size() - start));
    set.samples(part, patches, samples);
    for (const auto& s : samples) {
      labels.push_back(s.success);
      double success = 0, regression = 0;
      for (std::size_t m = 0; m < nets.size(); ++m) {
        // Planners on a CPU without AVX-512 BF16 run the float network; these figures are bf16's on any CPU.
        const auto e = reduced.empty() ? nets[m]->evaluate(s.patch, s.motion, ws)
                                       : reduced[m]->evaluate_in_bf16(s.patch, s.motion, reduced_ws);
        success += double(e.success) / members;
        regression += double(e.regression) / members;
      }
      if (!reduced.empty()) {
        largest_difference = std::max(largest_difference, std::abs(success - scores[k]));
        scores[k] = success;
      }
      ++k;
      if (!s.has_regression) continue;
      predicted.push_back(regression);
      truth.push_back(double(s.regression));
      abs_error += std::abs(predicted.back() - truth.back());
      ++labelled;
    }
  }
  const auto table = calibration(scores, labels, 20);
  const auto pr = precision_recall(scores, labels, tau);
  // Durations in 1 s bins of prediction (the paper's plots), distances in 1 cm bins.
  const bool rover = d.manifest.setup != DiffDriveSetup::name;
  const double regression_bin = rover ? 1.0 : 0.01;
  const double auc = roc_auc(scores, labels);
  const double ece = expected_calibration_error(table);
  std::size_t positives = 0;
  for (const bool l : labels) positives += l;
  nlohmann::json report{{"weights", c.text("weights")},
                              {"data", c.text("data")},
                              {"split", split_name},
                              {"setup", d.manifest.setup},
                              {"motions", ids.size()},
                              {"success_rate", double(positives) / double(ids.size())},
                              {nets.size() == 1 ? "loss" : "members_mean_loss", loss},
                              {"auc", auc},
                              {"ece", ece},
                              {"calibration", experiment::calibration_json(table)},
                              {"tau", tau},
                              {"precision", pr.precision},
                              {"recall", pr.recall},
                              {"regression_mae", labelled ? abs_error / double(labelled) : 0.0},
                              {"regression_labelled", labelled},
                              {"regression_bin_width", regression_bin},
                              {"regression_bins", experiment::regression_json(binned_regression(predicted, truth, regression_bin))}};
  // Per terrain family, where the split holds several: how the network does on each kind of ground.
  std::map<std::string, std::pair<std::vector<double>, std::vector<bool>>> by_family;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    auto& [family_scores, family_labels] = by_family[d.manifest.terrains[d.motions[ids[k] % d.motions.size()].terrain].kind()];
    family_scores.push_back(scores[k]), family_labels.push_back(labels[k]);
  }
  if (by_family.size() > 1) {
    for (const auto& [family, sl] : by_family) {
      const auto& [family_scores, family_labels] = sl;
      const auto successes = std::size_t(std::count(family_labels.begin(), family_labels.end(), true));
      const bool both = successes > 0 && successes < family_labels.size();  // AUC needs both outcomes
      report["families"][family] = {{"motions", family_labels.size()},
                                    {"success_rate", double(successes) / double(family_labels.size())},
                                    {"auc", both ? nlohmann::json(roc_auc(family_scores, family_labels)) : nlohmann::json(nullptr)}};
    }
  }
  if (!reasons.empty()) report["left_out"] = left_out_counts(d, all, reasons);
  report["arithmetic"] = std::string(bf16 ? "bf16" : "fp32");  // ("precision" is the classifier's, at tau)
  report["ensemble"] = nets.size();
  if (!reduced.empty()) {
    report["bf16_accelerated"] = Reduced::accelerated();
    report["fp32_auc"] = roc_auc(fp32_scores, labels);
    report["largest_success_difference_from_fp32"] = largest_difference;
  }
  write_json(c.text("out"), report);
  if (c.is_set("pictures")) {
    const std::filesystem::path dir = c.text("pictures");
    std::filesystem::create_directories(dir);
    write_png(dir / "roc.png", roc_picture(scores, labels));
    write_png(dir / "calibration.png", calibration_picture(table));
    if (!predicted.empty()) {
      write_png(dir / "regression.png", regression_picture(predicted, truth, regression_bin,
                                                           rover ? "DURATION (S)" : "DISTANCE TRAVELLED (M)"));
    }
    std::cout << "wrote " << dir.string() << "/{roc,calibration,regression}.png\n";
  }
  if (!reasons.empty()) std::cout << "left out " << report["left_out"].dump() << "\n";
  std::cout << split_name << ": " << ids.size() << " motions (" << fixed(100.0 * double(positives) / double(ids.size()), 1)
            << "% successful): AUC " << fixed(auc) << ", ECE " << fixed(ece) << ", precision " << fixed(100 * pr.precision, 2)
            << "% and recall " << fixed(100 * pr.recall, 2) << "% at tau " << tau << ", regression MAE "
            << fixed(labelled ? abs_error / double(labelled) : 0.0, 5) << "\n";
  if (!reduced.empty()) {
    std::cout << "bf16: float AUC " << fixed(double(report["fp32_auc"])) << ", success probabilities within "
              << fixed(largest_difference, 5) << " of float\n";
  }
  if (report.contains("families")) {
    for (const auto& [family, f] : report["families"].items()) {
      std::cout << "  " << family << ": " << f["motions"] << " motions, "
                << fixed(100 * double(f["success_rate"]), 1) << "% successful, AUC "
                << (f["auc"].is_null() ? std::string("-") : fixed(double(f["auc"]))) << "\n";
    }
  }
  std::cout << "wrote " << c.text("out") << "\n";
  return 0;
}

}  // namespace

constexpr const char* leave_out_help =
    "leave out the motions that failed for these reasons, comma-separated (e.g. off_map:\n"
    "a rover motion that left the simulated terrain failed where the terrain ends, and\n"
    "plans keep inside the map)";

Command train_command() {
  Command c("train", "Trains a setup's network on a dataset (patches cut from its terrains on the fly,\n"
                     "split by terrain as the dataset says), with early stopping on the validation\n"
                     "loss; writes the best epoch's weights with metadata. Deterministic for a seed and\n"
                     "thread count. After every epoch it saves its state to MODEL.safetensors.checkpoint:\n"
                     "after an interruption, the same command resumes there and ends as the uninterrupted\n"
                     "run would (the checkpoint is removed once the model is written).");
  c.required("data", "DIR", "dataset directory (lmp collect)")
      .option("setup", "rover|rover-se2|diffdrive", "must match the dataset (default: the dataset's)")
      .required("out", "MODEL.safetensors", "weights to write")
      .option("epochs", "N", "most epochs", "30")
      .option("batch", "B", "mini-batch size", "64")
      .option("architecture", "NAME", "the network (default: the setup's); rover-se2 data also trains RoverNetWide\n"
                                      "(16, 32, 64, 64 filters, 128 features) or RoverNetBigHead (a head of 256, 128),\n"
                                      "which lmp eval and lmp predict take, the planning commands not")
      .option("lr", "LR", "Adam learning rate", "0.001")
      .option("patience", "P", "epochs without a better validation loss before stopping", "4")
      .option("lr-decay", "F", "multiplies the learning rate after each epoch without a better validation loss", "1")
      .option("train-terrains", "N", "train on the first N training terrains only, in the dataset's order (rover-se2: 11 per round of its families) (default: all)")
      .option("regression-weight", "W", "weight of the regression's squared error (default: 0.25 rover, 1 diffdrive)")
      .option("leave-out", "REASONS", leave_out_help)
      .option("seed", "S", "random seed (initialisation, shuffling, dropout)", "0")
      .option("threads", "T", "worker threads", "1");
  return c;
}

int run_train(const Command& c) {
  const data::Dataset d = data::read_dataset(c.text("data"));
  check_setup(c, d);
  const auto network = c.is_set("architecture") ? std::optional(c.text("architecture")) : std::nullopt;
  return with_setup_of(c, d, network, "--architecture", [&]<class Setup>() { return train_with<Setup>(c, d); });
}

Command eval_command() {
  Command c("eval", "Evaluates a network, or an ensemble of them, on a split of a dataset: ROC AUC,\n"
                    "calibration in 20 bins and the expected calibration error, precision and recall at\n"
                    "tau, regression error.");
  c.required("weights", "MODEL.safetensors[,...]", "network weights; several, separated by commas, of one\n"
                                                   "architecture: an ensemble, each estimate the mean of theirs (in bf16,\n"
                                                   "the largest change is the mean's)")
      .required("data", "DIR", "dataset directory")
      .option("split", "train|validation|evaluation", "which terrains", "evaluation")
      .option("tau", "T", "threshold for precision and recall (default: 0.98 diffdrive, 0.5 rover)")
      .option("precision", "fp32|bf16", "the trunk's convolutions in float or bfloat16 (bf16 also reports the float\n"
                                        "AUC and the largest change of a success probability)", "fp32")
      .option("leave-out", "REASONS", leave_out_help)
      .required("out", "REPORT.json", "report to write")
      .option("pictures", "DIR", "also write roc.png, calibration.png and regression.png there");
  return c;
}

int run_eval(const Command& c) {
  const std::vector<std::string> files = comma_separated(c.text("weights"));
  if (std::find(files.begin(), files.end(), "") != files.end()) {
    c.fail("--weights has an empty file name in '" + c.text("weights") + "' (a leading, trailing or doubled comma?)");
  }
  const data::Dataset d = data::read_dataset(c.text("data"));
  std::vector<nn::Safetensors> weights;
  const auto architecture = [&](std::size_t k) {
    const std::string name = nn::architecture_of(weights[k]);
    return name.empty() ? std::string("no architecture") : name;
  };
  for (const auto& file : files) {
    weights.push_back(nn::read_safetensors(file));
    if (architecture(weights.size() - 1) != architecture(0)) {
      c.fail("--weights: an ensemble's networks must share one architecture, but " + files.front() + " holds " +
             architecture(0) + " and " + file + " " + architecture(weights.size() - 1));
    }
  }
  return with_setup_of(c, d, nn::architecture_of(weights.front()), nullptr,
                       [&]<class Setup>() { return eval_with<Setup>(c, d, files, weights); });
}

}  // namespace lmp::cli
