#!/usr/bin/env python3
"""Draw a jamming diagram with matplotlib and classify a logged wrench trace.

    PYTHONPATH=build/python python3 examples/python/diagram_and_trace.py [OUT.png]

1. The two-point inner diagram of the default geometry (10 mm pegs, 30 mm pitch,
   l = 5 mm, mu = 0.2): both tilts' sliding lines and the slide region.
2. The synthetic F/T log examples/sensor/insertion.csv (sensor 120 mm above the
   tips, its -y axis along the diagram's x, N and N*m, the first 100 samples
   hanging free = the bias) moved to O and classified; every sample drawn at its
   (X, Y), coloured by verdict.
Writes OUT.png (default diagram_and_trace.png) with the Agg backend (no display).
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dualpeg  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
LOG = HERE.parent / "sensor" / "insertion.csv"
SENSOR = dict(x_axis="-y", z_axis="+z", offset=120, torque_unit="N*m", length_unit="mm")
BIAS_SAMPLES = 100


def main(out="diagram_and_trace.png"):
    d = dualpeg.diagram("two-point-inner")
    log = np.genfromtxt(LOG, delimiter=",", names=True)
    samples = np.column_stack([log[c] for c in ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")])
    v = dualpeg.classify_sensor(d.region, samples, bias_samples=BIAS_SAMPLES, **SENSOR)
    status = v["status"][BIAS_SAMPLES:]
    x, y = v["x"][BIAS_SAMPLES:], v["y"][BIAS_SAMPLES:]

    fig, ax = plt.subplots(figsize=(7, 5))
    poly = d.region.vertices
    ax.fill(poly[:, 0], poly[:, 1], color="#cfe8cf", label="slide region")
    col = {c: i for i, c in enumerate(dualpeg.LINE_COLUMNS)}
    for line, tilt in zip(d.lines, "+-"):
        xs = np.array([line[col["x_min"]], line[col["x_max"]]])
        ax.plot(xs, line[col["slope"]] * xs + line[col["intercept"]], lw=2, label=f"tilt {tilt}")
    colours = {"slide": "tab:green", "jam": "tab:red", "boundary": "tab:orange"}
    for name, c in colours.items():
        sel = status == dualpeg.STATUS_NAMES.index(name)
        if sel.any():
            ax.scatter(x[sel], y[sel], s=6, color=c, label=f"{name} ({sel.sum()})")
    ax.set_xlabel("X = Fx/Fz")
    ax.set_ylabel("Y = M/(r Fz)")
    ax.set_title("two-point inner, default geometry: a logged insertion")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)

    names = [dualpeg.STATUS_NAMES[s] for s in status]
    first_jam = next((i for i, n in enumerate(names) if n == "jam"), None)
    print(f"{len(names)} samples after the bias: " +
          ", ".join(f"{n} {names.count(n)}" for n in ("slide", "jam", "boundary", "no-insertion-force")))
    if first_jam is not None:
        row = BIAS_SAMPLES + first_jam
        print(f"first jam at t = {log['time'][row]:.3f} s: (Fx, Fz, M) = "
              f"({v['wrench'][row, 0]:.3f} N, {v['wrench'][row, 1]:.3f} N, {v['wrench'][row, 2]:.1f} N*mm), "
              f"margin {v['margin'][row]:+.3f}")
    print(f"largest dropped out-of-plane parts: |Fy| {np.abs(v['dropped'][:, 0]).max():.3f} N, "
          f"|Mx| {np.abs(v['dropped'][:, 1]).max():.1f} N*mm, |Mz| {np.abs(v['dropped'][:, 2]).max():.1f} N*mm")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
