#!/usr/bin/env python3
"""Writes examples/sensor/insertion.csv: a synthetic 6-axis F/T log of a dual-peg
insertion (the default two-point-inner geometry: 10 mm pegs, 30 mm pitch).

The sensor (N and N*m, as most F/T loggers write) sits on the pegs' axis 120 mm
above the tips' midpoint; its z axis points down the pegs (the insertion
direction) and its -y axis along the diagram's x. In the pegs' frame P (x right,
y out of the drawing, z down): y_S = (-1, 0, 0), z_S = (0, 0, 1), and
x_S = y_S x z_S = (0, 1, 0).
The first 0.1 s the tool hangs free (the bias: offsets plus the tool's weight),
then the robot pushes the pegs in with a slowly growing moment: the trace starts
inside the slide region and leaves it (jams) near the end.

    dualpeg classify --mode two-point-inner --sensor examples/sensor/insertion.csv \
        --sensor-x -y --sensor-z +z --sensor-offset 120 --bias-samples 100

No randomness beyond a fixed seed: the file is reproducible.
"""
import pathlib

import numpy as np

RATE = 1000  # Hz
R_PS = np.column_stack([[0, 1, 0], [-1, 0, 0], [0, 0, 1]]).astype(float)  # columns: sensor axes in P
P_OS = np.array([0.0, 0.0, -120.0])  # mm
OFFSET = np.array([0.8, -0.4, 3.1, 0.012, -0.007, 0.004])  # the sensor's own zero offset (N, N*m)
WEIGHT = 0.65 * 9.80665  # N: a 0.65 kg gripper, centre of mass on the axis


def reading(F_applied, T_applied):
    """What the sensor reads (on-tool convention, N and N*m) when the wrench applied
    to the pegs is F_applied (N) and T_applied (N*mm, about O), both in P.
    The tool is in equilibrium: sensor wrench + weight + contact = 0, and the
    applied wrench is sensor wrench + weight, so the sensor carries
    F_applied - W (W = the weight, +z, acting on the axis: no torque about O).
    Its torque about its own origin is T_O - p_OS x F. Plus its zero offset."""
    F = F_applied - np.array([0.0, 0.0, WEIGHT])
    T_s = T_applied - np.cross(P_OS, F)
    return np.hstack([F @ R_PS, (T_s @ R_PS) / 1000.0]) + OFFSET


def applied(ti):
    """The wrench on the pegs at time ti: nothing while hanging free (t < 0.1 s),
    then a push growing to 20 N with a slowly growing moment."""
    if ti < 0.1:
        return np.zeros(3), np.zeros(3)
    u = (ti - 0.1) / 0.5
    F = np.array([FX0 + FX1 * u, 0.05, 4 + 16 * u])        # N
    T = np.array([0.3, M0 + M1 * u ** 2, -0.2])            # N*mm about O
    return F, T


FX0, FX1, M0, M1 = 0.6, 1.5, 10.0, 260.0


def main():
    rng = np.random.default_rng(2026)
    t = np.arange(0, 0.6, 1 / RATE)
    noise_sd = [0.02, 0.02, 0.03, 0.0005, 0.0005, 0.0005]
    rows = [np.hstack([ti, reading(*applied(ti)) + rng.normal(0, noise_sd)]) for ti in t]
    out = pathlib.Path(__file__).with_name("insertion.csv")
    np.savetxt(out, np.array(rows), delimiter=",", fmt=["%.3f"] + ["%.5f"] * 6,
               header="time,Fx,Fy,Fz,Tx,Ty,Tz", comments="")
    print(f"wrote {out} ({len(rows)} samples)")


if __name__ == "__main__":
    main()
