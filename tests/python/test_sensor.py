"""sensor_to_wrench(): hand-built readings in a known pose come back; equals the CLI's
`classify --sensor` on the same log; bad options raise ValueError."""
import math

import numpy as np
import pytest

import dualpeg
from conftest import run_cli


def rot_z(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def readings(R, p_os, F, T_O, torque_per_mm=1e-3):
    """Inverse transform, written here: what a sensor with axes R (columns = sensor
    axes in the pegs' frame) at p_OS reads for forces F (N, through S) and torques
    T_O about O (N*mm), torques reported in N*m."""
    t_s = T_O - np.cross(p_os, F)
    return np.hstack([F @ R, (t_s @ R) * torque_per_mm])


def test_hand_built_pose_round_trip():
    # sensor +z UP the pegs, its +x along the diagram's x turned 45 degrees about the
    # pegs' axis; origin 2 mm right of and 150 mm above O.
    # Axes in P: x_S = Rz(45) x, z_S = -z, y_S = z_S x x_S.
    x_s = rot_z(math.pi / 4) @ np.array([1.0, 0, 0])
    z_s = np.array([0, 0, -1.0])
    R = np.column_stack([x_s, np.cross(z_s, x_s), z_s])
    p_os = np.array([2.0, 0, -150])
    rng = np.random.default_rng(3)
    F = rng.uniform(-40, 40, (1000, 3))
    T = rng.uniform(-3000, 3000, (1000, 3))
    s = dualpeg.sensor_to_wrench(readings(R, p_os, F, T), x_axis="+x", z_axis="-z", rotation_deg=45,
                                 origin=p_os, torque_unit="N*m", length_unit="mm")
    np.testing.assert_allclose(s["wrench"], np.column_stack([F[:, 0], F[:, 2], T[:, 1]]), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(s["dropped"], np.column_stack([F[:, 1], T[:, 0], T[:, 2]]), rtol=1e-12, atol=1e-9)


def test_bias_samples_and_classify_sensor():
    bias = np.array([0.4, 0.1, -1.0, 0.02, -0.01, 0.005])
    R = np.eye(3)
    F = np.array([[0.5, 0, 10], [1, 0, 12], [-40, 0, 10]])
    T = np.array([[0, 30, 0], [0, -20, 0], [0, 0, 0]])
    samples = np.vstack([np.tile(bias, (4, 1)), readings(R, np.zeros(3), F, T) + bias])
    d = dualpeg.diagram("two-point-inner")
    v = dualpeg.classify_sensor(d.region, samples, bias_samples=4)
    np.testing.assert_allclose(v["wrench"][4:], np.column_stack([F[:, 0], F[:, 2], T[:, 1]]), atol=1e-12)
    assert np.all(np.abs(v["wrench"][:4]) < 1e-15)  # the bias rows themselves come out as zero
    direct = dualpeg.classify(d.region, np.column_stack([F[:, 0], F[:, 2], T[:, 1]]))
    np.testing.assert_array_equal(v["status"][4:], direct["status"])


def test_equals_cli_sensor(tmp_path):
    rng = np.random.default_rng(9)
    raw = np.column_stack([rng.uniform(-5, 5, 200), rng.uniform(-1, 1, 200), rng.uniform(5, 30, 200),
                           rng.uniform(-0.5, 0.5, (200, 3))])
    path = tmp_path / "log.csv"
    np.savetxt(path, np.column_stack([np.arange(200) * 1e-3, raw]), delimiter=",", fmt="%.17g",
               header="t,force_x,force_y,force_z,torque_x,torque_y,torque_z", comments="")
    opts = dict(rotation_deg=-20, offset=95, mass=0.8, center_of_mass=(0, 0, -40),
                gravity=(0.1, 0, 1), torque_unit="N*m", length_unit="mm")
    out = run_cli("classify", "--mode", "three-point-outer", "--sensor", path,
                  "--sensor-columns", "force_x,force_y,force_z,torque_x,torque_y,torque_z",
                  "--sensor-time-column", "t", "--sensor-rotation", -20, "--sensor-offset", 95,
                  "--tool-mass", 0.8, "--tool-com", "0,0,-40", "--gravity", "0.1,0,1").stdout.splitlines()
    assert out[0] == "line,time,fx,fz,m,fy,mx,mz,x,y,status,margin" and len(out) == 201
    rows = [r.split(",") for r in out[1:]]
    cli = np.array([[float(x) for x in r[2:8]] for r in rows])
    s = dualpeg.sensor_to_wrench(raw, **opts)
    np.testing.assert_allclose(np.hstack([s["wrench"], s["dropped"]]), cli, rtol=1e-9, atol=1e-9)
    v = dualpeg.classify(dualpeg.diagram("three-point-outer").region, s["wrench"])
    assert [r[10] for r in rows] == [dualpeg.STATUS_NAMES[c] for c in v["status"]]


def test_bad_sensor_options():
    s = np.zeros((2, 6))
    with pytest.raises(ValueError, match="different sensor axes"):
        dualpeg.sensor_to_wrench(s, x_axis="-z", z_axis="+z")
    with pytest.raises(ValueError, match="x_axis"):
        dualpeg.sensor_to_wrench(s, x_axis="up")
    with pytest.raises(ValueError, match="torque_unit must be"):
        dualpeg.sensor_to_wrench(s, torque_unit="lbf*in")
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        dualpeg.sensor_to_wrench(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="bias_samples = 5"):
        dualpeg.sensor_to_wrench(s, bias_samples=5)
    with pytest.raises(ValueError, match="samples row 1"):
        dualpeg.sensor_to_wrench(np.array([[0, 0, 1, 0, 0, 0], [0, 0, np.inf, 0, 0, 0]]))
