// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <stdexcept>
#include <string>

namespace lmp {

/// The one exception lmp throws for bad input: a malformed file, a NaN, a shape mismatch, a
/// value out of range. The message names the input (file, parameter) and the problem.
/// The one exception lmp throws: bad input, a malformed file, a shape mismatch. Its message
/// names the problem (and the file, option or parameter it is in).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lmp
