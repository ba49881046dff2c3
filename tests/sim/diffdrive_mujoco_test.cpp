// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// An independent oracle for the kinematic diffdrive simulator: MuJoCo's own collision detector
// on the same map (as an hfield) and the same robot (its parts as boxes), along the same arcs.
// Built only when MuJoCo is found.
#include <doctest/doctest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <sstream>

#include <lmp/sim/diffdrive.hpp>
#include <lmp/terrain/obstacle_maps.hpp>

namespace {

/// The robot as a free body of boxes over the map as an hfield; contact(q) asks MuJoCo whether
/// any box penetrates the terrain at pose q. No dynamics: only positions and collisions.
class MujocoContacts {
 public:
  /// Each map cell becomes `refine` x `refine` hfield vertices of its height: MuJoCo's hfield
  /// interpolates between vertices, so a coarse field would widen every obstacle by half a cell.
  MujocoContacts(const lmp::Heightmap& map, const lmp::sim::DiffDriveBody& body, int refine) {
    const auto& h = map.heights();
    const double top = std::max(double(h.maxCoeff()), 1e-3), step = map.resolution() / refine;
    const Eigen::Index rows = h.rows() * refine, cols = h.cols() * refine;
    // Vertices at the centres of the sub-cells: the field spans (vertices - 1) sub-cells.
    const double rx = 0.5 * step * double(cols - 1), ry = 0.5 * step * double(rows - 1);
    std::ostringstream xml;
    xml << "<mujoco><size nconmax='2000'/><asset><hfield name='map' nrow='" << rows << "' ncol='" << cols
        << "' size='" << rx << " " << ry << " " << top << " 0.01'/></asset><worldbody>"
        << "<geom type='hfield' hfield='map' pos='" << map.origin().x() + 0.5 * step + rx << " "
        << map.origin().y() + 0.5 * step + ry << " 0'/><body name='robot'><freejoint/>";
    for (const auto& p : body.parts) {  // each part a box 3 cm tall from its bottom
      xml << "<geom type='box' size='" << 0.5 * (p.x1 - p.x0) << " " << 0.5 * (p.y1 - p.y0) << " 0.015' pos='"
          << 0.5 * (p.x0 + p.x1) << " " << 0.5 * (p.y0 + p.y1) << " " << p.bottom + 0.015 << "'/>";
    }
    xml << "</body></worldbody></mujoco>";
    const std::string text = xml.str();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    REQUIRE(mj_makeEmptyFileVFS(vfs.get(), "diffdrive.xml", int(text.size())) == 0);
    std::copy(text.begin(), text.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), "diffdrive.xml")]));
    char error[1000] = "";
    model_ = mj_loadXML("diffdrive.xml", vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    REQUIRE_MESSAGE(model_ != nullptr, error);
    for (Eigen::Index r = 0; r < rows; ++r) {  // MuJoCo's hfield rows run along +y, as ours
      for (Eigen::Index c = 0; c < cols; ++c) model_->hfield_data[r * cols + c] = float(h(r / refine, c / refine) / top);
    }
    data_ = mj_makeData(model_);
  }
  ~MujocoContacts() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoContacts(const MujocoContacts&) = delete;
  MujocoContacts& operator=(const MujocoContacts&) = delete;

  bool contact(const lmp::Pose2<double>& q) {
    const double qpos[7] = {q.x, q.y, 0, std::cos(q.theta / 2), 0, 0, std::sin(q.theta / 2)};
    std::copy(qpos, qpos + 7, data_->qpos);
    mj_fwdPosition(model_, data_);  // kinematics, then collision detection
    for (int i = 0; i < data_->ncon; ++i) {
      if (data_->contact[i].dist < 0) return true;
    }
    return false;
  }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

}  // namespace

TEST_CASE("diffdrive: kinematic labels agree >= 97% with MuJoCo's collision detector on 240 motions") {
  // A walled 2.5 m map with boxes and cylinders (some under the arm) and a wall with a door;
  // motions from the paper's collection controller, which reverses at every contact, so that
  // many motions end at an obstacle.
  const lmp::Heightmap map = lmp::random_obstacle_map(
      {.size = 2.5, .boxes = 14, .cylinders = 14, .walls = 1, .seed = 5});
  const lmp::sim::DiffDriveSimulator sim(map);
  lmp::Rng rng(6);
  const auto segments = lmp::sim::collect_segments(sim, {.segments = 240}, rng);
  MujocoContacts mujoco(map, sim.body(), 8);  // 0.8 mm vertices (4 gave 97.0%, 8 gave 99.0% on 300)
  int agree = 0, kinematic_failures = 0, mujoco_failures = 0, both_fail = 0;
  for (const auto& s : segments) {
    const bool kinematic_success = sim.simulate(s.start, s.control, 1.0).success;
    CHECK(kinematic_success == s.success);
    bool mujoco_success = true;  // the same 100 Hz samples as the kinematic simulator
    for (int k = 1; k <= 100 && mujoco_success; ++k) {
      mujoco_success = !mujoco.contact(lmp::unicycle_arc(s.start, s.control, k / 100.0));
    }
    agree += kinematic_success == mujoco_success;
    kinematic_failures += !kinematic_success;
    mujoco_failures += !mujoco_success;
    both_fail += !kinematic_success && !mujoco_success;
  }
  MESSAGE("kinematic vs MuJoCo: " << agree << "/240 labels agree; failures " << kinematic_failures << " kinematic, "
                                  << mujoco_failures << " MuJoCo, " << both_fail << " both");
  CHECK(kinematic_failures >= 20);  // the test sees both outcomes
  CHECK(agree >= 233);              // 97%
  CHECK(both_fail >= 0.9 * kinematic_failures);
}
