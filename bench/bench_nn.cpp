// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Evaluations per second of both local-motion networks, single-threaded: full evaluation at
// batch 1 and 64, features only, head only (single and batched over 64 motions); GFLOP/s from
// the layers' counted FLOPs; the machine's FP32 FMA peak from an FMA loop in the same run; and,
// when LibTorch is found, the same architectures with the same weights in LibTorch.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include <lmp/nn/architectures.hpp>
#include <lmp/nn/bf16_net.hpp>
#include <lmp/random.hpp>

#ifdef LMP_BENCH_LIBTORCH
#include <torch/torch.h>
#endif

namespace {

template <class Net>
struct Fixture {
  Net net;
  std::vector<std::vector<float>> patches;
  std::vector<typename Net::Motion> motions;
  typename Net::Workspace ws;

  Fixture() {
    lmp::Rng rng(1);
    for (auto& p : net.parameters()) p = float(lmp::uniform(rng, -0.2, 0.2));
    for (int k = 0; k < 64; ++k) {
      patches.emplace_back(Net::patch_values);
      for (auto& v : patches.back()) v = float(lmp::uniform(rng, 0, 0.3));
      motions.emplace_back(float(lmp::uniform(rng, -0.5, 0.5)), float(lmp::uniform(rng, -0.5, 0.5)));
    }
  }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void rates(benchmark::State& state, double evaluations_per_iteration, double flops_per_evaluation) {
  const double evaluations = double(state.iterations()) * evaluations_per_iteration;
  state.counters["evals_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(evaluations * flops_per_evaluation * 1e-9, benchmark::Counter::kIsRate);
}

template <class Net>
void bench_full(benchmark::State& state) {
  Fixture<Net> f;
  const auto batch = std::size_t(state.range(0));
  for (auto _ : state) {
    for (std::size_t k = 0; k < batch; ++k) {
      benchmark::DoNotOptimize(f.net.evaluate(f.patches[k].data(), f.motions[k], f.ws));
    }
  }
  rates(state, double(batch), double(Net::feature_flops + Net::head_flops));
}

// The same network with its convolutions in bfloat16 (nn::Bf16Net; skipped without AVX-512 BF16).
template <class Net>
void bench_full_bf16(benchmark::State& state) {
  if (!lmp::nn::cpu_has_avx512_bf16()) return state.SkipWithError("this CPU lacks AVX-512 BF16");
  Fixture<Net> f;
  const lmp::nn::Bf16Net<Net> net(f.net);
  typename lmp::nn::Bf16Net<Net>::Workspace ws;
  const auto batch = std::size_t(state.range(0));
  for (auto _ : state) {
    for (std::size_t k = 0; k < batch; ++k) benchmark::DoNotOptimize(net.evaluate(f.patches[k].data(), f.motions[k], ws));
  }
  rates(state, double(batch), double(Net::feature_flops + Net::head_flops));
}

template <class Net>
void bench_features(benchmark::State& state) {
  Fixture<Net> f;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.net.features(f.patches[k++ % 64].data(), f.ws));
  }
  rates(state, 1, double(Net::feature_flops));
}

template <class Net>
void bench_head(benchmark::State& state) {
  Fixture<Net> f;
  const typename Net::Features features = f.net.features(f.patches[0].data(), f.ws);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.net.head(features, f.motions[k++ % 64]));
  }
  rates(state, 1, double(Net::head_flops));
}

template <class Net>
void bench_head_batched(benchmark::State& state) {
  Fixture<Net> f;
  const typename Net::Features features = f.net.features(f.patches[0].data(), f.ws);
  std::vector<lmp::nn::Estimate<float>> out(64);
  for (auto _ : state) {
    f.net.head(features, f.motions, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  // The features' share of fc1 is computed once per call, not once per motion.
  constexpr double shared = 2.0 * Net::feature_size * Net::hidden1;
  rates(state, 64, double(Net::head_flops) - shared + shared / 64);
}

// The peaks measured by this run (GFLOP/s), for the layers' fractions of them.
double fp32_peak = 0, bf16_peak = 0;

// The FP32 FMA peak of one core: 12 independent chains of vector FMAs, as wide as the
// compiler's target allows (-march=native).
void bench_fma_peak(benchmark::State& state) {
  using V = float __attribute__((vector_size(64)));
  constexpr int chains = 12;
  V acc[chains];
  V a, b;
  for (int i = 0; i < 16; ++i) a[i] = 0.999f, b[i] = 0.001f;
  for (int c = 0; c < chains; ++c) acc[c] = a * float(c);
  constexpr int inner = 1000;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (int i = 0; i < inner; ++i) {
      for (int c = 0; c < chains; ++c) acc[c] = acc[c] * a + b;
    }
    for (int c = 0; c < chains; ++c) benchmark::DoNotOptimize(acc[c]);
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(double(state.iterations()) * inner * chains * 16 * 2 * 1e-9, benchmark::Counter::kIsRate);
  fp32_peak = double(state.iterations()) * inner * chains * 16 * 2 * 1e-9 / seconds_since(start);
}

#if LMP_X86_BF16
// The bfloat16 peak: 12 independent chains of vdpbf16ps (32 multiply-adds each).
LMP_BF16_TARGET void bf16_peak_loop(benchmark::State& state) {
  constexpr int chains = 12;
  __m512 acc[chains];
  for (int c = 0; c < chains; ++c) acc[c] = _mm512_set1_ps(float(c));
  const __m512bh a = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.999f), _mm512_set1_ps(0.001f));
  constexpr int inner = 1000;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (int i = 0; i < inner; ++i) {
      for (int c = 0; c < chains; ++c) acc[c] = _mm512_dpbf16_ps(acc[c], a, a);
    }
    for (int c = 0; c < chains; ++c) benchmark::DoNotOptimize(acc[c]);
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(double(state.iterations()) * inner * chains * 32 * 2 * 1e-9, benchmark::Counter::kIsRate);
  bf16_peak = double(state.iterations()) * inner * chains * 32 * 2 * 1e-9 / seconds_since(start);
}
#endif

void bench_bf16_peak(benchmark::State& state) {
#if LMP_X86_BF16
  if (lmp::nn::cpu_has_avx512_bf16()) return bf16_peak_loop(state);
#endif
  state.SkipWithError("this CPU lacks AVX-512 BF16");
}

#if LMP_X86_BF16
// The int8 peak, for what an int8 trunk could gain (lmp has none: see the README): 12 chains
// of vpdpbusd (64 multiply-adds of unsigned by signed bytes each, into int32).
__attribute__((target("avx512f,avx512vnni"))) void int8_peak_loop(benchmark::State& state) {
  constexpr int chains = 12;
  __m512i acc[chains];
  for (int c = 0; c < chains; ++c) acc[c] = _mm512_set1_epi32(c);
  const __m512i a = _mm512_set1_epi8(3), b = _mm512_set1_epi8(-2);
  constexpr int inner = 1000;
  for (auto _ : state) {
    for (int i = 0; i < inner; ++i) {
      for (int c = 0; c < chains; ++c) acc[c] = _mm512_dpbusd_epi32(acc[c], a, b);
    }
    for (int c = 0; c < chains; ++c) benchmark::DoNotOptimize(acc[c]);
  }
  state.counters["GOP_per_s"] =
      benchmark::Counter(double(state.iterations()) * inner * chains * 64 * 2 * 1e-9, benchmark::Counter::kIsRate);
}
#endif

void bench_int8_peak(benchmark::State& state) {
#if LMP_X86_BF16
  if (__builtin_cpu_supports("avx512vnni")) return int8_peak_loop(state);
#endif
  state.SkipWithError("this CPU lacks AVX-512 VNNI");
}

using DiffDrive = lmp::nn::DiffDriveNet<float>;
using Rover = lmp::nn::RoverNet<float>;

}  // namespace

BENCHMARK(bench_fma_peak);
BENCHMARK(bench_bf16_peak);
BENCHMARK(bench_int8_peak);
BENCHMARK_TEMPLATE(bench_full, DiffDrive)->Arg(1)->Arg(64);
BENCHMARK_TEMPLATE(bench_full, Rover)->Arg(1)->Arg(64);
BENCHMARK_TEMPLATE(bench_full_bf16, DiffDrive)->Arg(1);
BENCHMARK_TEMPLATE(bench_full_bf16, Rover)->Arg(1);
BENCHMARK_TEMPLATE(bench_features, DiffDrive);
BENCHMARK_TEMPLATE(bench_features, Rover);
BENCHMARK_TEMPLATE(bench_head, DiffDrive);
BENCHMARK_TEMPLATE(bench_head, Rover);
BENCHMARK_TEMPLATE(bench_head_batched, DiffDrive);
BENCHMARK_TEMPLATE(bench_head_batched, Rover);

#ifdef LMP_BENCH_LIBTORCH
namespace {

// The same architectures in LibTorch, with lmp's weights copied in by tensor name.
struct TorchNet : torch::nn::Module {
  std::vector<torch::nn::Conv2d> convs;
  torch::nn::Linear fc{nullptr}, fc1{nullptr}, fc2{nullptr}, success{nullptr}, regression{nullptr};

  TorchNet(std::vector<int> filters, int kernel, int flat) {
    int in = 1;
    for (std::size_t i = 0; i < filters.size(); ++i) {
      convs.push_back(register_module("conv" + std::to_string(i + 1),
                                      torch::nn::Conv2d(torch::nn::Conv2dOptions(in, filters[i], kernel))));
      in = filters[i];
    }
    fc = register_module("fc", torch::nn::Linear(flat, 64));
    fc1 = register_module("fc1", torch::nn::Linear(66, 64));
    fc2 = register_module("fc2", torch::nn::Linear(64, 32));
    success = register_module("success", torch::nn::Linear(32, 2));
    regression = register_module("regression", torch::nn::Linear(32, 1));
  }

  std::pair<torch::Tensor, torch::Tensor> forward(torch::Tensor patch, torch::Tensor motion) {
    torch::Tensor x = patch.unsqueeze(1);
    for (auto& conv : convs) x = torch::max_pool2d(torch::relu(conv->forward(x)), 2, 2);
    x = torch::relu(fc->forward(torch::flatten(x, 1)));
    x = torch::relu(fc1->forward(torch::cat({x, motion}, 1)));
    x = torch::relu(fc2->forward(x));
    return {torch::softmax(success->forward(x), 1), regression->forward(x)};
  }

  template <class Net>
  void copy_from(const Net& net) {
    std::vector<std::string> names;
    const auto specs = Net::tensors_with_names(names);
    torch::NoGradGuard no_grad;
    auto params = named_parameters();
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::string key = names[i].substr(names[i].find('.') + 1);  // drop "trunk." / "head."
      std::vector<std::int64_t> shape(specs[i].shape.begin(), specs[i].shape.end());
      params[key].copy_(torch::from_blob(const_cast<float*>(net.parameters().data() + specs[i].offset), shape).clone());
    }
  }
};

template <class Net>
void bench_libtorch(benchmark::State& state) {
  torch::set_num_threads(1);
  Fixture<Net> f;
  const bool rover = Net::patch_size == 100;
  TorchNet torch_net(rover ? std::vector<int>{16, 16, 32, 32} : std::vector<int>{10, 10, 8, 6}, rover ? 3 : 2,
                     rover ? 512 : 96);
  torch_net.copy_from(f.net);
  torch_net.eval();
  const auto batch = std::int64_t(state.range(0));
  torch::Tensor patches = torch::empty({batch, Net::patch_size, Net::patch_size});
  torch::Tensor motions = torch::empty({batch, 2});
  for (std::int64_t k = 0; k < batch; ++k) {
    std::copy(f.patches[std::size_t(k)].begin(), f.patches[std::size_t(k)].end(),
              patches.data_ptr<float>() + k * std::int64_t(Net::patch_values));
    motions[k][0] = f.motions[std::size_t(k)][0];
    motions[k][1] = f.motions[std::size_t(k)][1];
  }
  // The same answers as lmp's, or the comparison means nothing.
  {
    torch::NoGradGuard no_grad;
    const auto [p, r] = torch_net.forward(patches, motions);
    const float lmp_p = f.net.evaluate(f.patches[0].data(), f.motions[0], f.ws).success;
    if (std::abs(p[0][0].item<float>() - lmp_p) > 1e-4f) state.SkipWithError("LibTorch and lmp disagree");
  }
  for (auto _ : state) {
    torch::NoGradGuard no_grad;
    benchmark::DoNotOptimize(torch_net.forward(patches, motions));
  }
  rates(state, double(batch), double(Net::feature_flops + Net::head_flops));
}

}  // namespace

BENCHMARK_TEMPLATE(bench_libtorch, DiffDrive)->Arg(1)->Arg(64);
BENCHMARK_TEMPLATE(bench_libtorch, Rover)->Arg(1)->Arg(64);
#endif

namespace {

// One layer's forward pass, to see where a network's time goes.
template <class L>
void bench_layer(benchmark::State& state) {
  lmp::Rng rng(2);
  std::vector<float> params(L::parameter_count), in(L::In::size), out(L::Out::size), scratch(L::scratch_size);
  for (auto& v : params) v = float(lmp::uniform(rng, -0.2, 0.2));
  for (auto& v : in) v = float(lmp::uniform(rng, 0, 1));
  for (auto _ : state) {
    L::template forward<float>(params.data(), in.data(), out.data(), scratch.data(), {});
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(double(state.iterations()) * double(L::flops) * 1e-9, benchmark::Counter::kIsRate);
}

// Where one full trunk pass spends its time: each layer's share and its rate as a fraction of
// the peak of its own arithmetic (measured earlier in this run: bench_fma_peak, bench_bf16_peak).
// bf16 runs the layers as nn::Bf16Net does: each convolution with its pool and ReLU where they
// fuse (the share then covers all three), the rest in float.
template <class Net, bool bf16>
void bench_trunk_layers(benchmark::State& state) {
  using Trunk = typename Net::Trunk;
  constexpr std::size_t count = Trunk::layer_count;
  if (bf16 && !lmp::nn::cpu_has_avx512_bf16()) return state.SkipWithError("this CPU lacks AVX-512 BF16");
  Fixture<Net> f;
  const float* params = f.net.parameters().data();
  auto& t = f.ws.trunk;
  std::vector<std::vector<std::uint32_t>> packed(count);
  std::vector<std::uint32_t> pairs;
  std::array<double, count> seconds{};
  std::array<bool, count> skipped{};
  const auto layer = [&]<std::size_t I>(std::integral_constant<std::size_t, I>) {
    using L = typename Trunk::template LayerAt<I>;
    const float* in = I == 0 ? f.patches[0].data() : t.activations.data() + Trunk::activation_offsets[I == 0 ? 0 : I - 1];
    float* out = t.activations.data() + Trunk::activation_offsets[I];
    const float* p = params + Trunk::parameter_offsets[I];
    if (skipped[I]) return;
    const auto start = std::chrono::steady_clock::now();
#if LMP_X86_BF16
    if constexpr (bf16 && lmp::nn::detail::is_direct_conv<L>::value) {
      using B = lmp::nn::Bf16Conv2d<L>;
      if (packed[I].empty()) packed[I].resize(B::packed_size), B::pack(p, packed[I].data());
      if (pairs.size() < B::pairs_size) pairs.resize(B::pairs_size);
      if constexpr (B::can_pool && I + 2 < count) {  // the trunk's blocks: conv, pool, ReLU
        B::forward_pooled(packed[I].data(), p + L::weight_count, in, t.activations.data() + Trunk::activation_offsets[I + 2],
                          pairs.data());
        skipped[I + 1] = skipped[I + 2] = true;
      } else {
        B::forward(packed[I].data(), p + L::weight_count, in, out, pairs.data());
      }
      seconds[I] += seconds_since(start);
      return;
    }
#endif
    L::template forward<float>(p, in, out, t.scratch.data() + Trunk::scratch_offsets[I], {});
    seconds[I] += seconds_since(start);
  };
  const auto pass = [&] {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (layer(std::integral_constant<std::size_t, I>{}), ...); }(
        std::make_index_sequence<count>());
  };
  pass();  // packs the weights and finds the fused layers
  seconds.fill(0);
  for (auto _ : state) {
    pass();
    benchmark::ClobberMemory();
  }
  double total = 0;
  for (const double s : seconds) total += s;
  std::size_t conv = 0;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (([&] {
       using L = typename Trunk::template LayerAt<I>;
       if constexpr (L::parameter_count > 0) {  // the layers with weights, by the trunk's names
         const std::string name(Net::Arch::trunk_names[conv++]);
         const bool reduced = bf16 && lmp::nn::detail::is_direct_conv<L>::value;
         state.counters[name + "_share"] = seconds[I] / total;
         const double peak = reduced ? bf16_peak : fp32_peak;
         const double rate = double(L::flops) * double(state.iterations()) * 1e-9 / seconds[I];
         if (peak > 0) state.counters[name + "_of_peak"] = rate / peak;
       }
     }()),
     ...);
  }(std::make_index_sequence<count>());
  state.counters["other_share"] = [&] {
    double weighted = 0;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((weighted += Trunk::template LayerAt<I>::parameter_count > 0 ? seconds[I] : 0), ...);
    }(std::make_index_sequence<count>());
    return (total - weighted) / total;
  }();
}

using RoverArch = lmp::nn::RoverNetArch;
BENCHMARK_TEMPLATE(bench_layer, RoverArch::B1::Conv);
BENCHMARK_TEMPLATE(bench_layer, RoverArch::B1::Pool);
BENCHMARK_TEMPLATE(bench_layer, RoverArch::B2::Conv);
BENCHMARK_TEMPLATE(bench_layer, RoverArch::B3::Conv);
BENCHMARK_TEMPLATE(bench_layer, RoverArch::B4::Conv);
BENCHMARK_TEMPLATE(bench_trunk_layers, Rover, false);
BENCHMARK_TEMPLATE(bench_trunk_layers, Rover, true);
BENCHMARK_TEMPLATE(bench_trunk_layers, DiffDrive, false);
BENCHMARK_TEMPLATE(bench_trunk_layers, DiffDrive, true);

}  // namespace
