// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// The sub-commands that live in their own files: a make function for the options and help,
// a run function that returns the exit status.
#include "cli.hpp"

namespace lmp::cli {

Command plan_command();
int run_plan(const Command& c);

Command collect_command();
int run_collect(const Command& c);

Command train_command();
int run_train(const Command& c);

Command eval_command();
int run_eval(const Command& c);

Command weights_command();
int run_weights(const Command& c);

Command execute_command();
int run_execute(const Command& c);

Command experiment_command();
int run_experiment(const Command& c);
Command merge_command();
int run_merge(const Command& c);
Command compare_command();
int run_compare(const Command& c);

Command door_command();
int run_door(const Command& c);

Command baseline_command();
int run_baseline(const Command& c);

}  // namespace lmp::cli
