// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/model/encodings.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp {

/// The classic elevation-map traversability features (as in the widely used traversability
/// filters of elevation mapping): over a disc of the robot's footprint radius around every
/// cell, the slope of the least-squares plane, the roughness (standard deviation of the
/// heights about that plane) and the step height (the largest height difference between two
/// neighbouring cells). Computed once per map; holds no reference to it.
class TraversabilityMaps {
 public:
  /// \throws lmp::Error for a footprint radius under one cell.
  TraversabilityMaps(const Heightmap& map, double footprint_radius)
      : origin_(map.origin()), resolution_(map.resolution()), slope_(map.rows(), map.cols()),
        roughness_(map.rows(), map.cols()), step_(map.rows(), map.cols()) {
    const int k = int(std::round(footprint_radius / map.resolution()));
    if (!(k >= 1)) throw Error("traversability: the footprint radius must be at least one cell");
    const auto& h = map.heights();
    const Eigen::Index rows = h.rows(), cols = h.cols();
    // The largest neighbour difference at each cell, then its maximum over the disc.
    HeightArray local_step = HeightArray::Zero(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index c = 0; c < cols; ++c) {
        float d = 0;
        if (r + 1 < rows) d = std::max(d, std::abs(h(r + 1, c) - h(r, c)));
        if (c + 1 < cols) d = std::max(d, std::abs(h(r, c + 1) - h(r, c)));
        if (r > 0) d = std::max(d, std::abs(h(r - 1, c) - h(r, c)));
        if (c > 0) d = std::max(d, std::abs(h(r, c - 1) - h(r, c)));
        local_step(r, c) = d;
      }
    }
    // The disc's sums from each of its rows' spans: per map row, prefix sums of z, column * z
    // and z^2 (z about the map's mean height, which moves neither plane slope nor residual, so
    // that the sums stay small), and a table of maxima over power-of-two runs of local_step, so
    // that a cell costs O(k) instead of O(k^2) (the brute force over the disc is the unit
    // test's reference).
    const double mean = h.cast<double>().mean();
    const Eigen::Index stride = cols + 1;
    std::vector<double> sum_z(std::size_t(rows * stride)), sum_cz(sum_z.size()), sum_zz(sum_z.size());
    std::vector<int> level_of(std::size_t(2 * k + 2), 0);  // of a run of n: the largest 2^level <= n
    for (std::size_t n = 2; n < level_of.size(); ++n) level_of[n] = level_of[n / 2] + 1;
    const int levels = level_of.back() + 1;
    std::vector<float> run_max(std::size_t(levels * rows * cols));
    const auto run = [&](int level, Eigen::Index r, Eigen::Index c) -> float& {
      return run_max[std::size_t((level * rows + r) * cols + c)];
    };
    for (Eigen::Index r = 0; r < rows; ++r) {
      double* z = sum_z.data() + r * stride;
      double* cz = sum_cz.data() + r * stride;
      double* zz = sum_zz.data() + r * stride;
      for (Eigen::Index c = 0; c < cols; ++c) {
        const double v = double(h(r, c)) - mean;
        z[c + 1] = z[c] + v, cz[c + 1] = cz[c] + double(c) * v, zz[c + 1] = zz[c] + v * v;
        run(0, r, c) = local_step(r, c);
      }
      for (int l = 1; l < levels; ++l) {
        const Eigen::Index half = Eigen::Index(1) << (l - 1);
        for (Eigen::Index c = 0; c < cols; ++c) {
          run(l, r, c) = c + half < cols ? std::max(run(l - 1, r, c), run(l - 1, r, c + half)) : run(l - 1, r, c);
        }
      }
    }
    std::vector<int> half_width(std::size_t(k + 1));  // of the disc's row dy: dx^2 + dy^2 <= k^2
    for (int dy = 0; dy <= k; ++dy) {
      int w = 0;
      while ((w + 1) * (w + 1) + dy * dy <= k * k) ++w;
      half_width[std::size_t(dy)] = w;
    }
    const auto squares_to = [](double m) { return m * (m + 1) * (2 * m + 1) / 6; };  // 0^2 + ... + m^2
    const double res = map.resolution();
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index c = 0; c < cols; ++c) {
        // Plane z = a + b x + c y by least squares over the disc (cells off the map are left out),
        // x = dx * res and y = dy * res about the cell.
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sz = 0, sxz = 0, syz = 0, sum_z2 = 0;
        float step = 0;
        for (int dy = -k; dy <= k; ++dy) {
          const Eigen::Index rr = r + dy;
          if (rr < 0 || rr >= rows) continue;
          const int w = half_width[std::size_t(std::abs(dy))];
          const Eigen::Index lo = std::max<Eigen::Index>(0, c - w), hi = std::min<Eigen::Index>(cols - 1, c + w);
          const double count = double(hi - lo + 1), a = double(lo - c), b = double(hi - c);  // dx in [a, b], a <= 0 <= b
          const double dx_sum = (a + b) * count / 2, dx2_sum = squares_to(-a) + squares_to(b);
          const std::size_t row = std::size_t(rr * stride);
          const double z = sum_z[row + std::size_t(hi + 1)] - sum_z[row + std::size_t(lo)];
          const double cz = sum_cz[row + std::size_t(hi + 1)] - sum_cz[row + std::size_t(lo)];
          n += count, sx += dx_sum, sy += dy * count, sxx += dx2_sum, sxy += dy * dx_sum, syy += double(dy * dy) * count;
          sz += z, sxz += cz - double(c) * z, syz += dy * z;
          sum_z2 += sum_zz[row + std::size_t(hi + 1)] - sum_zz[row + std::size_t(lo)];
          const int level = level_of[std::size_t(hi - lo + 1)];
          step = std::max({step, run(level, rr, lo), run(level, rr, hi + 1 - (Eigen::Index(1) << level))});
        }
        Eigen::Matrix3d normal;
        normal << n, res * sx, res * sy, res * sx, res * res * sxx, res * res * sxy, res * sy, res * res * sxy, res * res * syy;
        const Eigen::Vector3d rhs(sz, res * sxz, res * syz);
        const Eigen::Vector3d plane = normal.ldlt().solve(rhs);
        const double residual = std::max(0.0, sum_z2 - plane.dot(rhs));  // sum (z - a.plane)^2
        slope_(r, c) = float(std::atan(std::hypot(plane[1], plane[2])));
        roughness_(r, c) = float(std::sqrt(residual / n));
        step_(r, c) = step;
      }
    }
  }

  /// (slope [rad], roughness [m], step [m]) at the cell under p (the nearest cell off the map).
  [[nodiscard]] std::array<double, 3> at(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d cell = (p - origin_) / resolution_;
    const auto r = std::clamp<Eigen::Index>(Eigen::Index(std::floor(cell.y())), 0, slope_.rows() - 1);
    const auto c = std::clamp<Eigen::Index>(Eigen::Index(std::floor(cell.x())), 0, slope_.cols() - 1);
    return {double(slope_(r, c)), double(roughness_(r, c)), double(step_(r, c))};
  }

 private:
  Eigen::Vector2d origin_;
  double resolution_;
  HeightArray slope_, roughness_, step_;
};

/// The features of one motion for the geometric model: the worst slope, roughness and step
/// along the straight segment (sampled every 5 cm, ends included), its length and the turn
/// from the heading towards it (a skid-steer rover turns in place first).
inline std::array<double, 5> geometric_features(const TraversabilityMaps& maps, const Pose2<double>& start,
                                                const Eigen::Vector2d& target) {
  const Eigen::Vector2d from = start.position(), d = target - from;
  const int samples = std::max(1, int(std::ceil(d.norm() / 0.05)));
  std::array<double, 5> f{0, 0, 0, d.norm(), std::abs(angle_difference(start.theta, std::atan2(d.y(), d.x())))};
  for (int k = 0; k <= samples; ++k) {
    const auto t = maps.at(from + d * (double(k) / samples));
    for (int i = 0; i < 3; ++i) f[std::size_t(i)] = std::max(f[std::size_t(i)], t[std::size_t(i)]);
  }
  return f;
}

/// The fitted combination: success = logistic(w . (1, f)), duration = v . (1, length, turn).
struct GeometricParameters {
  double footprint_radius = 0.3;
  std::array<double, 6> success{};   ///< bias, slope, roughness, step, length, turn
  std::array<double, 3> duration{};  ///< bias, length, turn
};

/// A classic traversability model from the elevation map as a LocalMotionModel over positions
/// with a fixed heading (the rover's setup): the baseline the learned model has to beat.
class GeometricModel {
 public:
  using Features = Eigen::Vector2d;  // the start: the maps hold everything else

  GeometricModel(std::shared_ptr<const TraversabilityMaps> maps, GeometricParameters parameters, double heading,
                 FixedHeadingTargets range = {})
      : maps_(std::move(maps)), p_(parameters), heading_(heading), range_(range) {
    if (!maps_) throw Error("GeometricModel: no traversability maps given");
  }

  [[nodiscard]] Features features(const Eigen::Vector2d& q) const { return q; }
  [[nodiscard]] bool in_range(const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) const { return range_.in_range(q1, q2); }
  [[nodiscard]] MotionEstimate estimate(const Features&, const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) const {
    if (!in_range(q1, q2)) return {0, 0};
    return predict(p_, geometric_features(*maps_, {q1.x(), q1.y(), heading_}, q2));
  }

  [[nodiscard]] static MotionEstimate predict(const GeometricParameters& p, const std::array<double, 5>& f) {
    double z = p.success[0];
    for (std::size_t i = 0; i < 5; ++i) z += p.success[i + 1] * f[i];
    return {1 / (1 + std::exp(-z)), p.duration[0] + p.duration[1] * f[3] + p.duration[2] * f[4]};
  }

 private:
  std::shared_ptr<const TraversabilityMaps> maps_;
  GeometricParameters p_;
  double heading_;
  FixedHeadingTargets range_;
};

/// Fits the weights of the success score by logistic regression (Newton's method with a small
/// ridge, which keeps it finite on separable data) and the duration by least squares on the
/// successful motions. \throws lmp::Error without both outcomes.
inline void fit_geometric(const std::vector<std::array<double, 5>>& features, const std::vector<bool>& success,
                          const std::vector<double>& duration, GeometricParameters& p) {
  const std::size_t n = features.size();
  if (n == 0 || success.size() != n || duration.size() != n) throw Error("fit_geometric: mismatched or empty data");
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const auto row = [&](std::size_t i) {
    Vector6 x;
    x << 1, features[i][0], features[i][1], features[i][2], features[i][3], features[i][4];
    return x;
  };
  std::size_t positives = 0;
  for (const bool s : success) positives += s;
  if (positives == 0 || positives == n) throw Error("fit_geometric: needs successes and failures");
  Vector6 w = Vector6::Zero();
  w[0] = std::log(double(positives) / double(n - positives));
  for (int iteration = 0; iteration < 50; ++iteration) {
    Matrix6 hessian = 1e-6 * double(n) * Matrix6::Identity();
    Vector6 gradient = 1e-6 * double(n) * w;
    for (std::size_t i = 0; i < n; ++i) {
      const Vector6 x = row(i);
      const double q = 1 / (1 + std::exp(-w.dot(x)));
      gradient -= (double(success[i]) - q) * x;
      hessian += q * (1 - q) * x * x.transpose();
    }
    const Vector6 step = hessian.ldlt().solve(gradient);
    w -= step;
    if (step.norm() < 1e-10 * (1 + w.norm())) break;
  }
  for (int i = 0; i < 6; ++i) p.success[std::size_t(i)] = w[i];
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!success[i]) continue;
    const Eigen::Vector3d x(1, features[i][3], features[i][4]);
    normal += x * x.transpose();
    rhs += x * duration[i];
  }
  const Eigen::Vector3d v = normal.ldlt().solve(rhs);
  p.duration = {v[0], v[1], v[2]};
}

}  // namespace lmp
