#!/usr/bin/python3
"""Prints the results table of benchmarks/run.sh (medians against the targets of
issue 6) from benchmarks/results/*.json and writes it to results/summary.md."""
import json
import os
import platform
import statistics
import subprocess
import sys

out = sys.argv[1]


def load(name):
    with open(os.path.join(out, name)) as fh:
        return json.load(fh)


def medians(bench):
    """run_name -> the median aggregate (Google Benchmark JSON); with a single
    repetition (no aggregates), the run itself."""
    out = {b["run_name"]: b for b in bench["benchmarks"]
           if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"}
    for b in bench["benchmarks"]:
        if b.get("run_type") == "iteration":
            out.setdefault(b["run_name"], b)
    return out


def seconds(b):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    return b["real_time"] * scale


def fmt_t(s):
    if s < 1e-6:
        return f"{s * 1e9:.1f} ns"
    if s < 1e-3:
        return f"{s * 1e6:.1f} µs"
    if s < 1:
        return f"{s * 1e3:.1f} ms"
    return f"{s:.2f} s"


def span(vals):
    lo, hi = min(vals), max(vals)
    return fmt_t(lo) if abs(hi - lo) < 1e-12 else f"{fmt_t(lo)} – {fmt_t(hi)}"


def verdict(value, target):
    return "yes" if value <= target else "**no**"


rows = []  # (what, median, target, met)
model = medians(load("bench_model.json"))
env = medians(load("bench_envelope.json"))
ver = medians(load("bench_verify.json"))
sym = load("symbolic.json")


def pick(table, prefix):
    return {k: v for k, v in table.items() if k == prefix or k.startswith(prefix + "/")}


cls = [seconds(b) for b in pick(model, "classify_wrench").values()]
rows.append(("wrench classification, per wrench (6 modes)", span(cls), "≤ 50 ns",
             verdict(max(cls), 50e-9)))
cf = [seconds(b) for b in pick(model, "closed_form_line").values()]
rows.append(("paper's closed-form line, per evaluation (5 modes)", span(cf), "—", ""))
ml = [seconds(b) for b in pick(model, "model_line").values()]
rows.append(("numeric model line, per evaluation (5 modes)", span(ml), "≤ 100 ns",
             verdict(max(ml), 100e-9)))
mg = [seconds(b) for b in pick(model, "mode_line_from_geometry").values()]
rows.append(("model line from geometry (contacts placed each call)", span(mg), "—", ""))

for name, b in sorted(pick(env, "envelope_reference").items()):
    rows.append((f"envelope 1001 samples: {b['label']}", fmt_t(seconds(b)), "—",
                 f"max dev {b['max_dev']:.1e}"))
for name, b in sorted(pick(env, "envelope_solver").items()):
    ipopt = "ipopt" in b["label"]
    target = 1.0 if ipopt else 0.05
    rows.append((f"envelope 1001 samples: {b['label']}", fmt_t(seconds(b)),
                 "≤ 1 s" if ipopt else "≤ 50 ms",
                 f"{verdict(seconds(b), target)}, max dev {b['max_dev']:.1e}"))

cpp_cold = statistics.median(r["load_s"] + r["check_s"] for r in sym["cpp_runs"])
cpp_check = statistics.median(r["check_s"] for r in sym["cpp_runs"])
sy_cold = statistics.median(r["load_s"] + r["check_s"] for r in sym["sympy_runs"])
sy_check = statistics.median(r["check_s"] for r in sym["sympy_runs"])
steps = sym["cpp_runs"][0]["steps"]
same = min(r.get("same_verdicts", 0) for r in sym["sympy_runs"])  # in every run
warm = seconds(pick(ver, "symbolic_load_and_check")["symbolic_load_and_check"])
rows.append((f"symbolic check, C++/GiNaC, {steps} steps, cold (read + check)", fmt_t(cpp_cold),
             "≤ 1 s", verdict(cpp_cold, 1.0)))
rows.append(("symbolic check, C++/GiNaC, warm in-process (read + check)", fmt_t(warm), "—", ""))
rows.append((f"symbolic check, SymPy {sym['sympy_runs'][0]['sympy']}, cold (read + check)",
             fmt_t(sy_cold), "—", f"same verdicts: {same}/{steps}"))
ratio = sy_cold / cpp_cold
rows.append(("SymPy / C++ full check with slip search (cold, read + check; check only)",
             f"{ratio:.1f}× ; {sy_check / cpp_check:.1f}×", "—", "C++ does more work"))
if sym.get("cpp_verdicts_only_runs"):
    v_cold = statistics.median(r["load_s"] + r["check_s"] for r in sym["cpp_verdicts_only_runs"])
    v_check = statistics.median(r["check_s"] for r in sym["cpp_verdicts_only_runs"])
    rows.append(("symbolic check, C++/GiNaC, verdicts only (the SymPy port's work), cold",
                 fmt_t(v_cold), "—", ""))
    same_work = sy_cold / v_cold
    rows.append(("SymPy / C++ on the same work (cold, read + check; check only)",
                 f"{same_work:.1f}× ; {sy_check / v_check:.1f}×", "≥ 10×",
                 "yes" if same_work >= 10 else "**no**"))

for name, b in sorted(pick(ver, "numeric_cross_check").items()):
    th = int(b["threads"])
    rows.append((f"numeric cross-check, 10^6 geometries × 6 sections, {th} thread(s)",
                 fmt_t(seconds(b)), "≤ 2 s" if th == 2 else "—",
                 verdict(seconds(b), 2.0) if th == 2 else ""))


def growth(table, prefix, unit):
    pts = sorted((int(k.split("/")[1]), seconds(b)) for k, b in pick(table, prefix).items())
    return ", ".join(f"{n}: {fmt_t(s)}" for n, s in pts)


rows.append(("envelope time vs samples, NLopt", growth(env, "envelope_samples_nlopt", ""), "", ""))
rows.append(("envelope time vs samples, Ipopt",
             growth({k.replace("/iterations:2", ""): v for k, v in env.items()},
                    "envelope_samples_ipopt", ""), "", ""))
rows.append(("model time vs contacts", growth(model, "model_contacts", ""), "", ""))

cpu = next((l.split(":", 1)[1].strip() for l in subprocess.run(
    ["lscpu"], capture_output=True, text=True).stdout.splitlines()
    if l.startswith("Model name")), platform.processor())
ctx = load("bench_model.json")["context"]
lines = [f"Machine: {cpu}, {ctx['num_cpus']} CPUs; load average at the end "
         f"{open('/proc/loadavg').read().split()[0]}; medians of the repetitions; "
         f"{ctx['date']}.", "",
         "| measurement | median | target | met / accuracy |", "|---|---|---|---|"]
lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
text = "\n".join(lines) + "\n"
with open(os.path.join(out, "summary.md"), "w") as fh:
    fh.write(text)
print(text)
