#!/usr/bin/env python3
"""The regression net: every command's output on a fixed set of inputs, compared
byte for byte with the output recorded in tests/golden/expected/.

A change that must not alter behaviour (a refactor: issue 21's redesign) leaves
every file here as it is. A change that alters an output on purpose records the
new one with --update and says why in its commit; the diff of expected/ then
shows a reviewer exactly what changed.

Usage: tests/golden/golden.py BUILD_DIR            compare (exit 1 on a difference)
       tests/golden/golden.py BUILD_DIR --update   record the outputs anew

Each case runs the build's `dualpeg` from the repository root (so paths are the
repository's) with no standard input. A recorded output holds the command, its
exit status, its standard output and its standard error. What is not part of the
answer is taken out before comparing, and nothing else:
  * JSON members named "seconds" (a run's timing), at any depth; JSON output
    is written back with sorted keys so that the file diffs well;
  * in text, a duration: a number followed by ' s', ' ms', ' us' or ' µs';
  * the checkout's location: the build directory's absolute path reads <build>
    and the repository's <root>, so that a clone elsewhere compares equal.
"""
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXPECTED = os.path.join(ROOT, "tests", "golden", "expected")
DURATION = re.compile(r"\b\d+(?:\.\d+)?(?:e[+-]?\d+)? ?(?:s|ms|us|µs)\b")
MODES = ["one-point", "two-point-inner", "two-point-outer", "three-point-outer", "three-point-inner",
         "four-point"]
WORKED = ["--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,50", "--error", "0.3,0.002"]

# name -> argument vector. Inputs are the bundled ones; "-" outputs keep it to stdout.
CASES = {
    "verify": ["verify"],
    "verify-json": ["verify", "--json", "-"],
    "verify-whitney-json": ["verify", "--derivations", "examples/whitney-single-peg", "--json", "-"],
    "derive-single-peg": ["derive", "--contacts", "examples/contacts/single-peg.toml"],
    "derive-three-point-outer": ["derive", "--contacts", "examples/contacts/three-point-outer.toml"],
    **{f"diagram-{m}": ["diagram", "--mode", m] for m in MODES},
    **{f"diagram-{m}-json": ["diagram", "--mode", m, "--json", "-"] for m in MODES},
    "diagram-auto-json": ["diagram", "--D", "10.05", "--json", "-"],
    "classify-wrench": ["classify", "--mode", "two-point-inner", "--wrench", "1,10,3"],
    "classify-range-json": ["classify", "--mode", "three-point-outer", "--k-range", "0.5:3", "--mu-range",
                            "0.1:0.3", "--wrench", "0.5,10,30", "--json", "-"],
    "classify-csv": ["classify", "--mode", "two-point-inner", "--csv", "examples/wrenches/wrenches.csv",
                     "--out", "-"],
    "classify-sensor": ["classify", "--mode", "two-point-inner", "--sensor", "examples/sensor/insertion.csv",
                        "--sensor-x", "-y", "--sensor-z", "+z", "--sensor-offset", "120", "--bias-samples",
                        "100", "--out", "-"],
    "envelope-three-point-outer-json": ["envelope", "--mode", "three-point-outer", "--k-range", "0:inf",
                                        "--samples", "51", "--json", "-"],
    "envelope-four-point-csv": ["envelope", "--mode", "four-point", "--k-range", "0.2:5", "--q-range", "0.5:2",
                                "--mu-range", "0.15:0.3", "--samples", "101", "--csv", "-"],
    "states": ["states", "--D", "10.05", "--depth", "5", "--tilt", "0.004"],
    "states-json": ["states", "--D", "10.05", "--depth", "5", "--json", "-"],
    "states-range-json": ["states", "--D", "10.05", "--depth-range", "0.5:12", "--samples", "20", "--json", "-"],
    "states-parts": ["states", "--parts", "geometries/parts/three-pins.toml", "--depth", "2", "--tilt", "0.001"],
    "states-parts-json": ["states", "--parts", "geometries/parts/three-pins.toml", "--depth", "2", "--tilt", "0.001",
                          "--json", "-"],
    "states-parts-range": ["states", "--parts", "geometries/parts/three-pins.toml", "--depth-range", "0.5:8",
                           "--samples", "20"],
    "wedge-parts": ["wedge", "--parts", "geometries/parts/three-pins.toml", "--depth", "0.5"],
    "wedge-parts-json": ["wedge", "--parts", "geometries/parts/three-pins.toml", "--depth", "0.5", "--json", "-"],
    "wedge": ["wedge", "--contacts", "examples/contacts/two-point-outer.toml"],
    "wedge-json": ["wedge", "--contacts", "examples/contacts/two-point-outer.toml", "--json", "-"],
    "insert-worked": ["insert", *WORKED, "--depth-max", "12", "--steps", "240"],
    "insert-worked-json": ["insert", *WORKED, "--depth-max", "12", "--steps", "60", "--json", "-"],
    "insert-inner-json": ["insert", "--mu", "0.2", "--d", "10", "--sp", "30", "--sh", "30.02", "--D", "10.05",
                          "--compliance", "20,1e5,0", "--error", "-0.01,-0.003", "--depth-max", "10", "--steps",
                          "120", "--json", "-"],
    "insert-parts": ["insert", "--parts", "geometries/parts/three-pins-chamfered.toml", "--compliance", "10,1e4,20",
                     "--error", "0.25,-0.003", "--depth-max", "10", "--steps", "100"],
    "insert-parts-json": ["insert", "--parts", "geometries/parts/three-pins-chamfered.toml", "--compliance",
                          "10,1e4,20", "--error", "0.25,-0.003", "--depth-max", "10", "--steps", "20", "--json", "-"],
    "insert-single-peg-json": ["insert", "--parts", "geometries/parts/single-peg.toml", "--compliance", "10,1e5,0",
                               "--error", "0.02,0.01", "--depth-max", "8", "--steps", "20", "--json", "-"],
    "design-parts-json": ["design", "--parts", "geometries/parts/three-pins-chamfered.toml", "--error-box",
                          "-0.2:0.2,-0.002:0.002", "--mu-range", "0.15:0.25", "--bounds",
                          "KX=1:100,KTHETA=1e3:1e5,LC=0:50", "--depth-max", "6", "--steps", "30", "--box-points",
                          "2", "--json", "-"],
    "design-json": ["design", "--D", "10.05", "--chamfer", "0.5", "--error-box", "-0.3:0.3,-0.002:0.002",
                    "--mu-range", "0.15:0.25", "--bounds", "KX=1:100,KTHETA=1e2:1e5,LC=0:60", "--depth-max", "6",
                    "--steps", "60", "--box-points", "2", "--json", "-"],
    "tolerance-dowel": ["tolerance", "examples/tolerance/dowel-pins-h7h6.toml", "--samples", "20000"],
    "tolerance-dowel-json": ["tolerance", "examples/tolerance/dowel-pins-h7h6.toml", "--samples", "20000",
                             "--json", "-"],
    "tolerance-wrist-json": ["tolerance", "examples/tolerance/dowel-pins-h7h6-wrist.toml", "--samples", "40",
                             "--json", "-"],
    "refusal-geometry": ["diagram", "--mode", "two-point-inner", "--l", "0"],
    "refusal-study": ["tolerance", "examples/contacts/single-peg.toml"],
    # rows: tolerance
    "tolerance-four-pins": ["tolerance", "examples/tolerance/four-pins.toml", "--samples", "20000", "--threads", "2"],
    "tolerance-four-pins-json": ["tolerance", "examples/tolerance/four-pins.toml", "--samples", "5000", "--json", "-"],
    "refusal-row-study-shard": ["tolerance", "examples/tolerance/four-pins.toml", "--shard", "0/2", "--json", "-"],
    # rows: diagram
    "diagram-parts": ["diagram", "--parts", "geometries/parts/three-pins.toml", "--depth", "1"],
    "diagram-parts-json": ["diagram", "--parts", "geometries/parts/three-pins.toml", "--depth", "1", "--json", "-"],
    "diagram-parts-minus-csv": ["diagram", "--parts", "geometries/parts/three-pins.toml", "--depth", "1",
                                "--tilt-sign", "-", "--csv", "-"],
    "refusal-diagram-parts": ["diagram", "--parts", "geometries/parts/three-pins.toml", "--depth", "0.7",
                              "--tilt-sign", "-"],
    "classify-parts-json": ["classify", "--parts", "geometries/parts/three-pins.toml", "--depth", "1", "--wrench",
                            "0.5,10,30", "--json", "-"],
}


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def normalise(text, build):
    text = text.replace(os.path.abspath(build), "<build>").replace(ROOT, "<root>")
    stripped = text.strip()
    if stripped.startswith(("{", "[")):
        try:
            return json.dumps(without_timings(json.loads(stripped)), indent=1, sort_keys=True,
                              ensure_ascii=False) + "\n"
        except ValueError:
            pass
    return DURATION.sub("<duration>", text)


def record(build, name, argv):
    exe = os.path.join(os.path.abspath(build), "cli", "dualpeg")
    done = subprocess.run([exe] + argv, cwd=ROOT, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, timeout=900)
    out = done.stdout.decode("utf-8", "replace")
    err = done.stderr.decode("utf-8", "replace")
    return (f"$ dualpeg {' '.join(argv)}\nexit {done.returncode}\n--- stdout\n{normalise(out, build)}"
            f"--- stderr\n{normalise(err, build)}")


def stdout_json(text):
    """The recorded stdout's JSON value, or None for a text output."""
    body = text.split("--- stdout\n", 1)[-1].split("--- stderr\n", 1)[0].strip()
    try:
        return json.loads(body) if body.startswith(("{", "[")) else None
    except ValueError:
        return None


def numeric_changes(want, got, path="", out=None):
    """Walks two JSON values: (path, relative change) of each number that moved,
    and the paths whose structure, strings or booleans differ (a change of
    kind, not of round-off): what a reviewer reads before --update."""
    out = out if out is not None else {"moved": [], "other": []}
    if isinstance(want, dict) and isinstance(got, dict) and want.keys() == got.keys():
        for k in want:
            numeric_changes(want[k], got[k], f"{path}.{k}", out)
    elif isinstance(want, list) and isinstance(got, list) and len(want) == len(got):
        for i, (a, b) in enumerate(zip(want, got)):
            numeric_changes(a, b, f"{path}[{i}]", out)
    elif (isinstance(want, (int, float)) and isinstance(got, (int, float)) and not isinstance(want, bool)
          and not isinstance(got, bool)):
        if want != got:  # relative, but below 1e-9 (mm, N, rad) absolute: round-off-sized values
            out["moved"].append((path, abs(want - got) / max(abs(want), abs(got), 1e-9)))
    elif want != got:
        out["other"].append(path)
    return out


def explain(want, got):
    """One line on a JSON case's difference: the largest relative moves and
    the differences that are not numbers."""
    a, b = stdout_json(want), stdout_json(got)
    if a is None or b is None:
        return None
    ch = numeric_changes(a, b)
    moved = sorted(ch["moved"], key=lambda m: -m[1])
    line = f"  {len(moved)} numbers moved"
    if moved:
        line += ", the most: " + ", ".join(f"{p} by {r:.2g}" for p, r in moved[:3])
    if ch["other"]:
        line += f"; {len(ch['other'])} other differences, first {ch['other'][0]}"
    return line


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        raise SystemExit(__doc__)
    update = "--update" in sys.argv
    os.makedirs(EXPECTED, exist_ok=True)
    passed = failed = 0
    for name, argv in CASES.items():
        got = record(args[0], name, argv)
        path = os.path.join(EXPECTED, name + ".txt")
        if update:
            with open(path, "w", encoding="utf-8") as f:
                f.write(got)
            passed += 1
            continue
        want = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        if want == got:
            passed += 1
            print(f"ok     {name}")
            continue
        failed += 1
        print(f"FAILED {name}: " + ("no recorded output (run with --update)" if want is None else
                                     "differs from tests/golden/expected/" + name + ".txt"))
        if want is not None:
            summary = explain(want, got)
            if summary:
                print(summary)
            import difflib
            diff = list(difflib.unified_diff(want.split("\n"), got.split("\n"), "recorded", "now", lineterm="",
                                             n=1))
            print("\n".join(diff[:40]))
    stale = sorted(set(f[:-4] for f in os.listdir(EXPECTED) if f.endswith(".txt")) - set(CASES))
    if stale and not update:
        failed += 1
        print("FAILED recorded outputs without a case: " + ", ".join(stale))
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
