// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// The whole public library, for users and tests (never included from inside lmp).
#include <lmp/concepts.hpp>
#include <lmp/config.hpp>
#include <lmp/cost/edge_costs.hpp>
#include <lmp/error.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/io/npy.hpp>
#include <lmp/io/png.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/nearest/kd_tree.hpp>
#include <lmp/nearest/linear.hpp>
#include <lmp/nn/adam.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/nn/concepts.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/nn/safetensors.hpp>
#include <lmp/nn/training.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/budget.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/tree.hpp>
#include <lmp/random.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/so2.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/terrain/patch.hpp>
#include <lmp/terrain/simplex_noise.hpp>
#include <lmp/terrain/terrain_families.hpp>
#include <lmp/version.hpp>
#include <lmp/viz/hillshade.hpp>
