#!/usr/bin/env bash
# The lmp command line: the jobs work, and every bad input gets a one-line message naming the
# problem, a non-zero exit, and leaves existing outputs untouched.
# usage: test_cli.sh path/to/lmp [python3] [1|2|figures|all]
# Part 1 covers terrain, picture, predict, plan, execute and the experiments; part 2 collect,
# train and eval; "figures" recomputes the README's figures of the shipped models from the
# bundled data; without a part, all three. CTest runs them side by side ("figures" not under the
# sanitizers, where its full-data runs take over 20 minutes; parts 1 and 2 run the same commands
# on small data).
set -u
lmp=$1
lmp_python=${2:-python3}
part=${3:-all}
[[ $part == 1 || $part == 2 || $part == figures || $part == all ]] ||
  { echo "test_cli.sh: the part must be 1, 2, figures or all, got '$part'" >&2; exit 2; }
in_part() { [[ $part == "$1" || $part == all ]]; }
models=$(cd "$(dirname "$0")/../../models" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
passed=0
failed=0
skipped=0

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAILED: $*"; }
skip() { skipped=$((skipped + 1)); echo "SKIPPED: $*"; }

# With LMP_CLI_TIMES=FILE, each checked command's wall milliseconds, part and name are appended
# to FILE (to balance the parts; bash >= 5 for EPOCHREALTIME).
timed() {
  local what=$1; shift
  [[ -n ${LMP_CLI_TIMES:-} ]] || { "$@" >"$dir/out" 2>"$dir/err"; return; }
  local start=${EPOCHREALTIME//[.,]/} code=0
  "$@" >"$dir/out" 2>"$dir/err" || code=$?
  echo "$(((${EPOCHREALTIME//[.,]/} - start) / 1000)) ms part $part: $what" >>"$LMP_CLI_TIMES"
  return $code
}

# expect_success DESCRIPTION COMMAND...
expect_success() {
  local what=$1; shift
  if timed "$what" "$@"; then ok; else bad "$what: exit $? ($(cat "$dir/err"))"; fi
}

# expect_error DESCRIPTION MESSAGE-FRAGMENT COMMAND...: non-zero exit, one line on stderr
# containing the fragment, no crash (exit codes above 125 mean a signal or sanitizer abort).
expect_error() {
  local what=$1 fragment=$2; shift 2
  timed "$what" "$@"
  local code=$?
  local lines
  lines=$(wc -l <"$dir/err")
  if [[ $code -eq 0 ]]; then bad "$what: exit 0, expected an error"; return; fi
  if [[ $code -gt 125 ]]; then bad "$what: crashed with exit $code: $(cat "$dir/err")"; return; fi
  if [[ $lines -ne 1 ]]; then bad "$what: expected one line on stderr, got $lines: $(cat "$dir/err")"; return; fi
  if ! grep -qF -- "$fragment" "$dir/err"; then bad "$what: message lacks '$fragment': $(cat "$dir/err")"; return; fi
  ok
}

if in_part 1; then
# --- the jobs work -------------------------------------------------------------------------
expect_success "help" "$lmp" --help
grep -q "terrain" "$dir/out" && ok || bad "help lists the terrain command"
expect_success "terrain help" "$lmp" terrain --help
grep -q -- "--max-height" "$dir/out" && ok || bad "terrain help lists --max-height"
expect_success "version" "$lmp" version
for family in bumps holes slope_rocks steps rails bars hills walls ramps pits mixed; do
  expect_success "terrain $family" "$lmp" terrain --family "$family" --seed 3 --size 4 --cells 100 \
    --out "$dir/$family.npy" --picture "$dir/$family-picture.png"
  [[ -s "$dir/$family.npy" && -s "$dir/$family-picture.png" ]] && ok || bad "terrain $family wrote its files"
done
expect_success "terrain png" "$lmp" terrain --family steps --size 4 --cells 100 --max-height 0.3 --out "$dir/steps.png"
expect_success "picture of a png" "$lmp" picture --map "$dir/steps.png" --resolution 0.04 --height-scale 0.3 --out "$dir/p1.png"
expect_success "picture of an npy" "$lmp" picture --map "$dir/bumps.npy" --resolution=0.04 --out "$dir/p2.png"
# Same seed, same terrain; another seed, another terrain (fresh files of commands that succeeded).
expect_success "terrain again" "$lmp" terrain --family bars --seed 3 --size 4 --cells 100 --out "$dir/again.npy"
cmp -s "$dir/bars.npy" "$dir/again.npy" && ok || bad "the same seed gives the same file"
expect_success "terrain, another seed" "$lmp" terrain --family bars --seed 4 --size 4 --cells 100 --out "$dir/other.npy"
[[ -s "$dir/other.npy" ]] && ! cmp -s "$dir/bars.npy" "$dir/other.npy" && ok || bad "another seed gives another file"

# --- bad arguments ---------------------------------------------------------------------------
"$lmp" >"$dir/out" 2>"$dir/err"
[[ $? -eq 2 ]] && grep -q "usage: lmp <command>" "$dir/err" && ok || bad "no command prints the usage and exits 2"
expect_error "unknown command" "unknown command 'plot'" "$lmp" plot
expect_error "unknown family" "unknown terrain family 'dunes'" "$lmp" terrain --family dunes --out "$dir/x.npy"
expect_error "unknown option" "unknown option '--colour'" "$lmp" terrain --colour red --out "$dir/x.npy"
expect_error "missing value" "needs a value" "$lmp" terrain --out
expect_error "nothing to write" "nothing to write" "$lmp" terrain
expect_error "zero size" "--size' must be positive" "$lmp" terrain --size 0 --out "$dir/x.npy"
expect_error "negative height" "--max-height' must be positive" "$lmp" terrain --max-height -1 --out "$dir/x.npy"
expect_error "NaN size" "finite number" "$lmp" terrain --size nan --out "$dir/x.npy"
expect_error "infinite size" "finite number" "$lmp" terrain --size inf --out "$dir/x.npy"
expect_error "text cells" "needs an integer" "$lmp" terrain --cells many --out "$dir/x.npy"
expect_error "zero cells" "--cells must be in" "$lmp" terrain --cells 0 --out "$dir/x.npy"
expect_error "negative seed" "non-negative integer" "$lmp" terrain --seed -1 --out "$dir/x.npy"
expect_error "bad output format" "unsupported heightmap format '.tif'" "$lmp" terrain --out "$dir/x.tif"
expect_error "output folder missing" "cannot write" "$lmp" terrain --size 1 --cells 10 --out "$dir/none/x.npy"
expect_error "missing required" "missing required option '--resolution'" "$lmp" picture --map "$dir/bumps.npy" --out "$dir/p.png"
expect_error "zero resolution" "--resolution' must be positive" "$lmp" picture --map "$dir/bumps.npy" --resolution 0 --out "$dir/p.png"

# --- bad files: the message names the file; the existing picture is not replaced ----------------
cp "$dir/p2.png" "$dir/keep.png"
picture_of() { "$lmp" picture --map "$1" --resolution 0.04 --out "$dir/keep.png"; }
head -c 100 "$dir/bumps.npy" >"$dir/truncated.npy"
expect_error "truncated npy" "truncated.npy: truncated" picture_of "$dir/truncated.npy"
head -c 300 "$dir/steps.png" >"$dir/truncated.png"
expect_error "truncated png" "truncated.png: corrupt PNG" picture_of "$dir/truncated.png"
: >"$dir/empty.npy"
expect_error "empty npy" "empty.npy: not an .npy file" picture_of "$dir/empty.npy"
: >"$dir/empty.png"
expect_error "empty png" "empty.png: not a PNG file" picture_of "$dir/empty.png"
printf 'hello world, not a heightmap' >"$dir/text.npy"
expect_error "corrupt npy" "not an .npy file" picture_of "$dir/text.npy"
expect_error "missing file" "nowhere.npy: cannot open" picture_of "$dir/nowhere.npy"
mkdir "$dir/folder.npy"
expect_error "directory" "folder.npy: is a directory" picture_of "$dir/folder.npy"
# An npy with a NaN height and one with the wrong dtype, written byte by byte.
npy_header() {  # $1 = dict; a header of 118 bytes, so that the data start at byte 128
  printf '\x93NUMPY\x01\x00\x76\x00%-117s\n' "$1"
}
{ npy_header "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), }"; printf '\x00\x00\x00\x00\x00\x00\xc0\x7f'; } >"$dir/nan.npy"
expect_error "NaN height" "row 0, column 1" picture_of "$dir/nan.npy"
{ npy_header "{'descr': '<i4', 'fortran_order': False, 'shape': (1, 2), }"; printf '\x00\x00\x00\x00\x01\x00\x00\x00'; } >"$dir/int.npy"
expect_error "int32 dtype" "unsupported dtype '<i4'" picture_of "$dir/int.npy"
{ npy_header "{'descr': '<f4', 'fortran_order': False, 'shape': (0, 2), }"; } >"$dir/zero.npy"
expect_error "zero-sized map" "zero-sized" picture_of "$dir/zero.npy"
# --- lmp plan ------------------------------------------------------------------------------
expect_success "weights rover" "$lmp" weights --setup rover --seed 1 --out "$dir/rover.safetensors"
expect_success "weights diffdrive" "$lmp" weights --setup diffdrive --seed 1 --out "$dir/dd.safetensors"
# lmp predict --precision bf16: Bf16Net's arithmetic on any CPU, near float's and not equal to it.
"$lmp_python" - "$dir" <<'PY' && ok || bad "predict: patches and targets written"
import sys, numpy as np
rng = np.random.default_rng(4)
np.save(sys.argv[1] + "/pp.npy", (rng.standard_normal((30, 100, 100)) * 0.05).astype(np.float32))
np.save(sys.argv[1] + "/pu.npy", rng.uniform(-0.4, 0.4, (30, 2)).astype(np.float32))
PY
predict_rover() { "$lmp" predict --weights "$models/rover-se2.safetensors" --patches "$dir/pp.npy" --inputs "$dir/pu.npy" "$@"; }
expect_success "predict fp32" predict_rover --out "$dir/p32.npy"
expect_success "predict bf16" predict_rover --precision bf16 --out "$dir/p16.npy"
"$lmp_python" - "$dir/p32.npy" "$dir/p16.npy" <<'PY' && ok || bad "predict --precision bf16: success within the 0.01 rule of float, not all equal"
import sys, numpy as np
a, b = np.load(sys.argv[1]), np.load(sys.argv[2])
assert a.shape == b.shape == (30, 2)
d = np.abs(a[:, 0] - b[:, 0])
assert d.max() <= 0.01 and (d > 0).any(), d.max()
PY
# A bad --precision is named before any file is read (here the weights are missing too), and writes nothing.
expect_error "predict: unknown precision" "--precision must be fp32 or bf16, got 'fp16'" "$lmp" predict \
  --weights "$dir/none.safetensors" --patches "$dir/pp.npy" --inputs "$dir/pu.npy" --precision fp16 --out "$dir/p8.npy"
[[ ! -e "$dir/p8.npy" ]] && ok || bad "predict: a refused --precision wrote its output"
expect_success "terrain map.png" "$lmp" terrain --family steps --seed 2 --size 4 --cells 200 --max-height 0.3 --out "$dir/map.png"
# Plans the tests rely on are budgeted by iterations (600 solve this problem for seeds 0 and 5)
# and must be solved: exit 3 (no path) fails.
plan_rover() {  # extra options override nothing: bad ones come last and win
  "$lmp" plan --setup rover --map "$dir/map.png" --resolution 0.02 --height-scale 0.3 --weights "$dir/rover.safetensors" \
    --start 0.8,0.8,0 --goal 2,2 --time 1000 --iterations 600 --out "$dir/plan.json" "$@"
}
expect_success "plan rover" plan_rover --picture "$dir/plan.png"
[[ -s "$dir/plan.png" ]] && ok || bad "plan rover wrote its picture"
"$lmp_python" - "$dir/plan.json" <<'PY' && ok || bad "plan.json holds the documented fields and a solved path"
import json, math, sys
plan = json.load(open(sys.argv[1]))
for key in ("solved", "states", "edges", "success_probability", "cost", "stats", "start", "goal", "tau"):
    assert key in plan, key
assert plan["setup"] == "rover" and plan["planner"] == "rrtstar"
assert plan["stats"]["iterations"] == 600
assert plan["solved"]
p = math.prod(e["p_success"] for e in plan["edges"])
assert abs(p - plan["success_probability"]) < 1e-9 * max(p, 1e-300)
assert abs(plan["cost"] + math.log(p)) < 1e-9 * plan["cost"]  # the survival risk
assert len(plan["states"]) == len(plan["edges"]) + 1 and all(len(s) == 3 for s in plan["states"])
assert math.dist(plan["states"][-1][:2], plan["goal"]["position"]) <= plan["goal"]["tolerance"] == 0.3
PY
rm -f "$dir/first.json" "$dir/second.json"
expect_success "plan rover, seed 5" plan_rover --seed 5 --out "$dir/first.json"
expect_success "plan rover, seed 5 again" plan_rover --seed 5 --out "$dir/second.json"
"$lmp_python" -c 'import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:]); assert a["solved"]; [d["stats"].pop(k) for d in (a,b) for k in ("seconds","first_solution_seconds","cost_trace")]; sys.exit(a!=b)' \
  "$dir/first.json" "$dir/second.json" && ok || bad "the same seed and iteration budget give the same plan"
# --duration-weight W: each edge costs -log p + W d (d the predicted duration); 0 is the default.
expect_success "plan rover, duration weight 0" plan_rover --seed 5 --duration-weight 0 --out "$dir/dw0.json"
expect_success "plan rover, duration weight 2" plan_rover --seed 5 --duration-weight 2 --out "$dir/dw2.json"
"$lmp_python" - "$dir/first.json" "$dir/dw0.json" "$dir/dw2.json" <<'PY' && ok || bad "--duration-weight: 0 plans as without it; 2 adds 2 per predicted second to every edge's cost"
import json, math, sys
plain, zero, two = (json.load(open(f)) for f in sys.argv[1:])
for d in (plain, zero, two):
    for k in ("seconds", "first_solution_seconds", "cost_trace"):
        d["stats"].pop(k)
assert plain == zero and "duration_weight" not in plain
assert two["duration_weight"] == 2 and two["solved"]
for e in two["edges"]:
    expected = -math.log(e["p_success"]) + 2 * max(e["duration"], 0)
    assert abs(e["cost"] - expected) < 1e-9 * expected, (e, expected)
assert abs(two["cost"] - sum(e["cost"] for e in two["edges"])) < 1e-9 * two["cost"]
PY
# --min-radius M: RRT* rewires within at least M (default: the whole range), recorded in the plan.
# RRT*'s own radius, 10 (log n / n)^(1/2), falls below the range at about 4,000 nodes.
expect_success "plan rover, min radius 0.45 (the range)" plan_rover --seed 5 --min-radius 0.45 --out "$dir/r45.json"
expect_success "plan rover, min radius 0 (RRT*'s shrinking radius), 6000 iterations" plan_rover --seed 5 --min-radius 0 \
  --iterations 6000 --out "$dir/r0-6k.json"
expect_success "plan rover, 6000 iterations" plan_rover --seed 5 --iterations 6000 --out "$dir/r45-6k.json"
"$lmp_python" - "$dir/first.json" "$dir/r45.json" "$dir/r0-6k.json" "$dir/r45-6k.json" <<'PY' && ok || bad "--min-radius: the range is the default; 0 rewires within fewer neighbours past 4,000 nodes, to another tree"
import json, sys
plain, whole, zero6, whole6 = (json.load(open(f)) for f in sys.argv[1:])
for d in (plain, whole, zero6, whole6):
    for k in ("seconds", "first_solution_seconds", "cost_trace"):
        d["stats"].pop(k)
assert plain["min_radius"] == 0.45 and plain == whole
assert zero6["min_radius"] == 0 and whole6["min_radius"] == 0.45 and whole6["stats"]["tree_size"] > 4500
assert zero6["stats"]["estimate_calls"] < whole6["stats"]["estimate_calls"]
PY
expect_error "plan: negative min radius" "--min-radius must be in [0, 0.45] metres (0 up to the range), got -1" plan_rover --min-radius -1
expect_error "plan: a min radius beyond the range" "--min-radius must be in [0, 0.3] metres (0 up to the range), got 0.4" \
  plan_rover --range 0.3 --min-radius 0.4
expect_success "plan rover with RRT" plan_rover --planner rrt --out "$dir/rrt.json"
"$lmp_python" -c 'import json,sys; p=json.load(open(sys.argv[1])); assert p["planner"] == "rrt" and "min_radius" not in p' "$dir/rrt.json" && ok ||
  bad "an RRT plan records no rewiring radius"
expect_error "plan: NaN min radius" "option '--min-radius' needs a finite number, got 'nan'" plan_rover --min-radius nan
expect_error "plan: min radius for RRT" "--min-radius is RRT*'s rewiring radius: RRT does not rewire" plan_rover --planner rrt --min-radius 0.3
expect_error "plan: negative duration weight" "--duration-weight must be in [0, 1000000], got -1" plan_rover --duration-weight -1
expect_error "plan: NaN duration weight" "needs a finite number" plan_rover --duration-weight nan
expect_success "terrain flat.npy" "$lmp" terrain --family bumps --size 1 --cells 160 --max-height 0.02 --out "$dir/flat.npy"
expect_success "plan diffdrive" "$lmp" plan --setup diffdrive --map "$dir/flat.npy" --resolution 0.00625 --weights "$dir/dd.safetensors" \
  --start 0.3,0.3,0 --goal 0.6,0.4 --tau 0.01 --iterations 3000 --out "$dir/dd.json"
"$lmp_python" -c 'import json,sys; p=json.load(open(sys.argv[1])); assert p["solved"] and len(p["edges"]) > 0 and all("v" in e and "omega" in e for e in p["edges"])' \
  "$dir/dd.json" && ok || bad "a diffdrive plan is solved and records its controls"
expect_error "plan: duration weight for the diffdrive" "--duration-weight is for the rover's planners" "$lmp" plan --setup diffdrive \
  --map "$dir/flat.npy" --resolution 0.00625 --weights "$dir/dd.safetensors" --start 0.3,0.3,0 --goal 0.6,0.4 --iterations 10 \
  --duration-weight 1 --out "$dir/dd-dw.json"
expect_error "plan: min radius for the diffdrive" "--min-radius is the rover's RRT* rewiring radius: the differential drive plans with SST" \
  "$lmp" plan --setup diffdrive --map "$dir/flat.npy" --resolution 0.00625 --weights "$dir/dd.safetensors" --start 0.3,0.3,0 \
  --goal 0.6,0.4 --iterations 10 --min-radius 1 --out "$dir/dd-r.json"
cp "$dir/plan.json" "$dir/keep.json"
expect_error "plan: unknown setup" "--setup must be rover, rover-se2 or diffdrive" plan_rover --setup tank
expect_error "plan: tau 0" "--tau must lie in (0, 1)" plan_rover --tau 0
expect_error "plan: tau 1" "--tau must lie in (0, 1)" plan_rover --tau 1
expect_error "plan: tau NaN" "needs a finite number" plan_rover --tau nan
expect_error "plan: zero time" "--time' must be positive" plan_rover --time 0
expect_error "plan: unknown clock" "--clock must be wall or cpu, got 'moon'" plan_rover --clock moon
# The CPU-time budget, not the iteration cap, must stop this search; whether 0.3 CPU-s finds a
# path depends on the build's speed (sanitizers), so "no path" (exit 3) is a valid outcome here.
plan_rover --clock cpu --time 0.3 --iterations 100000000 --out "$dir/cpu.json" >"$dir/out" 2>"$dir/err"
code=$?
if [[ $code -eq 0 || $code -eq 3 ]]; then ok; else bad "plan rover on a CPU-time budget: exit $code ($(cat "$dir/err"))"; fi
"$lmp_python" - "$dir/cpu.json" "$dir/out" <<'PY' && ok || bad "the CPU-time budget stopped the search and the plan file records it"
import json, re, sys
plan = json.load(open(sys.argv[1]))
assert plan["planning_clock"] == "cpu" and plan["planning_seconds"] == 0.3, plan
assert plan["planning_iterations"] == 100000000, plan
iterations = int(re.match(r"(\d+) iterations in", open(sys.argv[2]).read()).group(1))
assert 0 < iterations < 100000000, iterations
PY
expect_error "plan: a CPU clock without --time" "--clock cpu needs --time" "$lmp" plan --setup rover --map "$dir/map.png" \
  --resolution 0.02 --weights "$dir/rover.safetensors" --start 0.8,0.8,0 --goal 2,2 --iterations 10 --clock cpu --out "$dir/cpu2.json"
expect_error "plan: negative time" "--time' must be positive" plan_rover --time -1
expect_error "plan: zero iterations" "--iterations must be in [1, " plan_rover --iterations 0
expect_error "plan: zero nodes" "--nodes must be in [1, " plan_rover --nodes 0
expect_error "plan: a CPU clock with counts alone" "--clock cpu needs --time" "$lmp" plan --setup rover --map "$dir/map.png" \
  --resolution 0.02 --weights "$dir/rover.safetensors" --start 0.8,0.8,0 --goal 2,2 --nodes 10 --iterations 10 --clock cpu \
  --out "$dir/cpu3.json"
expect_error "plan: --nodes alone" "--nodes needs --iterations or --time as well" "$lmp" plan --setup rover --map "$dir/map.png" \
  --resolution 0.02 --weights "$dir/rover.safetensors" --start 0.8,0.8,0 --goal 2,2 --nodes 10 --out "$dir/nodes0.json"
# A tree-size budget first: exactly that many nodes, no time limit, and recorded in the plan file.
expect_success "plan rover, 700 nodes" "$lmp" plan --setup rover --map "$dir/map.png" --resolution 0.02 \
  --weights "$dir/rover.safetensors" --start 0.8,0.8,0 --goal 2,2 --nodes 700 --iterations 100000 --seed 5 --out "$dir/nodes.json"
"$lmp_python" - "$dir/nodes.json" <<'PY' && ok || bad "--nodes ends the plan at that many nodes and the plan file records it"
import json, sys
plan = json.load(open(sys.argv[1]))
assert plan["stats"]["tree_size"] == 700 and 700 < plan["stats"]["iterations"] < 100000, plan["stats"]
assert plan["planning_nodes"] == 700 and plan["planning_seconds"] is None and plan["planning_iterations"] == 100000, plan
PY
expect_error "plan: zero resolution" "--resolution' must be positive" plan_rover --resolution 0
expect_error "plan: start outside" "the start (9.000000, 0.500000) lies outside the map" plan_rover --start 9,0.5,0
expect_error "plan: goal outside" "the goal" plan_rover --goal -1,2
expect_error "plan: goal with a heading" "--goal takes x,y for the rover" plan_rover --goal 2,2,1
expect_error "plan: malformed start" "--start needs finite numbers" plan_rover --start 1,a,0
expect_error "plan: short start" "--start needs 3 comma-separated numbers" plan_rover --start 1,1
expect_error "plan: infinite goal" "--goal needs finite numbers" plan_rover --goal inf,1
expect_error "plan: sst for the rover" "use rrt or rrtstar" plan_rover --planner sst
expect_error "plan: wrong network" "DiffDriveNet" plan_rover --weights "$dir/dd.safetensors"
expect_error "plan: missing weights" "nowhere.safetensors: cannot open" plan_rover --weights "$dir/nowhere.safetensors"
head -c 200 "$dir/rover.safetensors" >"$dir/truncated.safetensors"
expect_error "plan: truncated weights" "truncated.safetensors" plan_rover --weights "$dir/truncated.safetensors"
expect_error "plan: truncated map" "truncated.png: corrupt PNG" plan_rover --map "$dir/truncated.png"
expect_error "weights: unknown setup" "--setup must be rover, rover-se2 or diffdrive" "$lmp" weights --setup tank --out "$dir/w.safetensors"
cmp -s "$dir/plan.json" "$dir/keep.json" && ok || bad "a failed plan left the existing plan untouched"
expect_error "plan: start in the rover's margin" "of the map's edge" plan_rover --start 0.3,2,0
# --- lmp execute and lmp experiment paths -------------------------------------------------
# The SE(2) rover: every state carries the heading of travel from the state before, and the
# simulated rover arrives with about that heading.
expect_success "plan rover-se2" plan_rover --setup rover-se2 --weights "$models/rover.safetensors" --out "$dir/se2.json"
expect_success "execute rover-se2" "$lmp" execute --plan "$dir/se2.json" --map "$dir/map.png" --resolution 0.02 \
  --height-scale 0.3 --position-noise 0 --heading-noise 0 --out "$dir/se2-run.json"
"$lmp_python" - "$dir/se2.json" "$dir/se2-run.json" <<'PY' && ok || bad "rover-se2: headings of travel, and the rover arrives with them"
import json, math, sys
plan, run = (json.load(open(f)) for f in sys.argv[1:])
assert plan["setup"] == "rover-se2" and plan["solved"]
s = plan["states"]
for a, b in zip(s, s[1:]):
    assert abs(math.remainder(b[2] - math.atan2(b[1] - a[1], b[0] - a[0]), 2 * math.pi)) < 1e-9
segments = run["runs"][0]["segments"]
ok = [abs(math.remainder(g["end"][2] - p[2], 2 * math.pi)) for g, p in zip(segments, s[1:]) if g["success"]]
assert ok and sorted(ok)[len(ok) // 2] < math.radians(15), ok  # the median arrival heading error
PY
expect_success "execute diffdrive, 3 runs" "$lmp" execute --plan "$dir/dd.json" --map "$dir/flat.npy" --resolution 0.00625 \
  --runs 3 --seed 2 --out "$dir/run.json"
"$lmp_python" - "$dir/run.json" "$dir/dd.json" <<'PY' && ok || bad "run.json holds 3 runs with a segment per motion that ran"
import json, sys
run, plan = (json.load(open(f)) for f in sys.argv[1:])
assert run["setup"] == "diffdrive" and len(run["runs"]) == 3
for r in run["runs"]:
    assert 1 <= len(r["segments"]) <= len(plan["edges"])
    assert r["success"] == (len(r["segments"]) == len(plan["edges"]) and r["segments"][-1]["success"])
    assert all(len(s["end"]) == 3 for s in r["segments"])
assert abs(run["success_rate"] - sum(r["success"] for r in run["runs"]) / 3) < 1e-12
assert run["execution"] == "closed-loop"
PY
# From the plan's exact start, tracking and open-loop replay both drive the plan's own arcs
# (on a map without obstacles).
"$lmp_python" -c 'import numpy, sys; numpy.save(sys.argv[1], numpy.zeros((160, 160), numpy.float32))' "$dir/empty.npy"
for execution in closed-loop open-loop; do
  expect_success "execute diffdrive $execution, no noise" "$lmp" execute --plan "$dir/dd.json" --map "$dir/empty.npy" \
    --resolution 0.00625 --position-noise 0 --heading-noise 0 --execution $execution --out "$dir/run-$execution.json"
done
"$lmp_python" - "$dir/run-closed-loop.json" "$dir/run-open-loop.json" "$dir/dd.json" <<'PY' && ok || bad "execute: without noise both executions end where the plan does"
import json, sys
closed, opened, plan = (json.load(open(f)) for f in sys.argv[1:])
assert opened["execution"] == "open-loop"
for run in (closed, opened):
    r = run["runs"][0]
    assert r["success"]  # a flat map
    end, goal = r["segments"][-1]["end"], plan["states"][-1]
    assert abs(end[0] - goal[0]) < 1e-6 and abs(end[1] - goal[1]) < 1e-6, (end, goal)
PY
execute_dd() { "$lmp" execute --plan "$dir/dd.json" --map "$dir/flat.npy" --resolution 0.00625 --out "$dir/run.json" "$@"; }
cp "$dir/run.json" "$dir/keep-run.json"
"$lmp_python" -c 'import json,sys; p=json.load(open(sys.argv[1])); p["solved"]=False; json.dump(p,open(sys.argv[2],"w"))' \
  "$dir/dd.json" "$dir/unsolved.json"
expect_error "execute: a plan without a path" "holds no path to run" execute_dd --plan "$dir/unsolved.json"
"$lmp_python" -c 'import json,sys; p=json.load(open(sys.argv[1])); p["setup"]="hopper"; json.dump(p,open(sys.argv[2],"w"))' \
  "$dir/dd.json" "$dir/hopper.json"
expect_error "execute: another robot's plan" "is a plan of the hopper robot" execute_dd --plan "$dir/hopper.json"
"$lmp_python" -c 'import json,sys; p=json.load(open(sys.argv[1])); del p["control_fields"]; json.dump(p,open(sys.argv[2],"w"))' \
  "$dir/dd.json" "$dir/no-controls.json"
expect_error "execute: a diffdrive plan without controls" "needs its controls v, omega" execute_dd --plan "$dir/no-controls.json"
expect_success "terrain small.npy" "$lmp" terrain --family bumps --size 0.2 --cells 32 --max-height 0.02 --out "$dir/small.npy"
expect_error "execute: a plan off the map" "was it made on another map" execute_dd --map "$dir/small.npy"
expect_error "execute: zero runs" "--runs must be in [1, " execute_dd --runs 0
expect_error "execute: unknown execution" "--execution must be closed-loop or open-loop, got 'psychic'" execute_dd --execution psychic
expect_error "execute: negative noise" "--position-noise and --heading-noise must be" execute_dd --position-noise -1
expect_error "execute: missing plan" "nowhere.json: cannot open" execute_dd --plan "$dir/nowhere.json"
cmp -s "$dir/run.json" "$dir/keep-run.json" && ok || bad "a failed execute left the existing runs untouched"
experiment_options=(experiment paths --setup rover --map "$dir/map.png" --resolution 0.02 --height-scale 0.3
  --weights "$models/rover.safetensors" --pairs 2 --min-distance 1 --time 1000 --iterations 1000 --threads 2 --out "$dir/exp")
experiment() { "$lmp" "${experiment_options[@]}" "$@"; }
rm -rf "$dir/exp"
expect_success "experiment paths, 2 pairs" experiment
"$lmp_python" - "$dir/exp/experiment.json" <<'PY' && ok || bad "experiment.json holds Table I and the sub-path analysis"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["pairs"] == 2 and len(r["start_goal_pairs"]) == 2 and "geometric" not in r
cnn = r["cnn"]
assert len(cnn["paths"]) == 2 and r["planning_iterations"] == 1000
assert cnn["solved"] == 2  # 1000 iterations solve both pairs
table = cnn["table_1"]
assert table["paths"]["count"] == cnn["solved"]
assert table["sub_paths"]["count"] >= table["paths"]["count"]
assert len(cnn["sub_path_calibration"]) == 20
assert sum(b["count"] for b in cnn["sub_path_calibration"]) == table["sub_paths"]["count"]
assert table["motions"]["count"] == sum(len(p["run"]["segments"]) for p in cnn["paths"] if p["solved"])
PY
[[ -s "$dir/exp/subpath-calibration.png" && -s "$dir/exp/paths.png" ]] && ok || bad "experiment wrote its pictures"
# Resumable and sharded: a run killed with SIGKILL after its first finished pair, run again, and
# two shards merged from their own directories give the bytes of one uninterrupted run. These
# runs check what is kept, not what is planned: 300 iterations (under the sanitizers 152 s
# against 382 s with 1,000).
four_pairs=(--pairs 4 --threads 1 --iterations 300)
experiment4() { experiment "${four_pairs[@]}" "$@"; }
expect_success "experiment paths, 4 pairs" experiment4 --out "$dir/e4"
# The paper's rule for pairs: the report over those whose ends the rover settles on within
# 20 degrees of level, the tilts listed per pair (a unit test checks them on planes).
"$lmp_python" - "$dir/e4" <<'PY' && ok || bad "experiment: the report over the pairs on spawnable ground"
import json, os, sys
root = sys.argv[1]
r = json.load(open(f"{root}/experiment.json"))
ground, pairs = r["on_spawnable_ground"], r["start_goal_pairs"]
assert ground["max_tilt_degrees"] == 20
kept = [i for i, p in enumerate(pairs) if max(p["start_tilt_degrees"], p["goal_tilt_degrees"]) <= 20]
assert all(0 <= p["start_tilt_degrees"] < 90 and 0 <= p["goal_tilt_degrees"] < 90 for p in pairs)
assert ground["pairs"] == kept and kept, (ground["pairs"], pairs)
assert ground["cnn"]["paths"] == [r["cnn"]["paths"][i] for i in kept]
assert ground["cnn"]["solved"] == sum(r["cnn"]["paths"][i]["solved"] for i in kept)
assert os.path.getsize(f"{root}/spawnable-paths.png") > 0
PY
# A stricter rule over the same pairs, a report's choice (merge writes the report again; the
# pairs stay): 13 degrees leaves out one pair for its start alone and one for its goal alone
# (their tilts: 14.4 and 11.9, 0.3 and 18.2).
cp -r "$dir/e4" "$dir/e4t"
expect_success "merge --spawn-tilt 13" "$lmp" experiment merge --out "$dir/e4t" --spawn-tilt 13
"$lmp_python" - "$dir/e4" "$dir/e4t" <<'PY' && ok || bad "merge --spawn-tilt: the pairs within 13 degrees"
import json, sys
loose, strict = (json.load(open(f"{d}/experiment.json")) for d in sys.argv[1:])
ground, pairs = strict["on_spawnable_ground"], strict["start_goal_pairs"]
assert any(p["start_tilt_degrees"] > 13 >= p["goal_tilt_degrees"] for p in pairs), pairs
assert any(p["goal_tilt_degrees"] > 13 >= p["start_tilt_degrees"] for p in pairs), pairs
kept = [i for i, p in enumerate(pairs) if max(p["start_tilt_degrees"], p["goal_tilt_degrees"]) <= 13]
assert ground["max_tilt_degrees"] == 13 and ground["pairs"] == kept and kept, (ground["pairs"], pairs)
assert set(kept) < set(loose["on_spawnable_ground"]["pairs"])
assert ground["cnn"]["paths"] == [strict["cnn"]["paths"][i] for i in kept]
PY
cmp -s "$dir/e4/pairs/pair-000000.json" "$dir/e4t/pairs/pair-000000.json" && ok || bad "merge --spawn-tilt left the pairs as they were"
for tilt in 0 91 nan; do
  expect_error "merge --spawn-tilt $tilt" "--spawn-tilt" "$lmp" experiment merge --out "$dir/e4t" --spawn-tilt "$tilt"
done
expect_error "experiment: --spawn-tilt out of range" "--spawn-tilt must be in (0, 90] degrees, got 95" experiment4 --spawn-tilt 95 --out "$dir/e4x"
"$lmp" "${experiment_options[@]}" "${four_pairs[@]}" --out "$dir/e4k" >/dev/null 2>&1 &
victim=$!
for _ in $(seq 3000); do [[ -e "$dir/e4k/pairs/pair-000000.json" ]] && break; sleep 0.1; done  # <= 5 min (sanitizers, the other part beside)
kill -9 "$victim" 2>/dev/null; wait "$victim" 2>/dev/null
finished=$(find "$dir/e4k/pairs" -name 'pair-*.json' | wc -l)
[[ $finished -ge 1 && $finished -lt 4 && ! -e "$dir/e4k/experiment.json" ]] && ok ||
  bad "experiment: the killed run left 1 to 3 finished pairs and no report (found $finished)"
expect_success "experiment: the killed run resumes" experiment4 --out "$dir/e4k"
grep -q "resuming: $finished pairs" "$dir/out" && ok || bad "experiment: the resumed run says what it kept ($(cat "$dir/out"))"
cmp -s "$dir/e4/experiment.json" "$dir/e4k/experiment.json" && ok || bad "experiment: a resumed run reports what an uninterrupted one does"
# Grown: a 2-pair experiment run again with 4 pairs keeps its 2 and reports as a 4-pair run.
expect_success "experiment: 2 pairs, to grow" experiment4 --pairs 2 --out "$dir/e4g"
expect_success "experiment: grown to 4 pairs" experiment4 --out "$dir/e4g"
grep -q "resuming: 2 pairs" "$dir/out" && cmp -s "$dir/e4/experiment.json" "$dir/e4g/experiment.json" && ok ||
  bad "experiment: grown from 2 to 4 pairs, the report of a 4-pair run ($(cat "$dir/out"))"
expect_error "experiment: fewer pairs than it holds" "holds an experiment of 4 pairs, more than the 3 asked for" \
  experiment4 --pairs 3 --out "$dir/e4g"
expect_success "experiment: shard 0/2" experiment4 --shard 0/2 --out "$dir/e4s0"
grep -q "2 of 4 pairs finished" "$dir/out" && [[ ! -e "$dir/e4s0/experiment.json" ]] && ok || bad "experiment: a shard alone writes no report ($(cat "$dir/out"))"
# While an experiment runs, --partial reports on its finished pairs: the counts are those of the
# pair files, and the full report is still not written.
expect_success "merge --partial: one shard's pairs" "$lmp" experiment merge --out "$dir/e4s0" --partial
"$lmp_python" - "$dir/e4s0" <<'PY' && ok || bad "merge --partial: the report of the finished pairs ($(cat "$dir/out"))"
import glob, json, os, sys
root = sys.argv[1]
r = json.load(open(f"{root}/partial/experiment.json"))
pairs = [json.load(open(f)) for f in sorted(glob.glob(f"{root}/pairs/pair-*.json"))]
cnn = [p["trials"]["cnn"] for p in pairs]
assert r["finished_pairs"] == [0, 2] and len(r["start_goal_pairs"]) == 2, r["finished_pairs"]
assert r["cnn"]["solved"] == sum(t["solved"] for t in cnn), (r["cnn"]["solved"], cnn)
first_failed = sum(t["solved"] and not t["run"]["segments"][0]["success"] for t in cnn)
assert r["cnn"]["motions_by_place"]["first"]["failures"] == first_failed
succeeded = sum(t["solved"] and t["run"]["success"] for t in cnn)
assert abs(r["cnn"]["executed_success_rate"] - succeeded / max(1, r["cnn"]["solved"])) < 1e-12
assert os.path.getsize(f"{root}/partial/paths.png") > 0 and not os.path.exists(f"{root}/experiment.json")
PY
expect_success "experiment: shard 1/2" experiment4 --shard 1/2 --out "$dir/e4s1"
expect_error "merge: a shard alone" "2 of 4 pairs are missing (the first: pair 1)" "$lmp" experiment merge --out "$dir/e4s0"
expect_success "merge: two shards" "$lmp" experiment merge --out "$dir/e4s0" --from "$dir/e4s1"
cmp -s "$dir/e4/experiment.json" "$dir/e4s0/experiment.json" && ok || bad "experiment: merged shards report what one run does"
[[ ! -e "$dir/e4s0/partial" ]] && ok || bad "merge: the whole report removes the partial one"
rm "$dir/e4s0/experiment.json"
expect_success "merge --partial: every pair finished" "$lmp" experiment merge --out "$dir/e4s0" --partial
cmp -s "$dir/e4/experiment.json" "$dir/e4s0/experiment.json" && [[ ! -e "$dir/e4s0/partial" ]] && ok ||
  bad "merge --partial with every pair finished writes the whole report"
expect_error "experiment: other options into the same directory" '"seed": 0 there, 1 here' experiment4 --seed 1 --out "$dir/e4"
expect_error "experiment: another clock into the same directory" '"planning_clock"' experiment4 --clock cpu --out "$dir/e4"
expect_error "experiment: a tree-size budget into the same directory" '"planning_nodes": none there, 100 here' experiment4 --nodes 100 --out "$dir/e4"
expect_error "experiment: malformed shard" "--shard needs i/n with 0 <= i < n" experiment4 --shard 2/2 --out "$dir/e4x"
expect_error "merge: not an experiment" "no parameters.json" "$lmp" experiment merge --out "$dir/nothing"
mkdir -p "$dir/e4none/pairs" && cp "$dir/e4s0/pairs/parameters.json" "$dir/e4none/pairs/"
expect_error "merge --partial: no finished pair" "has finished yet: nothing to report" "$lmp" experiment merge --out "$dir/e4none" --partial
expect_success "experiment: shard 0/2 of another seed" experiment4 --seed 3 --shard 0/2 --out "$dir/e4o"
expect_error "merge: another experiment's shard" "holds the pairs of another experiment" "$lmp" experiment merge --out "$dir/e4o" --from "$dir/e4s1"
expect_error "merge: empty directory name" "--from needs directories separated by commas" "$lmp" experiment merge --out "$dir/e4" --from "$dir/e4s1,"
echo '{"start": [1, 1], "goal": [2, 2], "trials": {"cnn": {"solved": "yes"}}}' >"$dir/e4s0/pairs/pair-000002.json"
expect_error "merge: a malformed pair" "pair-000002.json.trials.cnn.solved: expected true or false (remove the file" \
  "$lmp" experiment merge --out "$dir/e4s0"
expect_error "experiment: diffdrive" "--setup must be rover or rover-se2" experiment --setup diffdrive
expect_success "experiment paths rover-se2, 2 pairs" experiment --setup rover-se2 --out "$dir/exp-se2"
"$lmp_python" -c 'import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:]); assert a["setup"]=="rover-se2" and a["start_goal_pairs"]==b["start_goal_pairs"] and a["cnn"]["solved"]==2' \
  "$dir/exp-se2/experiment.json" "$dir/exp/experiment.json" && ok || bad "experiment: rover-se2 runs the fixed-heading experiment's pairs"
# The fixed-heading plans driven by the line-tracking rover: the same plans, another execution.
expect_success "experiment paths, along-line steering" experiment --steering along-line --out "$dir/exp-steer"
"$lmp_python" - "$dir/exp-steer/experiment.json" "$dir/exp/experiment.json" <<'PY' && ok || bad "experiment: --steering drives the same plans with another controller, and is recorded"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a["steering"] == "along-line" and "steering" not in b
assert [p["path"] for p in a["cnn"]["paths"]] == [p["path"] for p in b["cnn"]["paths"]]
assert [p["run"] for p in a["cnn"]["paths"]] != [p["run"] for p in b["cnn"]["paths"]]
PY
expect_error "experiment: unknown steering" "--steering must be towards-target or along-line, got 'sideways'" experiment --steering sideways
# A duration weight is part of the experiment (recorded, so that it resumes only with it); 0 is
# the default, so the same experiment.
expect_success "experiment paths, duration weight 0: the same experiment" experiment --duration-weight 0
grep -q "resuming: 2 pairs" "$dir/out" && ok || bad "experiment: --duration-weight 0 resumes the experiment without it ($(cat "$dir/out"))"
expect_error "experiment: another duration weight" '"duration_weight": none there, 1.0 here' experiment --duration-weight 1
expect_success "experiment paths, duration weight 1" experiment --duration-weight 1 --out "$dir/exp-dw"
"$lmp_python" -c 'import json,sys; r,b=(json.load(open(f)) for f in sys.argv[1:]); assert r["duration_weight"] == 1 and r["cnn"]["solved"] >= 1; assert [p.get("path") for p in r["cnn"]["paths"]] != [p.get("path") for p in b["cnn"]["paths"]]' \
  "$dir/exp-dw/experiment.json" "$dir/exp/experiment.json" && ok || bad "experiment: the duration weight is recorded in the report and changes the plans"
expect_error "experiment: a weighted experiment resumed without its weight" '"duration_weight": 1.0 there, none here' experiment --out "$dir/exp-dw"
expect_error "experiment: negative duration weight" "--duration-weight must be in [0, 1000000], got -2" experiment --duration-weight -2 --out "$dir/exp-dw2"
expect_error "experiment: huge duration weight" "--duration-weight must be in [0, 1000000], got 1e307" experiment --duration-weight 1e307 --out "$dir/exp-dw2"
# The rewiring radius is part of the experiment: the range by default (recorded); runs from
# before the floor (none recorded) resume with --min-radius 0.
expect_success "experiment paths, min radius 0.45: the same experiment" experiment --min-radius 0.45
grep -q "resuming: 2 pairs" "$dir/out" && ok || bad "experiment: --min-radius 0.45 (the range) resumes the default experiment ($(cat "$dir/out"))"
"$lmp_python" -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["min_radius"] == 0.45' "$dir/exp/experiment.json" && ok ||
  bad "experiment: the report records the rewiring radius"
expect_error "experiment: RRT*'s shrinking radius into a floored experiment" '"min_radius": 0.45 there, none here' experiment --min-radius 0
expect_error "experiment: negative min radius" "--min-radius must be in [0, 0.45] metres (0 up to the range), got -0.1" \
  experiment --min-radius -0.1 --out "$dir/exp-r"
expect_success "experiment paths, min radius 0" experiment --min-radius 0 --out "$dir/exp-r0"
expect_success "experiment paths, min radius 0, again" experiment --min-radius 0 --out "$dir/exp-r0"
grep -q "resuming: 2 pairs" "$dir/out" && ok || bad "experiment: --min-radius 0 resumes its experiment ($(cat "$dir/out"))"
expect_error "experiment: a run with the shrinking radius resumed with the default" '"min_radius": none there, 0.45 here' \
  experiment --out "$dir/exp-r0"
expect_error "experiment: pairs too far apart" "no start/goal pairs" experiment --min-distance 50
expect_success "terrain mask.png" "$lmp" terrain --family bumps --size 1 --cells 10 --max-height 0.02 --out "$dir/mask.png"
expect_error "experiment: mask of another size" "they must match" experiment --mask "$dir/mask.png"
expect_error "experiment: no kind" "needs what to run after it" "$lmp" experiment
door() {
  "$lmp" experiment door --map "$models/../maps/door.png" --weights "$models/diffdrive.safetensors" --plans 2 --runs 3 \
    --time 1000 --iterations 10000 --threads 2 --out "$dir/door" "$@"
}
rm -rf "$dir/door"
expect_success "experiment door, 2 plans" door
"$lmp_python" -c 'import json,sys; r=json.load(open(sys.argv[1])); assert len(r["trials"]) == 2 and r["plans_left_of_centre"] <= r["plans_through_the_door"] == r["solved"] == 2; assert all(0 <= t["observed_success_open_loop"] <= 1 for t in r["trials"]) and "observed_success" in r' \
  "$dir/door/door.json" && ok || bad "door.json holds the trials, both executions and the sides; 10,000 iterations solve both plans through the door"
expect_error "experiment door: start off the map" "must lie on the map" door --start 9,1,0
expect_error "experiment door: malformed door" "--door needs 2 comma-separated numbers" door --door 1
rm -rf "$dir/exp"
expect_success "experiment with the baseline" experiment --baseline "$models/rover-geometric.json"
"$lmp_python" -c 'import json,sys; r=json.load(open(sys.argv[1])); assert len(r["geometric"]["paths"]) == len(r["cnn"]["paths"]) == 2 and r["cnn"]["solved"] == r["geometric"]["solved"] == 2' \
  "$dir/exp/experiment.json" && ok || bad "the experiment reports both models on the same pairs, all solved"
"$lmp_python" - "$dir/exp/experiment.json" <<'PY' && ok || bad "experiment: the two models on the pairs both solve"
import json, sys
r = json.load(open(sys.argv[1]))
ground = r["on_spawnable_ground"]
assert ground["pairs"] == [] or ground["geometric"]["paths"] == [r["geometric"]["paths"][i] for i in ground["pairs"]]
both, runs = r["both_solved"], list(zip(r["cnn"]["paths"], r["geometric"]["paths"]))
runs = [(c["run"]["success"], g["run"]["success"]) for c, g in runs if c["solved"] and g["solved"]]
assert both["pairs"] == len(runs) and both["cnn_succeeded"] == sum(c for c, _ in runs), (both, runs)
assert both["geometric_succeeded"] == sum(g for _, g in runs)
assert both["only_cnn"] == sum(c and not g for c, g in runs) and both["only_geometric"] == sum(g and not c for c, g in runs)
assert 0 < both["sign_test_p"] <= 1
PY
# lmp experiment compare: two experiments on the same pairs, or one's two models, against a
# recount from the pair files (the sign test from binomial coefficients).
compare() { "$lmp" experiment compare "$@"; }
expect_success "compare help" compare --help
grep -q -- "--second" "$dir/out" && ok || bad "compare help lists --second"
expect_success "compare: rover-se2 against the fixed heading" compare --first "$dir/exp-se2" --second "$dir/exp" --out "$dir/cmp1.json"
expect_success "compare: one experiment's two models" compare --first "$dir/exp:cnn" --second "$dir/exp:geometric" --out "$dir/cmp2.json"
expect_success "compare: 4 pairs against 2" compare --first "$dir/e4" --second "$dir/exp-se2" --out "$dir/cmp3.json"
grep -q "compared 2 pairs finished in both" "$dir/out" && ok || bad "compare: the pairs finished in both ($(cat "$dir/out"))"
expect_success "compare: a shard's pairs 1 and 3 against all 4" compare --first "$dir/e4s1" --second "$dir/e4"
grep -q "compared 2 pairs finished in both" "$dir/out" && grep -qE "e4s1:cnn: [0-2] of 2 pairs solved" "$dir/out" && ok ||
  bad "compare: only the pairs finished in both, each side printed ($(cat "$dir/out"))"
expect_success "compare: --spawn-tilt 13" compare --first "$dir/e4" --second "$dir/e4g" --spawn-tilt 13 --out "$dir/cmp4.json"
expect_success "compare: a baseline against another experiment" compare --first "$dir/exp:geometric" --second "$dir/exp-se2" --out "$dir/cmp5.json"
rm -rf "$dir/ex:30" && cp -r "$dir/exp" "$dir/ex:30"  # a directory whose name holds the colon
expect_success "compare: a directory with a colon" compare --first "$dir/ex:30" --second "$dir/exp-se2"
"$lmp_python" - "$dir" <<'PY' && ok || bad "compare: the counts and the sign test of a recount, over all pairs and on spawnable ground"
import json, math, os, sys
d = sys.argv[1]
def pairs(exp):
    return {int(f[5:11]): json.load(open(f"{d}/{exp}/pairs/{f}")) for f in os.listdir(f"{d}/{exp}/pairs") if f.startswith("pair-")}
# The pairs on spawnable ground: the ends' tilts from an experiment's report, the rule recounted.
def spawnable_of(exp, max_tilt):
    listed = json.load(open(f"{d}/{exp}/experiment.json"))["start_goal_pairs"]
    return {i for i, p in enumerate(listed) if max(p["start_tilt_degrees"], p["goal_tilt_degrees"]) <= max_tilt}
def check(name, a, ma, b, mb, spawnable=spawnable_of("exp", 20)):  # exp: the first pairs of them all
    r = json.load(open(f"{d}/{name}"))
    pa, pb = pairs(a), pairs(b)
    ids = sorted(set(pa) & set(pb))
    def side(p, m, kept):
        solved = [p[i]["trials"][m] for i in kept if p[i]["trials"][m]["solved"]]
        if not solved:
            return 0, None, None
        return (len(solved), sum(t["run"]["success"] for t in solved) / len(solved),
                sum(math.prod(t["predicted_success"]) for t in solved) / len(solved))
    def paired(kept):
        runs = [(pa[i]["trials"][ma], pb[i]["trials"][mb]) for i in kept]
        runs = [(x["run"]["success"], y["run"]["success"]) for x, y in runs if x["solved"] and y["solved"]]
        only_a, only_b = sum(x and not y for x, y in runs), sum(y and not x for x, y in runs)
        n, k = only_a + only_b, min(only_a, only_b)
        p = 1.0 if 2 * k == n else min(1.0, 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2**n)
        return {"pairs": len(runs), "first_succeeded": sum(x for x, _ in runs), "second_succeeded": sum(y for _, y in runs),
                "only_first": only_a, "only_second": only_b, "sign_test_p": p}
    for report, kept in ((r, ids), (r["on_spawnable_ground"], [i for i in ids if i in spawnable])):
        want, got = paired(kept), report["both_solved"]
        assert set(got) == set(want) and all(math.isclose(got[k], want[k]) for k in want), (name, got, want)
        for key, p, m in (("first", pa, ma), ("second", pb, mb)):
            n, rate, predicted = side(p, m, kept)
            g = report[key]
            close = lambda x, y: x == y if y is None else math.isclose(x, y)
            assert g["solved"] == n and close(g["executed_success_rate"], rate), (name, key, g)
            assert close(g["mean_predicted_path_success"], predicted), (name, key, g)
    assert r["pairs"] == len(ids) and r["compared_pairs"] == ids
    assert r["on_spawnable_ground"]["pairs"] == [i for i in ids if i in spawnable]
    return r
one = check("cmp1.json", "exp-se2", "cnn", "exp", "cnn")
assert one["first"]["setup"] == "rover-se2" and one["second"]["setup"] == "rover"
assert one["first"]["weights"] and one["first"]["planning_iterations"] == 1000
check("cmp2.json", "exp", "cnn", "exp", "geometric")
assert check("cmp3.json", "e4", "cnn", "exp-se2", "cnn")["pairs"] == 2
strict = check("cmp4.json", "e4", "cnn", "e4g", "cnn", spawnable_of("e4t", 13))  # e4t: e4's pairs, tilts listed
assert strict["on_spawnable_ground"]["max_tilt_degrees"] == 13 and len(strict["on_spawnable_ground"]["pairs"]) < strict["pairs"]
baseline = check("cmp5.json", "exp", "geometric", "exp-se2", "cnn")
assert baseline["first"]["model"] == "geometric" and baseline["first"]["baseline_parameters"]
PY
expect_error "compare: other pairs" '"seed": 3 in --first, 0 in --second' compare --first "$dir/e4o" --second "$dir/exp"
expect_error "compare: unknown model" "the model after ':' must be cnn or geometric, got 'lstm'" compare --first "$dir/exp:lstm" --second "$dir/exp"
expect_error "compare: a mistyped directory with a colon" "got '31' (or no directory is called" compare --first "$dir/ex:31" --second "$dir/exp"
expect_error "compare: one side twice" "--first and --second are both" compare --first "$dir/exp" --second "$dir/exp/:cnn"
expect_error "compare: a malformed pair" "pair-000002.json.trials.cnn.solved: expected true or false" \
  compare --first "$dir/e4s0" --second "$dir/e4"
expect_error "compare: no baseline" "ran no geometric baseline" compare --first "$dir/exp-se2:geometric" --second "$dir/exp"
expect_error "compare: not an experiment" "no parameters.json" compare --first "$dir/nothing" --second "$dir/exp"
expect_error "compare: --spawn-tilt out of range" "--spawn-tilt must be in (0, 90] degrees" compare --first "$dir/exp" --second "$dir/exp" --spawn-tilt 95
rm -rf "$dir/exp-moved" && cp -r "$dir/exp" "$dir/exp-moved"
"$lmp_python" -c 'import json,sys; f=sys.argv[1]; p=json.load(open(f)); p["start"][0] += 0.01; json.dump(p, open(f, "w"))' "$dir/exp-moved/pairs/pair-000001.json"
expect_error "compare: a pair with another start" "pair-000001.json hold other starts or goals: not the same pairs" \
  compare --first "$dir/exp-moved" --second "$dir/exp"
"$lmp_python" -c 'import json,sys; f=sys.argv[1]; p=json.load(open(f)); del p["trials"]["geometric"]; json.dump(p, open(f, "w"))' "$dir/ex:30/pairs/pair-000001.json"
expect_error "compare: a pair without the trial" "pair-000001.json: has no trial of the geometric model" \
  compare --first "$dir/ex:30:geometric" --second "$dir/exp"
"$lmp_python" -c 'import json,sys; f=sys.argv[1]; p=json.load(open(f)); p["resolution"] = 0.03; json.dump(p, open(f, "w"))' "$dir/exp-moved/pairs/parameters.json"
expect_error "compare: another resolution" '"resolution": 0.03 in --first, 0.02 in --second' compare --first "$dir/exp-moved" --second "$dir/exp"
rm -rf "$dir/exp-moved" && cp -r "$dir/exp" "$dir/exp-moved"
rm "$dir/exp-moved/pairs/pair-"*
expect_error "compare: no pair finished in both" "no pair has finished in both" compare --first "$dir/exp-moved" --second "$dir/exp"
echo '{"footprint_radius": 0.3, "success": [1, 2], "duration": [0, 0, 0]}' >"$dir/bad-geo.json"
expect_error "experiment: malformed baseline" "\"success\" must be an array of 6 numbers" experiment --baseline "$dir/bad-geo.json"
echo '{"footprint_radius": -1, "success": [1, 2, 3, 4, 5, 6], "duration": [0, 0, 0]}' >"$dir/bad-geo.json"
expect_error "experiment: negative footprint" "must be a positive number" experiment --baseline "$dir/bad-geo.json"
expect_error "baseline: unknown split" "--split must be train, validation or evaluation" "$lmp" baseline --data "$models/../data/rover" --split test --out "$dir/geo2.json"
cmp -s "$dir/p2.png" "$dir/keep.png" && ok || bad "a failed command left the existing output untouched"
fi

if in_part 2; then
# bf16_report FILE CONDITION: lmp eval --precision bf16 wrote FILE, whose probabilities differ from
# float's (by under 0.05: the bf16 arithmetic on any CPU), and the Python CONDITION on r holds.
bf16_report() {
  "$lmp_python" -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["arithmetic"] == "bf16" and 0 < r["largest_success_difference_from_fp32"] < 0.05 and eval(sys.argv[2]), r' "$@"
}
# --- lmp collect ---------------------------------------------------------------------------
collect() { "$lmp" collect --setup diffdrive --terrains 3 --motions 2500 --chunk 500 --seed 4 "$@"; }
expect_success "collect, 1 thread" collect --threads 1 --out "$dir/ds1"
expect_success "collect, 2 threads" collect --threads 2 --out "$dir/ds2"
expect_success "collect, shard 0/2" collect --shard 0/2 --out "$dir/ds3"
expect_success "collect, shard 1/2" collect --shard 1/2 --threads 2 --out "$dir/ds3"
same_dataset() { diff -r "$1" "$2" >/dev/null; }
same_dataset "$dir/ds1" "$dir/ds2" && ok || bad "collect: the thread count does not change the dataset"
same_dataset "$dir/ds1" "$dir/ds3" && ok || bad "collect: two shards into one directory make the same dataset"
# As users split a collection over machines: 4 shards through GNU parallel (scripts/setup installs it).
if command -v parallel >/dev/null; then
  parallel --halt now,fail=1 "$lmp" collect --setup diffdrive --terrains 3 --motions 2500 --chunk 500 --seed 4 \
    --shard {}/4 --out "$dir/ds5" ::: 0 1 2 3 >"$dir/out" 2>&1 && ok || bad "collect: 4 shards through GNU parallel ran"
  same_dataset "$dir/ds1" "$dir/ds5" && ok || bad "collect: 4 shards through GNU parallel make the same bytes as one process"
else
  skip "GNU parallel is not installed (scripts/setup installs it)"
fi
rm "$dir/ds2/chunks/chunk-000003.npy"
expect_success "collect resumes" collect --threads 2 --out "$dir/ds2"
grep -q "2000 already there" "$dir/out" && ok || bad "collect: a resumed run skips the chunks already written"
same_dataset "$dir/ds1" "$dir/ds2" && ok || bad "collect: a resumed run completes the same dataset"
expect_error "collect: another dataset in the directory" "holds a different dataset" collect --seed 5 --out "$dir/ds1"
expect_error "baseline: a diffdrive dataset" "is for rover and rover-se2 datasets" "$lmp" baseline --data "$dir/ds1" --out "$dir/geo3.json"
expect_error "collect: zero threads" "--threads must be in [1, 256]" collect --threads 0 --out "$dir/ds4"
expect_error "collect: zero motions" "--motions must be in" "$lmp" collect --setup diffdrive --terrains 3 --motions 0 --out "$dir/ds4"
expect_error "collect: two terrains" "at least 3 terrains" "$lmp" collect --setup diffdrive --terrains 2 --motions 10 --out "$dir/ds4"
expect_error "collect: bad shard" "--shard needs i/n" collect --shard 2/2 --out "$dir/ds4"
expect_error "collect: malformed shard" "--shard needs i/n" collect --shard x --out "$dir/ds4"
# read(path): a safetensors file's header and its tensors' bytes, for the checks below.
cat >"$dir/safetensors_read.py" <<'PY'
import json, struct
def read(path):
    raw = open(path, "rb").read()
    n = struct.unpack("<Q", raw[:8])[0]
    return json.loads(raw[8:8 + n]), raw[8 + n:]
PY
rover() { "$lmp" collect --setup rover --terrains 3 --motions 8 --chunk 4 --seed 2 "$@"; }
if rover --out "$dir/rv1" >"$dir/out" 2>"$dir/err"; then
  ok
  expect_success "collect rover, 2 threads" rover --threads 2 --out "$dir/rv2"
  same_dataset "$dir/rv1" "$dir/rv2" && ok || bad "collect rover: the same seed gives the same dataset"
  # The SE(2) rover's data: eleven families, one motion's end pose per record, success per family;
  # lmp train and eval take it as rover-se2.
  expect_success "collect rover-se2" "$lmp" collect --setup rover-se2 --terrains 11 --motions 22 --chunk 2 --seed 2 \
    --threads 2 --out "$dir/se2-data"
  grep -q "^per terrain family:" "$dir/out" && grep -q "^  mixed  .* 1 terrains  *2 motions" "$dir/out" && ok ||
    bad "collect rover-se2 reports the success rate per terrain family ($(cat "$dir/out"))"
  "$lmp_python" - "$dir/se2-data" <<'PY' && ok || bad "collect rover-se2: each record ends where the next chained one starts, or fails"
import json, math, sys
import numpy as np
root = sys.argv[1]
m = json.load(open(f"{root}/dataset.json"))
assert m["setup"] == "rover-se2" and m["columns"][-3:] == ["end_x", "end_y", "end_theta"], m["columns"]
assert len({t["parameters"]["family"] for t in m["terrains"]}) == 11
rows = np.concatenate([np.load(f"{root}/chunks/chunk-{c:06d}.npy") for c in range(11)])
col = {name: rows[:, k] for k, name in enumerate(m["columns"])}
c, s = np.cos(col["theta"]), np.sin(col["theta"])
target = np.stack([col["x"] + c * col["motion0"] - s * col["motion1"], col["y"] + s * col["motion0"] + c * col["motion1"]], 1)
gap = np.hypot(*(np.stack([col["end_x"], col["end_y"]], 1) - target).T)
ok = col["success"] == 1
assert ok.any() and (gap[ok] <= 0.0501).all(), gap[ok]
assert (gap[~ok] > 0.0499).all(), gap[~ok]  # a failed motion ended short of its target
PY
  expect_success "train rover-se2" "$lmp" train --data "$dir/se2-data" --setup rover-se2 --epochs 1 --out "$dir/se2.safetensors"
  expect_success "eval rover-se2" "$lmp" eval --weights "$dir/se2.safetensors" --data "$dir/se2-data" --out "$dir/se2-eval.json"
  # The wider networks: trained on request, named in the weights, and lmp eval reads them from there.
  for wider in "RoverNetWide 201987 trunk.conv4.weight 64,64,3,3" "RoverNetBigHead 99635 head.fc2.weight 128,256"; do
    read -r name count tensor shape <<<"$wider"
    expect_success "train rover-se2 $name" "$lmp" train --data "$dir/se2-data" --architecture "$name" --epochs 1 \
      --out "$dir/se2-$name.safetensors"
    grep -q "^training $name ($count parameters)" "$dir/out" && ok || bad "train --architecture $name says so ($(cat "$dir/out"))"
    expect_success "eval rover-se2 $name" "$lmp" eval --weights "$dir/se2-$name.safetensors" --data "$dir/se2-data" \
      --out "$dir/se2-$name-eval.json"
    "$lmp_python" - "$dir/se2-$name.safetensors" "$dir/se2-$name-eval.json" "$name" "$tensor" "$shape" <<PY && ok ||
import json, sys; sys.path.insert(0, "$dir")
from safetensors_read import read
header, _ = read(sys.argv[1])
name, tensor, shape = sys.argv[3], sys.argv[4], [int(v) for v in sys.argv[5].split(",")]
assert header["__metadata__"]["architecture"] == name and header[tensor]["shape"] == shape, header
r = json.load(open(sys.argv[2]))
assert r["weights"].endswith(f"se2-{name}.safetensors") and 0 <= r["auc"] <= 1, r
PY
      bad "$name: its weights say so, and lmp eval evaluates them"
  done
  # The planners take the setup's own network only, and say so.
  "$lmp" terrain --family steps --seed 2 --size 4 --cells 200 --max-height 0.3 --out "$dir/se2-map.png" >/dev/null
  expect_error "plan rover-se2 with RoverNetWide" "architecture 'RoverNetWide' in the metadata, expected 'RoverNet'" \
    "$lmp" plan --setup rover-se2 --weights "$dir/se2-RoverNetWide.safetensors" --map "$dir/se2-map.png" \
    --resolution 0.02 --start 0.8,0.8,0 --goal 2,2 --out "$dir/never.json"
  expect_error "train rover-se2: an unknown network" "--architecture must be RoverNet, RoverNetWide or RoverNetBigHead for rover-se2 data, got 'RoverNetHuge'" \
    "$lmp" train --data "$dir/se2-data" --architecture RoverNetHuge --out "$dir/se2-huge.safetensors"
  # The baseline's fit on a small dataset (the figures part fits the bundled one): a model that
  # lmp experiment reads back.
  expect_success "baseline fits a rover-se2 dataset" "$lmp" baseline --data "$dir/se2-data" --out "$dir/se2-geo.json"
  "$lmp_python" - "$dir/se2-geo.json" "$dir/out" <<'PY' && ok || bad "baseline: the fitted model and its figures ($(cat "$dir/out"))"
import json, math, re, sys
r = json.load(open(sys.argv[1]))
assert len(r["success"]) == 6 and len(r["duration"]) == 3 and all(map(math.isfinite, r["success"] + r["duration"]))
assert r["data"].endswith("se2-data") and 0 <= r["auc"] <= 1 and 0 <= r["ece"] <= 1, r
m = re.search(r"^evaluation: (\d+) motions: AUC ([0-9.]+), ECE ([0-9.]+)", open(sys.argv[2]).read(), re.M)
assert m and int(m[1]) > 0 and math.isclose(float(m[2]), r["auc"], abs_tol=1e-5), m
PY
  # The RoverNet's bf16 path through lmp eval, with its families.
  expect_success "eval rover-se2 in bf16" "$lmp" eval --weights "$dir/se2.safetensors" --data "$dir/se2-data" --precision bf16 \
    --out "$dir/se2-bf16.json"
  bf16_report "$dir/se2-bf16.json" 'r["families"]' && ok || bad "eval rover-se2 --precision bf16 ($(head -c 300 "$dir/se2-bf16.json"))"
  expect_error "collect rover-se2: terrains not whole rounds" "use a multiple of 11" "$lmp" collect --setup rover-se2 \
    --terrains 40 --motions 22 --out "$dir/se2-bad"
  expect_error "collect rover-se2: another dataset" "holds a different dataset" "$lmp" collect --setup rover-se2 \
    --terrains 11 --motions 22 --chunk 2 --seed 3 --out "$dir/se2-data"
elif grep -q "built without MuJoCo" "$dir/err"; then
  skip "collect rover: lmp was built without MuJoCo"  # it says so; the run reports as skipped
else
  bad "collect rover: $(cat "$dir/err")"
fi
expect_error "collect: unknown setup" "--setup must be diffdrive, rover or rover-se2" "$lmp" collect --setup tank --terrains 3 \
  --motions 10 --out "$dir/ds4"
# --- lmp train, lmp eval -------------------------------------------------------------------
train() { "$lmp" train --data "$dir/ds1" --epochs 2 --batch 32 --seed 3 "$@"; }
# The chain learns: 2 epochs on 1,000 real motions lower the validation loss, and the trained
# network's AUC on the evaluation terrain (0.83 measured) clears a bound that the untrained one
# (0.54) does not reach.
expect_success "train" train --out "$dir/m1.safetensors"
"$lmp_python" - "$dir/out" <<'PY' && ok || bad "train reports every epoch, and the second lowers the validation loss ($(cat "$dir/out"))"
import re, sys
losses = [float(v) for v in re.findall(r"^epoch \d+: train loss [0-9.]+, validation loss ([0-9.]+)", open(sys.argv[1]).read(), re.M)]
assert len(losses) == 2 and losses[1] < losses[0], losses
PY
expect_success "train again" train --out "$dir/m2.safetensors"
cmp -s "$dir/m1.safetensors" "$dir/m2.safetensors" && ok || bad "train: the same seed gives the same weights"
# A decay acts from the third epoch on (the first is always the best so far): here it is
# accepted, changes nothing in two epochs and is recorded.
expect_success "train with a learning-rate decay" train --lr-decay 0.5 --out "$dir/m2d.safetensors"
"$lmp_python" - "$dir/m1.safetensors" "$dir/m2d.safetensors" <<PY && ok || bad "train: a decay after no plateau gives the same weights, and is recorded"
import sys; sys.path.insert(0, "$dir")
from safetensors_read import read
(h1, w1), (h2, w2) = read(sys.argv[1]), read(sys.argv[2])
m1, m2 = h1["__metadata__"], h2["__metadata__"]
assert w1 == w2 and m1["learning_rate_decay"] == "1" and m2["learning_rate_decay"] == "0.5", (m1, m2)
PY
# ds1 has one training terrain: training on the first one is training on all of them (the
# same weights), and the model's metadata says how it was trained.
expect_success "train on the first training terrain" train --train-terrains 1 --out "$dir/m2t.safetensors"
grep -q "motions of the first 1 training terrains" "$dir/out" &&
  "$lmp_python" - "$dir/m1.safetensors" "$dir/m2t.safetensors" <<PY && ok || bad "train --train-terrains 1 on one training terrain: says so, and gives the weights of all ($(cat "$dir/out"))"
import sys; sys.path.insert(0, "$dir")
from safetensors_read import read
(h1, w1), (h2, w2) = read(sys.argv[1]), read(sys.argv[2])
assert w1 == w2 and "train_terrains" not in h1["__metadata__"] and h2["__metadata__"]["train_terrains"] == "1"
assert {k: v for k, v in h1.items() if k != "__metadata__"} == {k: v for k, v in h2.items() if k != "__metadata__"}
PY
expect_error "train: a network of another setup" "--architecture must be DiffDriveNet for diffdrive data, got 'RoverNetWide'" \
  train --architecture RoverNetWide --out "$dir/m3.safetensors"
expect_error "train: more training terrains than the dataset has" "--train-terrains must be in [1, 1] (the dataset's training terrains), got 2" \
  train --train-terrains 2 --out "$dir/m3.safetensors"
# Killed (-9) once its first epoch's checkpoint exists, the same command resumes there and
# writes what the uninterrupted run writes; a run with other options refuses the checkpoint.
rm -f "$dir"/m4.safetensors*
"$lmp" train --data "$dir/ds1" --batch 32 --seed 3 --epochs 4 --patience 9 --out "$dir/m4.safetensors" >/dev/null 2>&1 &
pid=$!  # lmp itself, not a shell function's subshell, so that the kill reaches it
for _ in $(seq 6000); do [[ -f "$dir/m4.safetensors.checkpoint" ]] && break; sleep 0.05; done  # <= 5 min
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
! kill -0 "$pid" 2>/dev/null && [[ -f "$dir/m4.safetensors.checkpoint" && ! -f "$dir/m4.safetensors" ]] && ok ||
  bad "train: killed after a checkpoint, before the model"
expect_error "train: a checkpoint of other options" "was written by a run with batch 32, this one has 16" \
  train --epochs 4 --patience 9 --batch 16 --out "$dir/m4.safetensors"
expect_error "train: a checkpoint of another learning-rate decay" "with learning_rate_decay 1, this one has 0.5" \
  train --epochs 4 --patience 9 --lr-decay 0.5 --out "$dir/m4.safetensors"
expect_success "train, resumed" train --epochs 4 --patience 9 --out "$dir/m4.safetensors"
grep -q "^resuming from $dir/m4.safetensors.checkpoint" "$dir/out" && ok || bad "train says it resumes ($(cat "$dir/out"))"
expect_success "train, uninterrupted" train --epochs 4 --patience 9 --out "$dir/m5.safetensors"
cmp -s "$dir/m4.safetensors" "$dir/m5.safetensors" && ok || bad "train: resumed after kill -9, the uninterrupted run's weights"
[[ ! -e "$dir/m4.safetensors.checkpoint" ]] && ok || bad "train removes its checkpoint once the model is written"
expect_success "eval" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --out "$dir/report.json" --pictures "$dir/pics"
[[ -s "$dir/pics/roc.png" && -s "$dir/pics/calibration.png" && -s "$dir/pics/regression.png" ]] && ok || bad "eval draws its pictures"
"$lmp_python" - "$dir/report.json" <<'PY' && ok || bad "the eval report holds AUC, calibration, precision and recall"
import json, sys
r = json.load(open(sys.argv[1]))
assert 0 <= r["auc"] <= 1 and 0 <= r["ece"] <= 1 and len(r["calibration"]) == 20
assert sum(b["count"] for b in r["calibration"]) == r["motions"] == 500
assert r["split"] == "evaluation" and r["tau"] == 0.98
PY
expect_success "weights, untrained" "$lmp" weights --setup diffdrive --seed 3 --out "$dir/untrained.safetensors"
for w in m1 untrained; do
  rm -f "$dir/$w-evaluation.json"
  expect_success "eval $w" "$lmp" eval --weights "$dir/$w.safetensors" --data "$dir/ds1" --out "$dir/$w-evaluation.json"
done
"$lmp_python" - "$dir" <<'PY' && ok || bad "the trained network beats the untrained one: evaluation AUC above 0.75"
import json, sys
r = {name: json.load(open(f"{sys.argv[1]}/{name}.json")) for name in ("m1-evaluation", "untrained-evaluation")}
assert r["m1-evaluation"]["auc"] > 0.75 > r["untrained-evaluation"]["auc"], (r["m1-evaluation"]["auc"], r["untrained-evaluation"]["auc"])
PY
# An ensemble (several --weights): of one network twice, exactly that network's report, in float
# and in bf16; of two, the members' losses averaged (tests/python/test_eval_ensemble.py checks its
# AUC against the mean of the module's predictions).
expect_success "eval an ensemble of one network twice" "$lmp" eval --weights "$dir/m1.safetensors,$dir/m1.safetensors" \
  --data "$dir/ds1" --out "$dir/m1-twice.json"
expect_success "eval an ensemble of two networks" "$lmp" eval --weights "$dir/m1.safetensors,$dir/untrained.safetensors" \
  --data "$dir/ds1" --out "$dir/ensemble.json"
"$lmp_python" - "$dir" <<'PY' && ok || bad "eval: an ensemble of one network twice is that network, of two their mean"
import json, sys
r = {name: json.load(open(f"{sys.argv[1]}/{name}.json")) for name in ("m1-evaluation", "untrained-evaluation", "m1-twice", "ensemble")}
same = lambda report: {k: v for k, v in report.items() if k not in ("weights", "ensemble")}
twice = dict(r["m1-twice"]); twice["loss"] = twice.pop("members_mean_loss")
assert same(twice) == same(r["m1-evaluation"]) and twice["ensemble"] == 2 and r["m1-evaluation"]["ensemble"] == 1
mean_loss = (r["m1-evaluation"]["loss"] + r["untrained-evaluation"]["loss"]) / 2
assert "loss" not in r["ensemble"] and abs(r["ensemble"]["members_mean_loss"] - mean_loss) < 1e-9, r["ensemble"]
assert r["ensemble"]["auc"] != r["m1-evaluation"]["auc"], r["ensemble"]
PY
expect_error "eval: an empty ensemble member" "--weights has an empty file name in '$dir/m1.safetensors,,$dir/m1.safetensors'" \
  "$lmp" eval --weights "$dir/m1.safetensors,,$dir/m1.safetensors" --data "$dir/ds1" --out "$dir/r.json"
expect_error "eval: an ensemble of two architectures" "--weights: an ensemble's networks must share one architecture, but $dir/m1.safetensors holds DiffDriveNet and" \
  "$lmp" eval --weights "$dir/m1.safetensors,$models/rover.safetensors" --data "$dir/ds1" --out "$dir/r.json"
expect_error "train: wrong setup" "does not match the dataset" train --setup rover --out "$dir/m3.safetensors"
expect_error "train: zero epochs" "--epochs must be in" train --epochs 0 --out "$dir/m3.safetensors"
expect_error "train: negative learning rate" "--lr' must be positive" train --lr -1 --out "$dir/m3.safetensors"
expect_error "train: a learning-rate decay above 1" "--lr-decay must be in (0, 1], got 1.5" train --lr-decay 1.5 --out "$dir/m3.safetensors"
expect_error "train: no dataset" "nowhere/dataset.json: cannot open" "$lmp" train --data "$dir/nowhere" --out "$dir/m3.safetensors"
expect_error "eval: wrong network" "RoverNet" "$lmp" eval --weights "$models/rover.safetensors" --data "$dir/ds1" --out "$dir/r.json"
# --leave-out REASONS (tests/python/test_eval_leave_out.py checks real off_map failures on
# data/rover-se2). ds1's motions fail only on contact: leaving out off_map leaves them all, the
# same weights, and says so; leaving out contact leaves nothing to rank.
expect_success "train leaving out off_map failures" train --leave-out off_map --out "$dir/m1o.safetensors"
grep -q "(0 that failed off_map left out)" "$dir/out" &&
  "$lmp_python" - "$dir/m1.safetensors" "$dir/m1o.safetensors" <<PY && ok || bad "train --leave-out off_map on data without such failures: the same weights, recorded ($(cat "$dir/out"))"
import sys; sys.path.insert(0, "$dir")
from safetensors_read import read
(h1, w1), (h2, w2) = read(sys.argv[1]), read(sys.argv[2])
assert w1 == w2 and "left_out_failures" not in h1["__metadata__"] and h2["__metadata__"]["left_out_failures"] == "off_map"
PY
expect_success "eval leaving out off_map failures" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --leave-out off_map --out "$dir/r-o.json"
"$lmp_python" - "$dir/report.json" "$dir/r-o.json" <<'PY' && ok || bad "eval --leave-out off_map on data without such failures: the same figures, and a count of 0"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert b.pop("left_out") == {"off_map": 0} and "left_out" not in a
assert all(a[k] == b[k] for k in ("motions", "auc", "ece", "loss", "calibration")), (a, b)
PY
expect_error "eval: leaving out every failure" "the evaluation motions that --leave-out leaves are all successes: an AUC needs both" \
  "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --leave-out contact --out "$dir/r.json"
expect_error "eval: an unknown failure reason" "--leave-out: 'bogus' is not a reason why the dataset's diffdrive motions fail (contact, stuck, flipped, timeout or off_map)" \
  "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --leave-out off_map,bogus --out "$dir/r.json"
expect_error "train: leaving out every failure" "training: the validation motions (contact left out) are all successes: their AUC needs both" \
  train --leave-out contact --out "$dir/m3.safetensors"
expect_error "train: success is not a failure reason" "--leave-out: 'none' is not a reason why the dataset's diffdrive motions fail" \
  train --leave-out none --out "$dir/m3.safetensors"
# bfloat16 convolutions through lmp eval (the figures part checks the shipped rover model's).
expect_success "eval in bf16" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --precision bf16 --out "$dir/m1-bf16.json"
bf16_report "$dir/m1-bf16.json" 'r["motions"] == 500' && ok || bad "eval --precision bf16: the estimates and their difference from float ($(head -c 300 "$dir/m1-bf16.json"))"
expect_success "eval in bf16, an ensemble of one network twice" "$lmp" eval --weights "$dir/m1.safetensors,$dir/m1.safetensors" \
  --data "$dir/ds1" --precision bf16 --out "$dir/m1-twice-bf16.json"
"$lmp_python" - "$dir/m1-bf16.json" "$dir/m1-twice-bf16.json" <<'PY' && ok || bad "eval --precision bf16: one network twice is that network"
import json, sys
one, twice = (json.load(open(f)) for f in sys.argv[1:])
twice["loss"] = twice.pop("members_mean_loss")
assert {k: v for k, v in one.items() if k not in ("weights", "ensemble")} == {k: v for k, v in twice.items() if k not in ("weights", "ensemble")}
PY
expect_error "eval: unknown precision" "--precision must be fp32 or bf16, got 'int4'" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --precision int4 --out "$dir/r.json"
expect_error "eval: unknown split" "--split must be" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --split test --out "$dir/r.json"
expect_error "eval: tau 1" "--tau must lie in (0, 1)" "$lmp" eval --weights "$dir/m1.safetensors" --data "$dir/ds1" --tau 1 --out "$dir/r.json"
fi
if in_part figures; then
# --- the README's figures of the shipped models ----------------------------------------------
expect_success "baseline fits on the rover data" "$lmp" baseline --data "$models/../data/rover" --out "$dir/geo.json"
# The README's baseline figures: evaluation AUC 0.907, ECE 0.056, duration MAE 0.93 s.
"$lmp_python" -c 'import re,sys; m=re.search(r"evaluation: 7500 motions: AUC ([0-9.]+), ECE ([0-9.]+), duration MAE ([0-9.]+) s", open(sys.argv[1]).read()); auc,ece,mae=map(float,m.groups()); sys.exit(not (round(auc,3)==0.907 and round(ece,3)==0.056 and round(mae,2)==0.93))' \
  "$dir/out" && ok || bad "baseline reports the README's evaluation figures ($(cat "$dir/out"))"
"$lmp_python" - "$dir/geo.json" "$models/rover-geometric.json" <<'PY' && ok || bad "baseline: the fit gives the shipped baseline's parameters"
import json, math, sys
fit, shipped = (json.load(open(f)) for f in sys.argv[1:])
for key in ("success", "duration"):
    assert all(math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-9) for a, b in zip(fit[key], shipped[key], strict=True)), (key, fit[key], shipped[key])
PY
# The README's figures of the shipped rover model on the evaluation terrains, in float and in bfloat16.
rm -f "$dir/rover-eval.json"
expect_success "eval the shipped rover model" "$lmp" eval --weights "$models/rover.safetensors" --data "$models/../data/rover" \
  --split evaluation --out "$dir/rover-eval.json"
"$lmp_python" -c 'import json,sys; r=json.load(open(sys.argv[1])); sys.exit(not (r["motions"] == 7500 and round(r["auc"], 3) == 0.909 and round(r["ece"], 3) == 0.020 and round(100 * r["precision"], 1) == 90.3 and round(100 * r["recall"], 1) == 92.9 and round(r["regression_mae"], 2) == 0.71))' \
  "$dir/rover-eval.json" && ok || bad "the shipped rover model has the README's evaluation figures ($(cat "$dir/out"))"
# bfloat16 convolutions: the shipped rover model's success probabilities stay within 0.01 of
# float on the evaluation terrains, and its AUC within 0.002 (measured: 0.0084 and 0.0000).
expect_success "eval the shipped rover model in bf16" "$lmp" eval --weights "$models/rover.safetensors" \
  --data "$models/../data/rover" --precision bf16 --out "$dir/rover-bf16.json"
"$lmp_python" - "$dir/rover-bf16.json" <<'PY' && ok || bad "bf16: the rover model's estimates within 0.01 of float ($(cat "$dir/rover-bf16.json" | head -c 300))"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["arithmetic"] == "bf16" and r["motions"] == 7500
assert 0 < r["largest_success_difference_from_fp32"] <= 0.01 and abs(r["auc"] - r["fp32_auc"]) <= 0.002, r
# and per terrain family of the evaluation split
assert set(r["families"]) == {"bars", "rails", "steps"} and sum(f["motions"] for f in r["families"].values()) == 7500
assert all(0.5 < f["auc"] <= 1 for f in r["families"].values()), r["families"]
PY
fi
find "$dir" -name '*.tmp-*' | grep -q . && bad "a temporary file was left behind" || ok

echo "$passed passed, $failed failed, $skipped skipped"
[[ $failed -eq 0 ]] || exit 1
[[ $skipped -eq 0 ]] || exit 77  # CTest's skip code: a run that skipped checks never counts as passed
