# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""The Python module lmp: each binding against an independent answer, and bad input as Python
exceptions with lmp's message (never a crash)."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
MODELS = os.path.join(ROOT, "models")
sys.path.insert(0, os.path.join(ROOT, "python"))


def test_heightmaps_round_trip_through_numpy():
    heights = np.arange(12, dtype=np.float32).reshape(3, 4) / 10
    m = lmp.Heightmap(heights, 0.5, origin=(1.0, -2.0))
    assert np.array_equal(m.heights, heights)
    assert m.resolution == 0.5 and m.origin == (1.0, -2.0) and m.extent == (2.0, 1.5)
    # float64, non-contiguous and integer arrays are converted, not misread
    assert np.array_equal(lmp.Heightmap(heights.astype(np.float64)[:, ::2], 1).heights, heights[:, ::2])
    assert np.array_equal(lmp.Heightmap(np.ones((2, 2), dtype=np.int32), 1).heights, np.ones((2, 2)))


@pytest.mark.parametrize("heights, message", [
    (np.array([[0.0, np.nan]]), "heights must be finite"),
    (np.zeros((0, 3)), "zero-sized map"),
])
def test_bad_heightmaps_raise_lmp_errors(heights, message):
    with pytest.raises(lmp.Error, match=message):
        lmp.Heightmap(heights, 0.1)


def test_bad_arrays_raise_before_cpp_sees_them():
    with pytest.raises(ValueError, match="expected shape"):
        lmp.Heightmap(np.zeros(5), 0.1)
    with pytest.raises(TypeError, match="real numbers"):
        lmp.Heightmap(np.array([["a", "b"]]), 0.1)
    with pytest.raises(lmp.Error, match="resolution must be finite and positive"):
        lmp.Heightmap(np.zeros((2, 2)), -1)
    assert issubclass(lmp.Error, ValueError)


def test_terrain_generation_is_that_of_the_command_line():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "t.npy")
        lmp_cli = os.environ.get("LMP_CLI")
        a = lmp.generate_terrain("rails", size=2, cells=100, max_height=0.2, seed=3)
        assert a.heights.shape == (100, 100) and 0 <= a.heights.min() and a.heights.max() <= 0.2 + 1e-6
        b = lmp.generate_terrain("rails", size=2, cells=100, max_height=0.2, seed=3)
        assert np.array_equal(a.heights, b.heights)
        if lmp_cli:
            subprocess.run([lmp_cli, "terrain", "--family", "rails", "--size", "2", "--cells", "100",
                            "--max-height", "0.2", "--seed", "3", "--out", path], check=True, capture_output=True)
            assert np.array_equal(np.load(path), a.heights)
    with pytest.raises(lmp.Error, match="unknown terrain family"):
        lmp.generate_terrain("dunes")


def test_patches_match_a_bilinear_oracle():
    # A plane z = 0.1 x + 0.2 y: bilinear interpolation is exact, so the diffdrive's raw-height
    # patch at (x, y, theta) holds 0.1 px + 0.2 py at each pixel's world position.
    res = 0.00625
    xs = (np.arange(400) + 0.5) * res
    heights = (0.1 * xs[None, :] + 0.2 * xs[:, None]).astype(np.float32)
    m = lmp.Heightmap(heights, res)
    poses = np.array([[1.2, 1.3, 0.0], [1.0, 1.4, 0.7]])
    p = lmp.patches(m, poses, "diffdrive")
    assert p.shape == (2, 80, 80) and p.dtype == np.float32
    for (x, y, theta), patch in zip(poses, p):
        # every pixel's height, minus the centre's, changes linearly: check the gradient along rows
        # (row 0 ahead) and columns (last column on the right) against the rotated plane
        ahead = np.array([np.cos(theta), np.sin(theta)])
        right = np.array([np.sin(theta), -np.cos(theta)])
        g = np.array([0.1, 0.2])
        assert np.allclose(patch[:-1, :] - patch[1:, :], g @ ahead * res, atol=1e-5)
        assert np.allclose(patch[:, 1:] - patch[:, :-1], g @ right * res, atol=1e-5)
        assert abs(patch[40, 40] - (0.1 * x + 0.2 * y)) < 0.005
    with pytest.raises(ValueError, match="poses: non-finite"):
        lmp.patches(m, np.array([[np.nan, 1, 0]]), "diffdrive")
    with pytest.raises(ValueError, match=r"poses: expected shape \(n, 3\)"):
        lmp.patches(m, np.zeros((2, 2)), "diffdrive")
    with pytest.raises(ValueError, match="setup must be"):
        lmp.patches(m, poses, "tank")


def test_predict_matches_the_command_line():
    net = lmp.Network("diffdrive", os.path.join(MODELS, "diffdrive.safetensors"))
    rng = np.random.default_rng(0)
    patches = (rng.random((5, 80, 80)) * 0.05).astype(np.float32)
    controls = np.stack([rng.choice([-0.08, 0.08], 5), rng.uniform(-0.5, 0.5, 5)], axis=1).astype(np.float32)
    y = net.predict(patches, controls)
    assert y.shape == (5, 2) and np.all((0 <= y[:, 0]) & (y[:, 0] <= 1))
    lmp_cli = os.environ.get("LMP_CLI")
    if lmp_cli:
        with tempfile.TemporaryDirectory() as tmp:
            p, u, out = (os.path.join(tmp, f) for f in ("p.npy", "u.npy", "y.npy"))
            np.save(p, patches), np.save(u, controls)
            subprocess.run([lmp_cli, "predict", "--weights", os.path.join(MODELS, "diffdrive.safetensors"), "--patches", p,
                            "--inputs", u, "--out", out], check=True, capture_output=True)
            assert np.allclose(np.load(out), y, atol=1e-6)
    with pytest.raises(ValueError, match=r"motions: expected shape \(5, 2\)"):
        net.predict(patches, controls[:4])
    with pytest.raises(ValueError, match="patches: non-finite"):
        bad = patches.copy()
        bad[1, 2, 3] = np.inf
        net.predict(bad, controls)
    with pytest.raises(ValueError, match=r"patches: expected shape \(n, 80, 80\)"):
        net.predict(np.zeros((5, 100, 100)), controls)
    with pytest.raises(lmp.Error, match="cannot open"):
        lmp.Network("diffdrive", "/nowhere.safetensors")
    with pytest.raises(lmp.Error, match="architecture 'DiffDriveNet'"):
        lmp.Network("rover", os.path.join(MODELS, "diffdrive.safetensors"))


def test_plans_are_feasible_and_run_in_the_simulator():
    door = lmp.read_heightmap(os.path.join(ROOT, "maps", "door.png"), 0.00625, height_scale=0.2)
    net = lmp.Network("diffdrive", os.path.join(MODELS, "diffdrive.safetensors"))
    plan = lmp.plan(net, door, (1.5, 4.0, -1.5708), (4.0, 2.0), iterations=10000, seed=1)
    assert plan["solved"] and plan["states"].shape[1] == 3 and len(plan["controls"]) == len(plan["p_success"])
    assert all(p > 0.98 for p in plan["p_success"])  # tau
    assert np.hypot(*(plan["states"][-1, :2] - (4, 2))) <= 0.1
    run = lmp.simulate_diffdrive(door, plan["states"][0], plan["controls"])
    assert 1 <= len(run["motions_success"]) == len(run["motions_failure"]) == run["motions_end"].shape[0]
    assert run["success"] == all(run["motions_success"]) and run["motions_failure"][0] in ("none", "contact")
    with pytest.raises(lmp.Error, match="start lies off the map"):
        lmp.simulate_diffdrive(door, (-1.0, 0.0, 0.0), plan["controls"])
    rover = lmp.Network("rover", os.path.join(MODELS, "rover.safetensors"))
    terrain = lmp.generate_terrain("bumps", size=4, cells=200, max_height=0.1, seed=3)
    r = lmp.plan(rover, terrain, (1.0, 1.0, 0.0), (2.5, 2.5), iterations=600, seed=1)
    assert r["solved"] and all(p > 0.5 for p in r["p_success"])
    with pytest.raises(lmp.Error, match="start lies outside"):
        lmp.plan(rover, terrain, (0.1, 1.0, 0.0), (2.5, 2.5), iterations=10)
    with pytest.raises(ValueError, match="start: not finite"):
        lmp.plan(rover, terrain, (np.nan, 1.0, 0.0), (2.5, 2.5), iterations=10)


def test_rover_se2_plans_poses_with_their_arrival_headings():
    net = lmp.Network("rover-se2", os.path.join(MODELS, "rover-se2.safetensors"))
    terrain = lmp.generate_terrain("bumps", size=4, cells=200, max_height=0.1, seed=3)
    start, goal = (1.0, 1.0, 0.5), (2.5, 2.5)
    r = lmp.plan(net, terrain, start, goal, iterations=300, seed=1)
    assert r["solved"] and len(r["p_success"]) >= 3, r
    s = r["states"]
    assert np.allclose(s[0], start) and np.hypot(*(s[-1, :2] - goal)) <= 0.3  # the setup's goal tolerance
    step = np.diff(s[:, :2], axis=0)
    turn = s[1:, 2] - np.arctan2(step[:, 1], step[:, 0])  # each node arrives heading along its motion
    assert np.abs(np.angle(np.exp(1j * turn))).max() < 1e-9
    # Every estimate is the network's for the patch at the motion's start pose and the target in
    # that pose's frame (the start's own heading for the first motion, not a fixed one).
    c, sn = np.cos(s[:-1, 2]), np.sin(s[:-1, 2])
    local = np.stack([c * step[:, 0] + sn * step[:, 1], -sn * step[:, 0] + c * step[:, 1]], axis=1)
    y = net.predict(lmp.patches(terrain, s[:-1], "rover-se2"), local.astype(np.float32))
    assert np.allclose(y[:, 0], r["p_success"], atol=1e-5) and np.allclose(y[:, 1], r["regression"], atol=1e-4)
    assert min(r["p_success"]) > 0.5  # tau
    assert np.isclose(r["cost"], -np.log(r["p_success"]).sum())
    # duration_weight adds that much per predicted second to each motion's -log p.
    w = lmp.plan(net, terrain, start, goal, iterations=300, seed=1, duration_weight=0.5)
    assert w["solved"]
    assert np.isclose(w["cost"], sum(-np.log(p) + 0.5 * max(t, 0) for p, t in zip(w["p_success"], w["regression"])))
    for bad in (-1.0, np.nan, 1e7):
        with pytest.raises(ValueError, match="duration_weight must be in"):
            lmp.plan(net, terrain, start, goal, iterations=10, duration_weight=bad)
    for bad in (-0.1, np.nan, 0.5):
        with pytest.raises(ValueError, match=r"min_radius must be in \[0, 0.45\] metres"):
            lmp.plan(net, terrain, start, goal, iterations=10, min_radius=bad)
    door = lmp.read_heightmap(os.path.join(ROOT, "maps", "door.png"), 0.00625, height_scale=0.2)
    diffdrive = lmp.Network("diffdrive", os.path.join(MODELS, "diffdrive.safetensors"))
    with pytest.raises(ValueError, match="duration_weight is for the rover setups"):
        lmp.plan(diffdrive, door, (1.5, 4.0, 0.0), (4.0, 2.0), iterations=10, duration_weight=1.0)
    with pytest.raises(ValueError, match="min_radius is the rover's RRT"):
        lmp.plan(diffdrive, door, (1.5, 4.0, 0.0), (4.0, 2.0), iterations=10, min_radius=0.2)


def test_rover_rrt_star_min_radius_and_nodes():
    # RRT*'s shrinking radius 10 (log n / n)^(1/2) falls below the 0.45 m range past about 4,000
    # nodes: before that every floor grows the same tree; after it a lower floor rewires less,
    # and the default is the whole range.
    net = lmp.Network("rover", os.path.join(MODELS, "rover.safetensors"))
    terrain = lmp.generate_terrain("bumps", size=5, cells=250, max_height=0.1, seed=3)
    start, goal = (1.0, 1.0, 0.5), (4.0, 4.0)
    plans = {r: lmp.plan(net, terrain, start, goal, iterations=6000, seed=1, min_radius=r) for r in (None, 0.45, 0.0)}
    assert all(p["solved"] and p["tree_size"] > 4500 for p in plans.values())
    assert np.array_equal(plans[None]["states"], plans[0.45]["states"]) and plans[None]["rewires"] == plans[0.45]["rewires"]
    assert plans[0.0]["rewires"] < plans[None]["rewires"] and plans[0.0]["estimate_calls"] < plans[None]["estimate_calls"]
    short = {r: lmp.plan(net, terrain, start, goal, iterations=300, seed=1, min_radius=r) for r in (None, 0.0)}
    assert short[0.0]["rewires"] == short[None]["rewires"] and np.array_equal(short[None]["states"], short[0.0]["states"])
    # A tree-size budget ends the run at exactly that many nodes, before the iterations run out.
    sized = lmp.plan(net, terrain, start, goal, iterations=6000, seed=1, nodes=1000)
    assert sized["tree_size"] == 1000 and sized["iterations"] < 6000, sized
    with pytest.raises(ValueError, match="nodes must be at least 1"):
        lmp.plan(net, terrain, start, goal, iterations=10, nodes=0)


@pytest.mark.skipif(not hasattr(lmp, "simulate_rover"), reason="the module was built without MuJoCo")
def test_rover_runs_in_mujoco():
    # On flat ground the rover reaches two waypoints 40 cm apart, ending within 5 cm of each;
    # into a 0.5 m wall it does not.
    flat = lmp.Heightmap(np.zeros((150, 150), dtype=np.float32), 0.02)
    run = lmp.simulate_rover(flat, [(1.0, 1.5, 0.0), (1.4, 1.5, 0.0), (1.4, 1.9, 1.57)])
    assert run["success"] and run["motions_success"] == [True, True], run
    assert np.hypot(*(run["motions_end"][:, :2] - [(1.4, 1.5), (1.4, 1.9)]).T).max() < 0.05
    assert all(0 < d < 10 for d in run["motions_duration"])
    assert np.hypot(run["start"][0] - 1.0, run["start"][1] - 1.5) < 0.01 and abs(run["start"][2]) < 0.02  # rests where put
    heights = np.zeros((150, 150), dtype=np.float32)
    heights[:, 80:] = 0.5
    wall = lmp.Heightmap(heights, 0.02)
    run = lmp.simulate_rover(wall, [(1.2, 1.5, 0.0), (1.75, 1.5, 0.0)])
    assert not run["success"] and run["motions_failure"][-1] != "none", run
    with pytest.raises(ValueError, match="states: non-finite value"):
        lmp.simulate_rover(flat, [(1.0, 1.5, 0.0), (np.nan, 1.5, 0.0)])
    with pytest.raises(lmp.Error, match=r"states\[1\] lies off the map"):
        lmp.simulate_rover(flat, [(1.0, 1.5, 0.0), (9.0, 1.5, 0.0)])
    with pytest.raises(ValueError, match="at least one waypoint"):
        lmp.simulate_rover(flat, [(1.0, 1.5, 0.0)])
    # The SE(2) rover's controller arrives heading along the line it drove.
    run = lmp.simulate_rover(flat, [(1.0, 1.5, 0.0), (1.2, 1.8, 0.98)], steering="along_line")
    assert run["success"] and abs(run["motions_end"][0, 2] - np.arctan2(0.3, 0.2)) < np.radians(10), run
    with pytest.raises(ValueError, match="steering must be"):
        lmp.simulate_rover(flat, [(1.0, 1.5, 0.0), (1.2, 1.8, 0.98)], steering="sideways")


def test_planning_releases_the_gil():
    # While C++ plans, another Python thread runs: a plan that holds the GIL would stop it.
    import threading
    import time
    door = lmp.read_heightmap(os.path.join(ROOT, "maps", "door.png"), 0.00625, height_scale=0.2)
    net = lmp.Network("diffdrive", os.path.join(MODELS, "diffdrive.safetensors"))
    t = threading.Thread(target=lmp.plan, args=(net, door, (1.5, 4.0, -1.5708), (4.0, 2.0)),
                         kwargs={"iterations": 10**9, "seconds": 1.0, "seed": 2})
    t.start()
    ticks = 0  # 10 ms naps of this thread during the 1 s plan: ~100 if it may run, ~1 if not
    while t.is_alive():
        time.sleep(0.01)
        ticks += 1
    t.join()
    assert ticks > 20


def test_datasets_and_their_patches():
    d = lmp.Dataset(os.path.join(ROOT, "data", "rover"))
    assert d.setup == "rover" and len(d) == 30000
    c = d.columns()
    assert c["pose"].shape == (30000, 3) and c["motion"].shape == (30000, 2)
    assert 0.5 < c["success"].mean() < 0.9 and c["failure_reasons"][0] == "none"
    patches, motions = d.samples([0, 1, 30000])  # 30000: record 0 mirrored
    assert patches.shape == (3, 100, 100) and np.allclose(motions[0], c["motion"][0])
    assert np.array_equal(patches[2], patches[0][:, ::-1]) and motions[2][1] == -motions[0][1]
    with pytest.raises(IndexError):
        d.samples([60000])
    # Its terrains are those its manifest describes, generated again here from the JSON.
    import json
    with open(os.path.join(ROOT, "data", "rover", "dataset.json")) as f:
        refs = json.load(f)["terrains"]
    assert d.terrain_count == len(refs) == 12
    for t in (0, 7):
        p = refs[t]["parameters"]
        expected = lmp.generate_terrain(p["family"], p["size"], p["cells"], p["max_height"], p["seed"])
        assert np.array_equal(d.terrain(t).heights, expected.heights) and d.terrain_kind(t) == p["family"]
    with pytest.raises(IndexError, match="terrain 12 of 12"):
        d.terrain(12)
    with pytest.raises(lmp.Error, match="cannot open"):
        lmp.Dataset("/nowhere")
