// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <lmp/nn/architectures.hpp>
#include <lmp/nn/weights.hpp>

#include "fixtures/finite_difference.hpp"
#include "fixtures/temp_dir.hpp"

namespace nn = lmp::nn;

namespace {

template <class Net>
void randomise(Net& net, std::uint64_t seed, double scale = 0.3) {
  lmp::Rng rng(seed);
  for (auto& p : net.parameters()) p = typename Net::Scalar(lmp::uniform(rng, -scale, scale));
}

template <class T>
std::vector<T> random_patch(int size, std::uint64_t seed) {
  lmp::Rng rng(seed);
  std::vector<T> patch(std::size_t(size) * std::size_t(size));
  for (auto& v : patch) v = T(lmp::uniform(rng, 0, 1));
  return patch;
}

}  // namespace

TEST_CASE_TEMPLATE("local-motion nets: sizes and tensor names as published", Net, nn::DiffDriveNet<float>,
                   nn::RoverNet<float>) {
  std::vector<std::string> names;
  const auto specs = Net::tensors_with_names(names);
  REQUIRE(names.size() == 18);
  CHECK(names.front() == "trunk.conv1.weight");
  CHECK(names[8] == "trunk.fc.weight");
  CHECK(names[10] == "head.fc1.weight");
  CHECK(specs[10].shape == std::vector<std::size_t>{64, 66});
  CHECK(names.back() == "head.regression.bias");
  // The tensors tile the parameter vector exactly.
  std::size_t total = 0;
  std::set<std::size_t> offsets;
  for (const auto& s : specs) {
    std::size_t n = 1;
    for (auto d : s.shape) n *= d;
    total += n;
    offsets.insert(s.offset);
  }
  CHECK(total == Net::parameter_count);
  CHECK(offsets.size() == specs.size());
  if constexpr (std::is_same_v<Net, nn::DiffDriveNet<float>>) {
    CHECK(Net::parameter_count == 13661);  // the published network's count
    CHECK(specs[8].shape == std::vector<std::size_t>{64, 96});
  } else {
    CHECK(specs[8].shape == std::vector<std::size_t>{64, 512});
  }
}

// The shipped models' network, written out: the variants' template must leave it as it was.
namespace rover_net_as_published {
using namespace nn;
using C1 = Conv2d<Shape<1, 100, 100>, 16, 3>;
using P1 = MaxPool2d<Shape<16, 98, 98>, 2, 2>;
using C2 = Conv2d<Shape<16, 49, 49>, 16, 3>;
using P2 = MaxPool2d<Shape<16, 47, 47>, 2, 2>;
using C3 = Conv2d<Shape<16, 23, 23>, 32, 3>;
using P3 = MaxPool2d<Shape<32, 21, 21>, 2, 2>;
using C4 = Conv2d<Shape<32, 10, 10>, 32, 3>;
using P4 = MaxPool2d<Shape<32, 8, 8>, 2, 2>;
using Trunk = Sequential<C1, P1, Relu<Shape<16, 49, 49>>, C2, P2, Relu<Shape<16, 23, 23>>, C3, P3, Relu<Shape<32, 10, 10>>,
                         C4, P4, Relu<Shape<32, 4, 4>>, Flatten<Shape<32, 4, 4>>, Dropout<Shape<512>, 20>, Linear<512, 64>,
                         Relu<Shape<64>>>;
static_assert(std::is_same_v<RoverNetArch::Trunk, Trunk>);
static_assert(RoverNetArch::hidden1 == 64 && RoverNetArch::hidden2 == 32 && RoverNetArch::head_dropout_percent == 20);
}  // namespace rover_net_as_published

TEST_CASE("rover network variants: their shapes, counted by hand") {
  std::vector<std::string> names;
  const auto wide = nn::RoverNetWide<float>::tensors_with_names(names);
  CHECK(wide[6].shape == std::vector<std::size_t>{64, 64, 3, 3});  // conv4
  CHECK(wide[8].shape == std::vector<std::size_t>{128, 1024});     // fc: 4 x 4 x 64 in
  CHECK(wide[10].shape == std::vector<std::size_t>{64, 130});      // head.fc1: 128 features + target
  // conv 160 + 4,640 + 18,496 + 36,928, fc 131,200, head 8,384 + 2,080 + 66 + 33
  CHECK(nn::RoverNetWide<float>::parameter_count == 201987);
  names.clear();
  const auto big_head = nn::RoverNetBigHead<float>::tensors_with_names(names);
  CHECK(big_head[10].shape == std::vector<std::size_t>{256, 66});
  CHECK(big_head[12].shape == std::vector<std::size_t>{128, 256});
  // RoverNet's trunk (49,200), head 17,152 + 32,896 + 258 + 129
  CHECK(nn::RoverNetBigHead<float>::trunk_parameters == nn::RoverNet<float>::trunk_parameters);
  CHECK(nn::RoverNetBigHead<float>::parameter_count == 99635);
}

TEST_CASE_TEMPLATE("local-motion nets: evaluate = head(features), batched head = single head, "
                   "inference = training forward", Net, nn::DiffDriveNet<float>, nn::RoverNet<float>,
                   nn::RoverNetWide<float>, nn::RoverNetBigHead<float>) {
  Net net;
  randomise(net, 1);
  typename Net::Workspace ws;
  const auto patch = random_patch<float>(Net::patch_size, 2);
  lmp::Rng rng(3);
  std::vector<typename Net::Motion> motions(40);
  for (auto& m : motions) m = typename Net::Motion(float(lmp::uniform(rng, -0.5, 0.5)), float(lmp::uniform(rng, -0.5, 0.5)));
  const typename Net::Features f = net.features(patch.data(), ws);
  for (const std::size_t n : {1u, 5u, 16u, 17u, 40u}) {
    CAPTURE(n);
    std::vector<nn::Estimate<float>> batch(n);
    net.head(f, std::span(motions).first(n), batch);
    for (std::size_t k = 0; k < n; ++k) {
      const auto single = net.head(f, motions[k]);
      const auto full = net.evaluate(patch.data(), motions[k], ws);
      CHECK(full.success == single.success);  // exactly: the same computation
      CHECK(full.regression == single.regression);
      CHECK(batch[k].success == doctest::Approx(single.success).epsilon(1e-5));
      CHECK(batch[k].regression == doctest::Approx(single.regression).epsilon(1e-5).scale(1));
      const auto raw = net.forward(patch.data(), motions[k], ws, {});
      CHECK(raw[0] == doctest::Approx(single.success_logit).epsilon(1e-5).scale(1));
      CHECK(raw[1] == doctest::Approx(single.failure_logit).epsilon(1e-5).scale(1));
      CHECK(raw[2] == doctest::Approx(single.regression).epsilon(1e-5).scale(1));
      CHECK(single.success == doctest::Approx(1 / (1 + std::exp(raw[1] - raw[0]))).epsilon(1e-6));
    }
  }
}

TEST_CASE_TEMPLATE("local-motion nets: gradients match central finite differences (double)", Net,
                   nn::DiffDriveNet<double>, nn::RoverNet<double>, nn::RoverNetWide<double>,
                   nn::RoverNetBigHead<double>) {
  Net net;
  randomise(net, 4);
  typename Net::Workspace ws;
  const auto patch = random_patch<double>(Net::patch_size, 5);
  const typename Net::Motion m(0.3, -0.2);
  const Eigen::Vector3d r(0.9, -0.4, 0.6);  // loss = r . outputs
  for (const bool training : {false, true}) {
    CAPTURE(training);
    auto loss = [&] {
      lmp::Rng masks(77);  // the same dropout masks at every evaluation
      return r.dot(net.forward(patch.data(), m, ws, {training, &masks}));
    };
    loss();
    std::vector<double> gradient(Net::parameter_count, 0.0);
    net.backward(patch.data(), r, ws, gradient);
    // Every tensor's first, middle and last parameter, plus random ones.
    std::vector<std::string> names;
    std::set<std::size_t> picks;
    for (const auto& s : Net::tensors_with_names(names)) {
      std::size_t n = 1;
      for (auto d : s.shape) n *= d;
      picks.insert({s.offset, s.offset + n / 2, s.offset + n - 1});
    }
    lmp::Rng rng(6);
    for (int k = 0; k < 40; ++k) picks.insert(lmp::uniform_index(rng, Net::parameter_count));
    for (const std::size_t k : picks) {
      CAPTURE(k);
      const double numeric = lmp::test::central_difference(net.parameters()[k], loss);
      CHECK(gradient[k] == doctest::Approx(numeric).epsilon(1e-6).scale(1.0));
    }
  }
}

TEST_CASE_TEMPLATE("local-motion nets: saved and reloaded weights predict identically", Net, nn::DiffDriveNet<float>,
                   nn::RoverNet<float>, nn::RoverNetWide<float>, nn::RoverNetBigHead<float>) {
  lmp::test::TempDir dir;
  Net net;
  randomise(net, 8);
  nn::save_weights(net, dir / "w.safetensors", {{"dataset", "unit test"}});
  Net back;
  nn::load_weights(back, dir / "w.safetensors");
  CHECK(std::equal(net.parameters().begin(), net.parameters().end(), back.parameters().begin()));
  typename Net::Workspace ws;
  const auto patch = random_patch<float>(Net::patch_size, 9);
  const typename Net::Motion m(0.1f, 0.2f);
  CHECK(net.evaluate(patch.data(), m, ws).success == back.evaluate(patch.data(), m, ws).success);
  const auto file = nn::read_safetensors(dir / "w.safetensors");
  CHECK(file.metadata.at("architecture") == std::string(Net::Arch::name));
  CHECK(file.metadata.at("dataset") == "unit test");
  CHECK(file.metadata.at("motion_scale") == "1,1");
}

TEST_CASE("weights: the motion scale travels with the weights; the head sees the scaled motion") {
  using Net = nn::DiffDriveNet<float>;
  lmp::test::TempDir dir;
  Net net;
  randomise(net, 12);
  net.set_motion_scale({12.5f, -0.3f});
  nn::save_weights(net, dir / "w.safetensors");
  CHECK(nn::read_safetensors(dir / "w.safetensors").metadata.at("motion_scale") == "12.5,-0.3");
  Net back;
  nn::load_weights(back, dir / "w.safetensors");
  CHECK(back.motion_scale() == net.motion_scale());
  // Oracle: the same weights with scale 1 fed the scaled motion by hand.
  Net plain = back;
  plain.set_motion_scale(Net::Motion::Ones());
  typename Net::Workspace ws;
  const auto patch = random_patch<float>(Net::patch_size, 13);
  const Net::Motion m(0.08f, 0.4f), scaled(0.08f * 12.5f, 0.4f * -0.3f);
  CHECK(back.evaluate(patch.data(), m, ws).success == doctest::Approx(plain.evaluate(patch.data(), scaled, ws).success));
  std::vector<nn::Estimate<float>> batch(1);
  const std::vector<Net::Motion> motions{m};
  back.head(back.features(patch.data(), ws), motions, batch);
  CHECK(batch[0].success == doctest::Approx(plain.evaluate(patch.data(), scaled, ws).success));
  const auto raw = back.forward(patch.data(), m, ws, nn::Mode{});
  const auto expected = plain.forward(patch.data(), scaled, ws, nn::Mode{});
  CHECK(raw[2] == doctest::Approx(expected[2]));
  CHECK_THROWS_AS(net.set_motion_scale({0.0f, 1.0f}), lmp::Error);
  CHECK_THROWS_AS(net.set_motion_scale({NAN, 1.0f}), lmp::Error);
}

TEST_CASE("weights: bad files are rejected with a message naming the tensor; the net is unchanged") {
  using Net = nn::DiffDriveNet<float>;
  Net net;
  randomise(net, 10);
  const std::string good = nn::encode_weights(net);
  const auto parse = [](const std::string& bytes) {
    return nn::parse_safetensors({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "w.safetensors");
  };
  // Edits the JSON header of a valid file (keeping the data) and returns the new file.
  const auto with_header = [&](auto edit) {
    std::uint64_t n = 0;
    for (int i = 7; i >= 0; --i) n = n << 8 | std::uint8_t(good[std::size_t(i)]);
    auto header = nlohmann::json::parse(good.substr(8, n));
    edit(header);
    std::string text = header.dump();
    std::string out(8, '\0');
    for (int i = 0; i < 8; ++i) out[std::size_t(i)] = char((text.size() >> (8 * i)) & 0xff);
    return out + text + good.substr(8 + n);
  };
  struct Case {
    const char* what;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"another dtype", with_header([](auto& h) { h["head.fc2.bias"]["dtype"] = "F16"; }), "head.fc2.bias"},
      {"a wrong shape", with_header([](auto& h) { h["trunk.conv2.weight"]["shape"] = {10, 10, 4, 1}; }),
       "'trunk.conv2.weight' has shape [10, 10, 4, 1], expected [10, 10, 2, 2]"},
      {"a tensor renamed", with_header([](auto& h) {
         h.erase("head.regression.bias");
         h["padding"] = {{"dtype", "F32"}, {"shape", {1}}, {"data_offsets", {13660 * 4, 13661 * 4}}};
       }), "'padding'"},
      {"two tensors sharing bytes", with_header([](auto& h) { h["trunk.conv5.weight"] = h["trunk.conv1.bias"]; }),
       "overlap"},
      {"a wrong architecture", with_header([](auto& h) { h["__metadata__"]["architecture"] = "RoverNet"; }),
       "architecture 'RoverNet'"},
      {"no architecture", with_header([](auto& h) { h.erase("__metadata__"); }), "architecture ''"},
      {"a motion scale of one factor", with_header([](auto& h) { h["__metadata__"]["motion_scale"] = "12.5"; }),
       "motion_scale '12.5' must be 2 finite, non-zero factors"},
      {"a motion scale of three factors", with_header([](auto& h) { h["__metadata__"]["motion_scale"] = "1,2,3"; }),
       "motion_scale '1,2,3'"},
      {"a zero motion scale", with_header([](auto& h) { h["__metadata__"]["motion_scale"] = "0,1"; }), "motion_scale '0,1'"},
      {"a motion scale of words", with_header([](auto& h) { h["__metadata__"]["motion_scale"] = "v,omega"; }),
       "motion_scale 'v,omega'"},
      {"offsets past the end", with_header([](auto& h) { h["head.fc1.bias"]["data_offsets"] = {0, 1 << 30}; }),
       "head.fc1.bias"},
      {"a truncated file", good.substr(0, good.size() - 10), "truncated"},
      {"a file without header", good.substr(0, 5), "truncated"},
      {"a header that is not JSON", [&] { std::string b = good; b[8] = '#'; return b; }(), "not valid JSON"},
      {"trailing data", good + "abcd", "bytes after the last tensor"},
  };
  const std::vector<float> before(net.parameters().begin(), net.parameters().end());
  for (const auto& c : cases) {
    const std::string what = c.what;
    CAPTURE(what);
    CHECK_THROWS_WITH_AS(nn::load_weights(net, parse(c.bytes), "w.safetensors"), doctest::Contains(c.message),
                         lmp::Error);
    CHECK(std::equal(before.begin(), before.end(), net.parameters().begin()));
  }
  // A tensor that is missing or unexpected by name, on an otherwise well-formed file.
  nn::Safetensors file = parse(good);
  file.tensors.erase("trunk.fc.bias");
  CHECK_THROWS_WITH_AS(nn::load_weights(net, file, "w.safetensors"), doctest::Contains("missing tensor 'trunk.fc.bias'"),
                       lmp::Error);
  file = parse(good);
  file.tensors["head.extra.weight"] = file.tensors["head.fc2.bias"];
  CHECK_THROWS_WITH_AS(nn::load_weights(net, file, "w.safetensors"),
                       doctest::Contains("unexpected tensor 'head.extra.weight'"), lmp::Error);
  // A NaN weight.
  file = parse(good);
  auto& bias = file.tensors["trunk.conv1.bias"].bytes;
  bias[0] = 0x00, bias[1] = 0x00, bias[2] = 0xc0, bias[3] = 0x7f;
  CHECK_THROWS_WITH_AS(nn::load_weights(net, file, "w.safetensors"), doctest::Contains("'trunk.conv1.bias' holds a non-finite"),
                       lmp::Error);
  CHECK(std::equal(before.begin(), before.end(), net.parameters().begin()));
}
