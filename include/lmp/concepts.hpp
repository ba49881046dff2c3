// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// Every contract of lmp in one place.
#include <lmp/cost/edge_costs.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/nearest/concepts.hpp>
#include <lmp/nn/concepts.hpp>
#include <lmp/planner/plan.hpp>  // PoseState
#include <lmp/space/concepts.hpp>
#include <lmp/space/control.hpp>
