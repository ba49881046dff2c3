// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// The rover on rough terrain (setup A) in MuJoCo 2.2 (Debian libmujoco-dev). Only this header
// needs MuJoCo; link mujoco::mujoco to use it.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/sim/failure.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp::sim {

/// How the rover steers to a target.
enum class RoverSteering {
  /// Turns in place while it faces more than `turn_in_place` away from the target, else drives
  /// at it: the arrival heading varies (the controller of data/rover and the fixed-heading setup).
  towards_target,
  /// Turns in place until it faces the target within `align`, then tracks the line from its start
  /// to the target (backing up along it after an overshoot), so that it arrives heading along
  /// that line: the heading a planner predicts (within a few degrees on flat ground). Tracking
  /// the line from the start, not from where the turn ended, undoes any slide while turning
  /// (on hills: median 7.8 degrees off instead of 17.5). A rover that strays far turns again
  /// and tracks a new line from where it stands.
  along_line,
};

/// The rover, its controller and the outcome rules (after ../shared/SIMULATION-NOTES.md: a
/// Pioneer-3AT-like skid-steer rover, P controller at 50 Hz, success within 5 cm).
struct RoverParameters {
  double timestep = 0.004;        ///< s, implicit integrator
  double settle_seconds = 1.0;    ///< resting at the start pose before a motion
  double timeout = 10.0;          ///< s per motion
  double tolerance = 0.05;        ///< m: success
  double max_speed = 0.3;         ///< m/s
  RoverSteering steering = RoverSteering::towards_target;
  double turn_in_place = 0.35;    ///< rad of heading error above which the rover (again) turns in place
  double align = 0.05;            ///< along_line: rad, it turns in place until it faces the target this well
  double lookahead = 0.15;        ///< along_line: m, it steers back onto the line this far ahead
  double min_turn_rate = 0.6;     ///< along_line: rad/s commanded at least while turning in place
  double heading_gain = 2.0;      ///< rad/s per rad of heading error
  double distance_gain = 1.5;     ///< m/s per m to go
  double yaw_compensation = 3.0;  ///< skid-steer wheels slip: command this many times the turn rate
  double stuck_seconds = 2.0;     ///< stuck: less than 1 cm and 3 degrees of progress in this long
  double flip_cos = 0.5;          ///< flipped: the chassis' up axis below cos 60 degrees
};

/// The outcome of one motion: success within the tolerance, or a failure reason.
struct RoverOutcome {
  bool success = false;
  Failure failure = Failure::none;
  double duration = 0;  ///< seconds until within the tolerance (success) or until the failure
  Pose2<double> end;
};

/// One MuJoCo world: the heightmap as an hfield and the rover on it. Not copyable; one per thread.
class RoverSimulator {
 public:
  /// \throws lmp::Error if MuJoCo rejects the model (the message is MuJoCo's).
  explicit RoverSimulator(const Heightmap& map, RoverParameters p = {}) : map_(map), p_(p) {
    const auto& h = map.heights();
    const float lo = h.minCoeff(), hi = h.maxCoeff();
    const double elevation = std::max(double(hi - lo), 1e-3);
    // hfield vertices sit on the cell centres: the field spans (cells - 1) cells.
    const double rx = 0.5 * double(map.cols() - 1) * map.resolution(), ry = 0.5 * double(map.rows() - 1) * map.resolution();
    const Eigen::Vector2d centre = map.origin() + 0.5 * map.extent();
    std::ostringstream xml;
    xml << "<mujoco model='lmp rover'><compiler angle='radian'/><size nconmax='1000' njmax='2000'/>"
        << "<option timestep='" << p.timestep << "' integrator='implicit' cone='pyramidal'/>"
        << "<asset><hfield name='terrain' nrow='" << map.rows() << "' ncol='" << map.cols() << "' size='" << rx << " " << ry
        << " " << elevation << " 0.1'/></asset>"
        << "<default><geom friction='0.9 0.005 0.0001'/></default><worldbody>"
        << "<geom name='ground' type='hfield' hfield='terrain' pos='" << centre.x() << " " << centre.y() << " " << lo << "'/>"
        << "<body name='chassis' pos='0 0 1'><freejoint/>"
        // Mass and inertia from a 0.42 x 0.30 x 0.14 m box; contacts through capsules (box-hfield
        // contacts misbehave on slopes in MuJoCo 2.2).
        << "<geom type='box' size='0.21 0.15 0.07' mass='10' contype='0' conaffinity='0'/>";
    for (const double y : {-0.13, 0.13}) {
      for (const double z : {-0.05, 0.05}) {
        xml << "<geom type='capsule' size='0.02' fromto='-0.19 " << y << " " << z << " 0.19 " << y << " " << z << "' mass='0'/>";
      }
    }
    for (const double x : {-0.19, 0.19}) {
      xml << "<geom type='capsule' size='0.02' fromto='" << x << " -0.13 -0.05 " << x << " 0.13 -0.05' mass='0'/>";
    }
    const char* names[4] = {"fl", "fr", "rl", "rr"};
    const double wx[4] = {0.135, 0.135, -0.135, -0.135}, wy[4] = {0.2, -0.2, 0.2, -0.2};
    for (int i = 0; i < 4; ++i) {
      xml << "<body name='" << names[i] << "' pos='" << wx[i] << " " << wy[i] << " -0.03'><joint name='" << names[i]
          << "' type='hinge' axis='0 1 0' damping='0.05'/><geom type='cylinder' size='0.11 0.04' zaxis='0 1 0' mass='0.5'/></body>";
    }
    xml << "</body></worldbody><actuator>";
    for (const char* n : names) {
      xml << "<velocity joint='" << n << "' kv='20' ctrllimited='true' ctrlrange='-12 12' forcelimited='true' forcerange='-30 30'/>";
    }
    xml << "</actuator></mujoco>";
    const std::string text = xml.str();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), "rover.xml", int(text.size())) != 0) throw Error("rover: MuJoCo's VFS is full");
    std::copy(text.begin(), text.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), "rover.xml")]));
    char error[1000] = "";
    model_ = mj_loadXML("rover.xml", vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!model_) throw Error(std::string("rover: MuJoCo rejected the model: ") + error);
    // MuJoCo's hfield rows run along +y, as the heightmap's do.
    for (Eigen::Index r = 0; r < h.rows(); ++r) {
      for (Eigen::Index c = 0; c < h.cols(); ++c) {
        model_->hfield_data[r * h.cols() + c] = float((h(r, c) - lo) / elevation);
      }
    }
    data_ = mj_makeData(model_);
    chassis_ = mj_name2id(model_, mjOBJ_BODY, "chassis");
  }
  ~RoverSimulator() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  RoverSimulator(const RoverSimulator&) = delete;
  RoverSimulator& operator=(const RoverSimulator&) = delete;

  /// Puts the rover down above pose q, lets it settle with the wheels held, and returns the
  /// pose it settled at. \throws lmp::Error if q lies off the map.
  Pose2<double> settle(const Pose2<double>& q) {
    if (!map_.contains(q.x, q.y)) throw Error("rover: the start pose lies off the map");
    mj_resetData(model_, data_);
    double ground = -1e9;  // the highest ground under the rover's footprint
    for (double a = -0.3; a <= 0.3; a += 0.05) {
      for (double b = -0.3; b <= 0.3; b += 0.05) ground = std::max(ground, double(map_.height_at(q.x + a, q.y + b)));
    }
    mjtNum* qpos = data_->qpos;
    qpos[0] = q.x, qpos[1] = q.y, qpos[2] = ground + 0.14 + 0.02;
    qpos[3] = std::cos(q.theta / 2), qpos[4] = 0, qpos[5] = 0, qpos[6] = std::sin(q.theta / 2);
    mj_forward(model_, data_);
    run(p_.settle_seconds, 0, 0);
    return pose();
  }

  /// Drives from where the rover stands to the world point `target`, steering as
  /// RoverParameters::steering says.
  RoverOutcome drive_to(const Eigen::Vector2d& target) {
    RoverOutcome out;
    const int control_every = std::max(1, int(std::lround(0.02 / p_.timestep)));  // 50 Hz
    Pose2<double> anchor = pose();
    double anchor_time = 0;
    Steering steering{.turning = true, .line_set = true, .from = anchor.position(),
                      .along = (target - anchor.position()).normalized()};
    for (int step = 0;; ++step) {
      const double t = step * p_.timestep;
      const Pose2<double> q = pose();
      out.end = q;
      out.duration = t;
      const Eigen::Vector2d to_go = target - q.position();
      if (to_go.norm() <= p_.tolerance) return out.success = true, out;
      if (up_z() < p_.flip_cos) return out.failure = Failure::flipped, out;
      if (!map_.contains(q.x, q.y)) return out.failure = Failure::off_map, out;
      if (t >= p_.timeout) return out.failure = Failure::timeout, out;
      if (t - anchor_time >= p_.stuck_seconds) {
        if ((q.position() - anchor.position()).norm() < 0.01 && std::abs(angle_difference(q.theta, anchor.theta)) < 0.0524) {
          return out.failure = Failure::stuck, out;
        }
        anchor = q, anchor_time = t;
      }
      if (step % control_every == 0) {
        const auto [v, omega] = p_.steering == RoverSteering::along_line ? steer_along_line(steering, q, to_go) : steer_towards(q, to_go);
        set_wheels(v, omega * p_.yaw_compensation);
      }
      mj_step(model_, data_);
    }
  }

  /// The chassis' planar pose: position and the heading of its forward axis.
  [[nodiscard]] Pose2<double> pose() const {
    const mjtNum* x = data_->xpos + 3 * chassis_;
    const mjtNum* r = data_->xmat + 9 * chassis_;
    return {x[0], x[1], std::atan2(r[3], r[0])};
  }
  /// The z component of the chassis' up axis (1 upright, 0 on its side).
  [[nodiscard]] double up_z() const { return data_->xmat[9 * chassis_ + 8]; }
  /// The map it drives on.
  [[nodiscard]] const Heightmap& map() const { return map_; }
  /// The angle between the chassis' up axis and the vertical (radians).
  [[nodiscard]] double tilt() const { return std::acos(std::clamp(up_z(), -1.0, 1.0)); }

 private:
  struct Steering {
    bool turning = true;
    bool line_set = false;        ///< the line is kept when the turn ends
    Eigen::Vector2d from, along;  ///< the line tracked: its start and direction
  };

  // (v, omega) of RoverSteering::towards_target.
  [[nodiscard]] std::pair<double, double> steer_towards(const Pose2<double>& q, const Eigen::Vector2d& to_go) const {
    const double error = angle_difference(q.theta, std::atan2(to_go.y(), to_go.x()));
    const double v = std::abs(error) > p_.turn_in_place ? 0.0 : std::min(p_.max_speed, p_.distance_gain * to_go.norm());
    return {v, p_.heading_gain * error};
  }

  // (v, omega) of RoverSteering::along_line.
  [[nodiscard]] std::pair<double, double> steer_along_line(Steering& s, const Pose2<double>& q, const Eigen::Vector2d& to_go) const {
    const double facing = angle_difference(q.theta, std::atan2(to_go.y(), to_go.x()));
    if (s.turning && std::abs(facing) <= p_.align) {
      s.turning = false;
      if (!s.line_set) s.from = q.position(), s.along = to_go.normalized();
      s.line_set = false;
    }
    if (!s.turning) {
      const Eigen::Vector2d left(-s.along.y(), s.along.x());
      const double remaining = to_go.dot(s.along), offset = (q.position() - s.from).dot(left);
      const double forward = remaining >= 0 ? 1 : -1;  // backing up after an overshoot
      const double off_course = std::abs(angle_difference(forward > 0 ? 0.0 : M_PI, facing));
      if (off_course > p_.turn_in_place && (to_go.norm() > p_.lookahead || std::abs(offset) > p_.tolerance)) {
        s.turning = true;  // strayed: face the target again and track a new line
      } else {
        // Back onto the line a lookahead further on (steering the other way when reversing).
        const double line = std::atan2(s.along.y(), s.along.x());
        const double error = angle_difference(q.theta, line - forward * std::atan2(offset, p_.lookahead));
        return {std::clamp(p_.distance_gain * remaining, -p_.max_speed, p_.max_speed), p_.heading_gain * error};
      }
    }
    return {0.0, std::copysign(std::max(p_.min_turn_rate, p_.heading_gain * std::abs(facing)), facing)};
  }

  void set_wheels(double v, double omega) {
    const double left = (v - omega * 0.2) / 0.11, right = (v + omega * 0.2) / 0.11;  // track 0.4 m, radius 0.11 m
    data_->ctrl[0] = left, data_->ctrl[2] = left, data_->ctrl[1] = right, data_->ctrl[3] = right;
  }
  void run(double seconds, double v, double omega) {
    set_wheels(v, omega);
    for (int k = 0; k < int(std::lround(seconds / p_.timestep)); ++k) mj_step(model_, data_);
  }

  const Heightmap& map_;
  RoverParameters p_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int chassis_ = 0;
};

/// Drives from where the rover stands to each state's position after the first in turn,
/// stopping at the first motion that fails (the first state is the plan's start).
/// \throws lmp::Error for an empty plan.
inline PlanRun drive_waypoints(RoverSimulator& simulator, const std::vector<Pose2<double>>& states) {
  if (states.empty()) throw Error("rover: a plan needs at least its start");
  PlanRun run;
  run.planned = states.size() - 1;
  for (std::size_t k = 1; k < states.size(); ++k) {
    const RoverOutcome o = simulator.drive_to(states[k].position());
    run.segments.push_back({o.success, int(o.failure), o.duration, o.end});
    if (!o.success) break;
  }
  return run;
}

/// Runs a plan of waypoints: settles the rover at the first state (its heading), then drives
/// to each later state's position in turn (drive_waypoints).
/// \throws lmp::Error for an empty plan or a start off the map.
inline PlanRun execute_waypoints(RoverSimulator& simulator, const std::vector<Pose2<double>>& states) {
  if (states.empty()) throw Error("rover: a plan needs at least its start");
  simulator.settle(states.front());
  return drive_waypoints(simulator, states);
}

}  // namespace lmp::sim
