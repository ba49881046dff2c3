// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "fixtures/skip.hpp"

// doctest's main, except that a run in which a test skipped itself (and nothing failed) exits
// with CTest's skip code.
int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int failed = context.run();
  if (context.shouldExit() || failed != 0) return failed;
  return lmp::test::skipped_count() > 0 ? lmp::test::skip_return_code : 0;
}
