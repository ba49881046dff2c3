// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
