// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstddef>
#include <vector>

#include <lmp/error.hpp>

namespace lmp {

/// A contiguous part of an executed path: its motions [first, last].
struct SubPath {
  std::size_t first = 0, last = 0;
  double predicted_success = 1;   ///< product of the motions' predicted success
  double predicted_duration = 0;  ///< sum of their predicted durations
  bool success = false;           ///< every motion of it succeeded
  double duration = 0;            ///< measured, when it succeeded
};

/// The sub-path analysis of Guzzi et al. 2020 (their code): every contiguous sub-path that
/// starts at the path's start or right after a motion that succeeded, with the predicted
/// success (product of p) and the actual one (all its motions succeeded). `executed_success`
/// and `executed_duration` hold the motions that ran, up to and including the first failure;
/// a sub-path reaching past that failure failed.
/// \throws lmp::Error if more motions ran than were planned, or a motion ran after a failure.
inline std::vector<SubPath> sub_paths(const std::vector<double>& predicted_success,
                                      const std::vector<double>& predicted_duration,
                                      const std::vector<bool>& executed_success,
                                      const std::vector<double>& executed_duration) {
  const std::size_t n = predicted_success.size(), ran = executed_success.size();
  if (predicted_duration.size() != n || executed_duration.size() != ran || ran > n) {
    throw Error("sub_paths: predictions and executions do not match the path");
  }
  for (std::size_t k = 0; k + 1 < ran; ++k) {
    if (!executed_success[k]) throw Error("sub_paths: a motion ran after a failed one");
  }
  std::vector<SubPath> out;
  // Motions ran only after successes, so every motion that ran starts sub-paths.
  for (std::size_t first = 0; first < ran; ++first) {
    SubPath s{first, first, 1, 0, true, 0};
    for (std::size_t last = first; last < n; ++last) {
      s.last = last;
      s.predicted_success *= predicted_success[last];
      s.predicted_duration += predicted_duration[last];
      s.success = s.success && last < ran && executed_success[last];
      if (s.success) s.duration += executed_duration[last];
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace lmp
