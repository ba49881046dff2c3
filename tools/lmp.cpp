// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The lmp command line: one sub-command per job of the pipeline.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/io/npy.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/nn/bf16_net.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/terrain/obstacle_maps.hpp>
#include <lmp/terrain/terrain_families.hpp>
#include <lmp/version.hpp>
#include <lmp/viz/hillshade.hpp>

#include "cli.hpp"
#include "commands.hpp"

namespace {

using lmp::cli::Command;

std::string family_list() {
  std::string s;
  for (const auto& [family, name] : lmp::terrain_family_names) s += (s.empty() ? "" : "|") + std::string(name);
  return s + "|obstacles|door";
}

std::string describe(const lmp::Heightmap& map) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%lld x %lld cells at %.4g m (%.4g x %.4g m), heights %.3g..%.3g m",
                static_cast<long long>(map.cols()), static_cast<long long>(map.rows()), map.resolution(),
                map.extent().x(), map.extent().y(), static_cast<double>(map.heights().minCoeff()),
                static_cast<double>(map.heights().maxCoeff()));
  return buffer;
}

Command terrain_command() {
  Command c("terrain", "Generates a procedural terrain (Chavez-Garcia et al. 2018 families, or the\n"
                       "differential drive's random obstacle maps and the paper's door) and writes\n"
                       "its heightmap (.png: 16-bit grey scaled to --max-height; .npy: float32 metres)\n"
                       "and, optionally, a hill-shaded picture.");
  c.option("family", family_list(), "terrain family", "bumps")
      .option("seed", "N", "random seed; the same seed gives the same terrain", "0")
      .option("size", "M", "side length in metres", "10")
      .option("cells", "K", "cells per side (resolution = size / cells)", "500")
      .option("max-height", "H", "heights span [0, H] metres (obstacles, door: their own heights)", "0.5")
      .option("out", "FILE.{png,npy}", "heightmap file to write")
      .option("picture", "FILE.png", "hill-shaded picture to write");
  return c;
}

int run_terrain(const Command& c) {
  if (!c.is_set("out") && !c.is_set("picture")) c.fail("nothing to write: give --out and/or --picture");
  lmp::TerrainParameters p;
  const std::string family = c.text("family");
  p.seed = c.seed("seed");
  p.size = c.positive("size");
  const auto cells = c.integer("cells");
  if (cells < 2 || cells > (1 << 15)) c.fail("--cells must be in [2, 32768], got " + c.text("cells"));
  p.cells = static_cast<int>(cells);
  p.max_height = c.positive("max-height");
  // The differential drive's maps: the generator of its datasets, and the paper's door.
  const lmp::Heightmap map =
      family == "obstacles" ? lmp::random_obstacle_map({.size = p.size, .resolution = p.size / p.cells, .seed = p.seed})
      : family == "door"    ? lmp::door_map({.size = p.size, .resolution = p.size / p.cells})
                            : (p.family = lmp::terrain_family_from_string(family), lmp::generate_terrain(p));
  p.max_height = std::max(p.max_height, double(map.heights().maxCoeff()));  // obstacle heights are their own
  std::cout << "terrain " << family << " seed " << p.seed << ": " << describe(map) << "\n";
  if (c.is_set("out")) {
    lmp::write_heightmap(c.text("out"), map, {.resolution = map.resolution(), .height_scale = p.max_height});
    std::cout << "wrote " << c.text("out") << " (read it with --resolution " << map.resolution()
              << (lmp::heightmap_format(c.text("out")) == lmp::HeightmapFormat::png
                      ? " --height-scale " + std::to_string(p.max_height)
                      : std::string())
              << ")\n";
  }
  if (c.is_set("picture")) {
    lmp::write_png(c.text("picture"), lmp::hillshade(map));
    std::cout << "wrote " << c.text("picture") << "\n";
  }
  return 0;
}

Command picture_command() {
  Command c("picture", "Reads a heightmap (.png or .npy) and writes a hill-shaded picture of it.");
  c.required("map", "FILE.{png,npy}", "heightmap to draw")
      .required("resolution", "R", "metres per cell (files do not store it)")
      .option("height-scale", "S", "PNG only: metres at the largest grey value", "1")
      .option("height-offset", "O", "PNG only: metres at grey value 0", "0")
      .required("out", "FILE.png", "picture to write");
  return c;
}

int run_picture(const Command& c) {
  const lmp::Heightmap map = lmp::read_heightmap(
      c.text("map"), {.resolution = c.positive("resolution"), .height_scale = c.positive("height-scale"),
                      .height_offset = c.real("height-offset")});
  std::cout << c.text("map") << ": " << describe(map) << "\n";
  lmp::write_png(c.text("out"), lmp::hillshade(map));
  std::cout << "wrote " << c.text("out") << "\n";
  return 0;
}

Command predict_command() {
  Command c("predict", "Runs a local-motion network on patches and motion inputs: for each row, the\n"
                       "success probability and the regression output (duration or distance).\n"
                       "The architecture (DiffDriveNet, RoverNet, RoverNetWide or RoverNetBigHead) comes\n"
                       "from the weight file.");
  c.required("weights", "W.safetensors", "network weights")
      .required("patches", "P.npy", "float32 [N, S, S] robot-centred patches (S = 80 or 100)")
      .required("inputs", "U.npy", "float32 [N, 2] motions: (v m/s, omega rad/s) or target (x, y) m; the weights' motion_scale applies")
      .required("out", "Y.npy", "float32 [N, 2] output: (success probability, regression)")
      .option("precision", "fp32|bf16", "the trunk's convolutions in float or bfloat16 (nn::Bf16Net, computed without\n"
                                        "AVX-512 BF16 where the CPU lacks it)", "fp32");
  return c;
}

template <class Net>
int run_predict_with(const Command& c, const lmp::nn::Safetensors& weights) {
  Net net;
  lmp::nn::load_weights(net, weights, c.text("weights"));
  const lmp::NpyArray patches = lmp::read_npy(c.text("patches"));
  const lmp::NpyArray inputs = lmp::read_npy(c.text("inputs"));
  constexpr auto size = std::size_t(Net::patch_size);
  if (patches.shape.size() != 3 || patches.shape[1] != size || patches.shape[2] != size) {
    throw lmp::Error(c.text("patches") + ": shape " + lmp::nn::shape_text(patches.shape) + ", expected [N, " +
                     std::to_string(size) + ", " + std::to_string(size) + "] for " + std::string(Net::Arch::name));
  }
  const std::size_t n = patches.shape[0];
  if (inputs.shape.size() != 2 || inputs.shape[0] != n || inputs.shape[1] != std::size_t(Net::motion_size)) {
    throw lmp::Error(c.text("inputs") + ": shape " + lmp::nn::shape_text(inputs.shape) + ", expected [" +
                     std::to_string(n) + ", " + std::to_string(Net::motion_size) + "] to match the patches");
  }
  for (const auto* array : {&patches, &inputs}) {
    for (std::size_t i = 0; i < array->data.size(); ++i) {
      if (!std::isfinite(array->data[i])) {
        throw lmp::Error((array == &patches ? c.text("patches") : c.text("inputs")) + ": non-finite value at flat index " +
                         std::to_string(i));
      }
    }
  }
  using Reduced = lmp::nn::Bf16Net<Net>;
  std::optional<Reduced> reduced;
  if (lmp::cli::bf16_precision(c)) {
    reduced.emplace(net);
    if (!Reduced::accelerated()) std::cerr << "lmp predict: this CPU lacks AVX-512 BF16; the bf16 arithmetic is computed without it (slowly)\n";
  }
  typename Reduced::Workspace reduced_ws;
  typename Net::Workspace& ws = reduced_ws.net;
  std::vector<float> out(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const typename Net::Motion m = Eigen::Map<const typename Net::Motion>(inputs.data.data() + k * Net::motion_size);
    const float* patch = patches.data.data() + k * Net::patch_values;
    const auto e = reduced ? reduced->evaluate_in_bf16(patch, m, reduced_ws) : net.evaluate(patch, m, ws);
    out[2 * k] = e.success;
    out[2 * k + 1] = e.regression;
  }
  const std::size_t shape[] = {n, 2};
  lmp::write_npy(c.text("out"), shape, out);
  std::cout << "wrote " << c.text("out") << ": " << n << " estimates from " << Net::Arch::name
            << (reduced ? " in bf16" : "") << "\n";
  return 0;
}

// run_predict_with<Net> for the one of `Nets` that the weights name.
template <class... Nets>
int run_predict_as_named(const Command& c, const lmp::nn::Safetensors& weights) {
  const std::string architecture = lmp::nn::architecture_of(weights);
  int result = 0;
  if (((architecture == Nets::Arch::name && (result = run_predict_with<Nets>(c, weights), true)) || ...)) return result;
  throw lmp::Error(c.text("weights") + ": unknown architecture '" + architecture + "' in the metadata; expected " +
                   lmp::cli::one_of({Nets::Arch::name...}));
}

int run_predict(const Command& c) {
  using namespace lmp::nn;
  lmp::cli::bf16_precision(c);  // a bad --precision is named before any file is read
  return run_predict_as_named<DiffDriveNet<float>, RoverNet<float>, RoverNetWide<float>, RoverNetBigHead<float>>(
      c, read_safetensors(c.text("weights")));
}

struct Entry {
  Command (*make)();
  int (*run)(const Command&);
};

const std::vector<Entry>& commands() {
  static const std::vector<Entry> list = {
      {terrain_command, run_terrain}, {picture_command, run_picture},      {predict_command, run_predict},
      {lmp::cli::collect_command, lmp::cli::run_collect}, {lmp::cli::plan_command, lmp::cli::run_plan},
      {lmp::cli::train_command, lmp::cli::run_train},     {lmp::cli::eval_command, lmp::cli::run_eval},
      {lmp::cli::weights_command, lmp::cli::run_weights}, {lmp::cli::execute_command, lmp::cli::run_execute},
      {lmp::cli::experiment_command, lmp::cli::run_experiment}, {lmp::cli::merge_command, lmp::cli::run_merge},
      {lmp::cli::compare_command, lmp::cli::run_compare},
      {lmp::cli::door_command, lmp::cli::run_door},
      {lmp::cli::baseline_command, lmp::cli::run_baseline}};
  return list;
}

void print_usage(std::ostream& out) {
  out << "lmp " << lmp::version_string << ": path planning with learned local-motion estimations\n\n"
      << "usage: lmp <command> [options]    (lmp <command> --help for its options)\n\ncommands:\n";
  for (const auto& e : commands()) {
    const Command c = e.make();
    std::string name = "  " + c.name();
    name.resize(20, ' ');
    out << name << c.summary().substr(0, c.summary().find('\n')) << "\n";
  }
  out << "  version           prints the version\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "version" || args[0] == "--version") {
    std::cout << "lmp " << lmp::version_string << "\n";
    return 0;
  }
  for (const auto& e : commands()) {
    Command c = e.make();
    // A name of several words ("experiment paths") takes as many arguments.
    const auto words = std::size_t(std::count(c.name().begin(), c.name().end(), ' ')) + 1;
    if (args.size() < words) continue;
    std::string name = args[0];
    for (std::size_t k = 1; k < words; ++k) name += " " + args[k];
    if (c.name() != name) continue;
    const std::vector<std::string> rest(args.begin() + std::ptrdiff_t(words), args.end());
    for (const auto& a : rest) {
      if (a == "--help" || a == "-h") {
        std::cout << c.help();
        return 0;
      }
    }
    try {
      c.parse(rest);
      return e.run(c);
    } catch (const lmp::Error& error) {
      std::cerr << "error: " << error.what() << "\n";
      return 1;
    } catch (const std::exception& error) {
      std::cerr << "error: lmp " << c.name() << ": " << error.what() << "\n";
      return 1;
    }
  }
  for (const auto& e : commands()) {  // the first word of a longer name: say what may follow
    const std::string name = e.make().name();
    if (name.rfind(args[0] + " ", 0) == 0) {
      std::cerr << "error: lmp " << args[0] << " needs what to run after it, e.g. 'lmp " << name << "'\n";
      return 2;
    }
  }
  std::cerr << "error: unknown command '" << args[0] << "'; run 'lmp --help' for the list\n";
  return 2;
}
