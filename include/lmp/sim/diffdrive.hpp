// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/sim/failure.hpp>
#include <lmp/space/unicycle.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp::sim {

/// A part of the robot: a rectangle in the robot frame (x forward, y left, metres) whose bottom
/// is `bottom` metres above the ground. A heightmap cell under it higher than that is a contact.
struct BodyPart {
  double x0, x1;  ///< forward extent
  double y0, y1;  ///< leftward extent
  double bottom;
};

/// A Thymio-like differential drive (about 11 x 11 cm, 5 mm ground clearance) with a rigid arm
/// on its right (10 x 2 cm, bottom 4 cm up, so it passes over low obstacles). The learned
/// model never sees these numbers: it learns the arm from collisions.
struct DiffDriveBody {
  std::vector<BodyPart> parts{{-0.055, 0.055, -0.055, 0.055, 0.005}, {-0.01, 0.01, -0.155, -0.055, 0.04}};

  /// \throws lmp::Error for an empty body or a degenerate or non-finite part.
  void check() const {
    if (parts.empty()) throw Error("diffdrive body: no parts");
    for (const auto& p : parts) {
      if (!(p.x1 > p.x0) || !(p.y1 > p.y0) || !std::isfinite(p.x0 + p.x1 + p.y0 + p.y1 + p.bottom)) {
        throw Error("diffdrive body: every part needs finite extents with x1 > x0 and y1 > y0");
      }
    }
  }
};

/// The outcome of one motion: success = no contact during the whole duration.
struct MotionOutcome {
  bool success = true;
  double contact_time = 0;  ///< seconds until the first contact (the duration if none)
  double distance = 0;      ///< metres travelled until then
  Pose2<double> end;        ///< the last pose without contact
};

/// Kinematic collision simulation of a differential drive among obstacles (Sec. V-B): exact
/// unicycle arcs sampled at `rate` Hz, contact = any point of a part over a heightmap cell
/// higher than the part's bottom. Points are spaced at most half a cell apart; along a motion
/// only the parts' outlines are tested, since an obstacle cannot get inside a part that started
/// free without crossing its outline between two samples (1 mm apart at 8 cm/s and 100 Hz).
class DiffDriveSimulator {
 public:
  /// \throws lmp::Error for a bad body or a non-positive rate.
  DiffDriveSimulator(const Heightmap& map, DiffDriveBody body = {}, double rate = 100)
      : map_(map), body_(std::move(body)), rate_(rate) {
    body_.check();
    if (!std::isfinite(rate) || !(rate > 0)) throw Error("diffdrive simulator: the rate must be positive");
    const double step = map.resolution() / 2;
    for (std::size_t k = 0; k < body_.parts.size(); ++k) {
      const auto& p = body_.parts[k];
      const int nx = std::max(1, int(std::ceil((p.x1 - p.x0) / step))), ny = std::max(1, int(std::ceil((p.y1 - p.y0) / step)));
      for (int i = 0; i <= nx; ++i) {
        for (int j = 0; j <= ny; ++j) {
          const Point point{p.x0 + (p.x1 - p.x0) * i / nx, p.y0 + (p.y1 - p.y0) * j / ny, p.bottom};
          (i == 0 || j == 0 || i == nx || j == ny ? outline_ : interior_).push_back(point);
        }
      }
    }
  }

  [[nodiscard]] const Heightmap& map() const { return map_; }
  [[nodiscard]] const DiffDriveBody& body() const { return body_; }

  /// Whether the robot at pose q touches an obstacle (or stands off the map).
  [[nodiscard]] bool collides(const Pose2<double>& q) const { return touches(q, outline_) || touches(q, interior_); }

  /// Drives u from a contact-free pose q for `duration` seconds.
  [[nodiscard]] MotionOutcome simulate(const Pose2<double>& q, const Twist& u, double duration) const {
    MotionOutcome out{.success = true, .contact_time = duration, .distance = std::abs(u.v) * duration, .end = q};
    const int steps = std::max(1, int(std::ceil(duration * rate_)));
    for (int k = 1; k <= steps; ++k) {
      const double t = duration * k / steps;
      const Pose2<double> p = unicycle_arc(q, u, t);
      if (touches(p, outline_)) {
        out.success = false;
        out.contact_time = t;
        out.distance = std::abs(u.v) * duration * (k - 1) / steps;
        return out;
      }
      out.end = p;
    }
    return out;
  }

 private:
  struct Point {
    double x, y, bottom;
  };

  [[nodiscard]] bool touches(const Pose2<double>& q, const std::vector<Point>& points) const {
    const double c = std::cos(q.theta), s = std::sin(q.theta);
    const auto& h = map_.heights();
    for (const Point& p : points) {
      const double x = q.x + c * p.x - s * p.y, y = q.y + s * p.x + c * p.y;
      const double u = (x - map_.origin().x()) / map_.resolution(), v = (y - map_.origin().y()) / map_.resolution();
      if (!(u >= 0 && v >= 0 && u < double(map_.cols()) && v < double(map_.rows()))) return true;  // off the map
      if (h(Eigen::Index(v), Eigen::Index(u)) > p.bottom) return true;
    }
    return false;
  }

  const Heightmap& map_;
  DiffDriveBody body_;
  double rate_;
  std::vector<Point> outline_, interior_;
};

/// One labelled local motion: a control held from a start pose.
struct ControlSegment {
  Pose2<double> start;
  Twist control;
  bool success;
  double distance;  ///< metres travelled before the first contact (regression label)
};

/// The paper's data collection (Sec. V-B): from a random contact-free pose the robot drives at
/// +-speed with a turn rate drawn anew every `omega_period` seconds; on a contact it reverses.
/// The run is cut into segments of `segment` seconds of constant control, each labelled.
/// A robot that cannot move either way is put down at a new random pose.
struct CollectionParameters {
  UnicycleLimits limits{};
  double omega_period = 2.0;
  std::size_t segments = 1000;
};

/// A random contact-free pose, or throws after many tries. \throws lmp::Error on a full map.
inline Pose2<double> random_free_pose(const DiffDriveSimulator& sim, Rng& rng) {
  const auto& map = sim.map();
  for (int attempt = 0; attempt < 100'000; ++attempt) {
    const Pose2<double> q{map.origin().x() + uniform(rng, 0, map.extent().x()),
                          map.origin().y() + uniform(rng, 0, map.extent().y()), uniform(rng, -M_PI, M_PI)};
    if (!sim.collides(q)) return q;
  }
  throw Error("diffdrive collection: no contact-free pose found on the map");
}

inline std::vector<ControlSegment> collect_segments(const DiffDriveSimulator& sim, const CollectionParameters& p, Rng& rng) {
  std::vector<ControlSegment> log;
  log.reserve(p.segments);
  Pose2<double> q = random_free_pose(sim, rng);
  double v = p.limits.speed;
  double omega = uniform(rng, -p.limits.max_turn_rate, p.limits.max_turn_rate);
  const double segment = p.limits.duration;
  const auto segments_per_omega = std::max<std::size_t>(1, std::size_t(std::lround(p.omega_period / segment)));
  std::size_t since_omega = 0, stalled = 0;
  while (log.size() < p.segments) {
    if (since_omega == segments_per_omega) {
      omega = uniform(rng, -p.limits.max_turn_rate, p.limits.max_turn_rate);
      since_omega = 0;
    }
    const MotionOutcome o = sim.simulate(q, {v, omega}, segment);
    log.push_back({q, {v, omega}, o.success, o.distance});
    ++since_omega;
    q = o.end;
    if (!o.success) v = -v;  // reverse on contact
    stalled = o.distance > 1e-3 ? 0 : stalled + 1;
    if (stalled >= 2) {  // wedged: contacts both ways
      q = random_free_pose(sim, rng);
      stalled = 0;
    }
  }
  return log;
}

/// Replays a plan's controls, each held `duration` seconds, from `start`, stopping at the first
/// motion that touches an obstacle (a start that touches one fails its first motion at once).
inline PlanRun execute_controls(const DiffDriveSimulator& simulator, const Pose2<double>& start,
                                const std::vector<Twist>& controls, double duration) {
  PlanRun run;
  run.planned = controls.size();
  Pose2<double> q = start;
  for (const Twist& u : controls) {
    if (simulator.collides(q)) {
      run.segments.push_back({false, int(Failure::contact), 0, q});
      break;
    }
    const MotionOutcome o = simulator.simulate(q, u, duration);
    run.segments.push_back({o.success, int(o.success ? Failure::none : Failure::contact), o.contact_time, o.end});
    if (!o.success) break;
    q = o.end;
  }
  return run;
}

}  // namespace lmp::sim
