// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstdio>
#include <cstdlib>

/// LMP_ASSERT checks internal invariants (programming errors, not bad input: that raises
/// lmp::Error). Off unless LMP_ENABLE_ASSERTIONS is defined, so hot loops pay nothing.
#ifdef LMP_ENABLE_ASSERTIONS
#define LMP_ASSERT(condition)                                                            \
  ((condition) ? static_cast<void>(0)                                                    \
               : (std::fprintf(stderr, "%s:%d: lmp assertion failed: %s\n", __FILE__,    \
                               __LINE__, #condition),                                    \
                  std::abort()))
#else
#define LMP_ASSERT(condition) static_cast<void>(0)
#endif
