#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""The library's layers only point down: a header includes headers of its own folder or of a
folder below it in LAYERS, never above (so no cycle can form). Prints every violation.
usage: check_layers.py include/"""
import pathlib
import re
import sys

# Bottom to top; "core" is the headers directly in include/lmp/.
LAYERS = ["core", "detail", "io", "space", "terrain", "nn", "nearest", "model", "cost", "planner", "sim",
          "eval", "data", "robots", "viz", "experiment", "ompl"]
AGGREGATES = {"lmp/lmp.hpp", "lmp/concepts.hpp"}  # gather everything for users, included by nothing inside


def layer(header: str) -> str:
    parts = header.split("/")
    return "core" if len(parts) == 2 else parts[1]


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    violations = []
    headers = sorted(str(p.relative_to(root)) for p in root.rglob("*.hpp"))
    for h in headers:
        if h in AGGREGATES:
            continue
        own = layer(h)
        if own not in LAYERS:
            violations.append(f"{h}: folder '{own}' is in no layer (add it to LAYERS)")
            continue
        for included in re.findall(r'^#include <(lmp/[^>]+)>', (root / h).read_text(), re.M):
            if included in AGGREGATES:
                violations.append(f"{h} includes {included}, which gathers the whole library")
            elif LAYERS.index(layer(included)) > LAYERS.index(own):
                violations.append(f"{h} ({own}) includes {included} ({layer(included)}), a layer above it")
    for v in violations:
        print(v)
    print(f"{len(headers)} headers, {len(violations)} includes that point up")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
