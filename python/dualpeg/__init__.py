"""dualpeg: jamming diagrams of dual peg-in-hole insertion, from Python.

The numbers come from the C++ libraries (dualpeg::model, dualpeg::solvers,
dualpeg::verify) through the extension module ``dualpeg._dualpeg``.

Frame and signs (as everywhere in dualpeg): origin O midway between the peg
tips, x right, z down (insertion), M counter-clockwise positive as drawn with x
right and z down, M = p_z*F_x - p_x*F_z.  The diagram plane is X = Fx/Fz,
Y = M/(r*Fz).

Typical use::

    import numpy as np, dualpeg
    d = dualpeg.diagram("two-point-inner")
    d.lines            # (2, 7): tilt +, tilt -; columns dualpeg.LINE_COLUMNS
    d.region.vertices  # (n, 2) in (X, Y)
    v = dualpeg.classify(d.region, np.array([[1.0, 10.0, 3.0]]))
    dualpeg.STATUS_NAMES[v["status"][0]]   # 'slide'

Errors: bad input raises ValueError, a solver failure RuntimeError, with the
library's message (the text the CLI prints after "dualpeg: ").
"""
import json as _json
import math as _math
import os as _os
import pathlib as _pathlib
import sys as _sys

from ._paths import BUILT_FOR as _BUILT_FOR, DATA_FROM_PACKAGE as _DATA_FROM_PACKAGE

try:
    import numpy as _np  # noqa: F401  (the extension needs it)
    from . import _dualpeg
except ImportError as _e:
    # Another interpreter first on PATH (pyenv, a venv) has no numpy or cannot
    # load an extension built for another version: say which one to use.
    if _os.path.realpath(_sys.executable) == _os.path.realpath(_BUILT_FOR[0]):
        raise
    raise ImportError(f"{_e}: dualpeg was built for {_BUILT_FOR[0]} (Python {_BUILT_FOR[1]}, "
                      f"with numpy); this is {_sys.executable} (Python "
                      f"{_sys.version.split()[0]}): run {_BUILT_FOR[0]}") from _e
from ._dualpeg import (LINE_COLUMNS, MODES, STATUS_NAMES, Diagram, Geometry, Region,  # noqa: F401
                       diagram, torque_scale)
from ._arguments import optional_real as _optional_real, real as _real, reals as _reals, whole as _whole
from .tolerance import tolerance  # noqa: F401  (Dask or local; runs in this process)

__all__ = ["MODES", "LINE_COLUMNS", "STATUS_NAMES", "Geometry", "Region", "Diagram", "diagram",
           "classify", "envelope", "verify", "data_dir", "sensor_to_wrench", "classify_sensor",
           "torque_scale", "tolerance", "insert", "wedging", "states"]

INF = _math.inf


def data_dir():
    """The data directory (derivations/, geometries/): $DUALPEG_DATA_DIR when
    set, else the share/dualpeg next to this package (build tree or install)."""
    env = _os.environ.get("DUALPEG_DATA_DIR")
    if env:
        return _pathlib.Path(env)
    return (_pathlib.Path(__file__).resolve().parent / _DATA_FROM_PACKAGE).resolve()


def classify(region, wrenches, tol=1e-9, out=None):
    """Classify wrenches (Fx, Fz, M) against a Region (from diagram() or envelope()).

    wrenches: an (N, 3) array (or one wrench of shape (3,)).
    Returns a dict of numpy arrays of length N: "status" (int8 codes, names in
    STATUS_NAMES: 0 slide, 1 jam, 2 boundary, 3 no-insertion-force), "x", "y"
    (NaN when Fz <= 0), "margin" (signed distance to the nearest edge, > 0
    inside; NaN when Fz <= 0 or the region is empty). The loop runs in C++
    (lib's Classifier: classify() with the region's edges precomputed).
    For one wrench of shape (3,) the scalar classify() of the lib is called
    (the CLI's --wrench path): the values are Python scalars and "status" is
    its name.
    out: the dict of a previous call on N wrenches; its arrays are written in
    place and returned (a loop over blocks of a trace then allocates nothing).
    """
    w = _dualpeg._real_array(wrenches, "wrenches")
    if w.ndim == 1:
        if w.shape != (3,):
            raise ValueError("a single wrench must be (Fx, Fz, M)")
        if out is not None:
            raise ValueError("out is for an (N, 3) array of wrenches, not a single wrench")
        return _dualpeg._classify_one(region, tuple(w), _real(tol, "tol"))
    return _dualpeg._classify_many(region, w, _real(tol, "tol"), out)


def envelope(mode, geometry=None, *, k_range, q_range=None, mu_range=None, samples=201,
             solver="nlopt", nlopt_global="direct-l", max_iterations=200, any_spacing=False):
    """Worst cases over k (and q, mu) ranges, as `dualpeg envelope` (envelope.hpp).

    k_range, q_range, mu_range: (lo, hi) tuples (math.inf allowed for ratios).
    Returns a dict: "x" and "upper_min", "upper_max", "lower_guard" (arrays over
    the samples) with "<name>_at" dicts of "k", "q", "mu" arrays;
    "guaranteed_region" (a Region), "outer_area", "worst_case", "x_range".
    """
    return _dualpeg._envelope(mode, geometry, _reals(k_range, 2, "k_range"),
                              None if q_range is None else _reals(q_range, 2, "q_range"),
                              None if mu_range is None else _reals(mu_range, 2, "mu_range"),
                              _whole(samples, "samples"), solver, nlopt_global,
                              _whole(max_iterations, "max_iterations"), any_spacing)


def verify(derivations=None, *, samples=10000, threads=1, full=False):
    """Check the paper's derivation step by step (as `dualpeg verify --json -`).

    Returns the steps as a list of dicts (id, verdict, …), or with full=True the
    whole report {"steps", "numeric", "summary"}. derivations: a directory of
    derivation files (default: the bundled ones, data_dir()/derivations).
    """
    path = _pathlib.Path(derivations) if derivations is not None else data_dir() / "derivations"
    report = _json.loads(_dualpeg._verify_json(str(path), _whole(samples, "samples"),
                                               _whole(threads, "threads")))
    return report if full else report["steps"]


def sensor_to_wrench(samples, *, x_axis="+x", z_axis="+z", rotation_deg=0.0, offset=None,
                     origin=None, reports="on-tool", mass=0.0,
                     center_of_mass=(0.0, 0.0, 0.0), gravity=(0.0, 0.0, 1.0),
                     torque_unit="N*m", length_unit="mm", bias=None, bias_samples=0):
    """6-axis sensor samples -> the diagram's wrenches (Fx, Fz, M) at O (sensor.hpp).

    samples: (N, 6) array of (Fx, Fy, Fz, Tx, Ty, Tz) in the sensor frame,
    forces in N, torques in torque_unit. x_axis, z_axis: the sensor axes along
    the diagram's +x and the pegs' axis +z (down), e.g. "+x", "-z";
    rotation_deg: the sensor's turn about the pegs' axis; offset: the sensor's
    origin is this far ABOVE the tips' midpoint on the pegs' axis (same as
    origin=(0, 0, -offset)); origin: p_OS in the pegs' frame, length_unit
    (default the tips' midpoint; give offset or origin, not both);
    reports: "on-tool" or "by-tool"; mass (kg), center_of_mass (pegs' frame),
    gravity (direction in the pegs' frame): the tool's weight; bias: six values
    subtracted first, or bias_samples=N: the mean of the first N samples.
    Returns {"wrench": (N, 3), "dropped": (N, 3) of (Fy, Mx, Mz) at O, "bias"}.
    Lengths and the resulting M are in length_unit (N*length_unit).
    """
    model = _dualpeg._sensor_model(x_axis, z_axis, _real(rotation_deg, "rotation_deg"),
                                   _optional_real(offset, "offset"),
                                   None if origin is None else _reals(origin, 3, "origin"),
                                   reports, _real(mass, "mass"),
                                   _reals(center_of_mass, 3, "center_of_mass"),
                                   _reals(gravity, 3, "gravity"),
                                   torque_scale(torque_unit, length_unit),
                                   None if bias is None else _reals(bias, 6, "bias"))
    return _dualpeg._sensor_to_wrench(_dualpeg._real_array(samples, "samples"), model,
                                      _whole(bias_samples, "bias_samples"))


def classify_sensor(region, samples, tol=1e-9, **sensor_options):
    """sensor_to_wrench(samples, **sensor_options) then classify(region, ...).

    Returns the classify() dict plus "wrench" and "dropped"."""
    s = sensor_to_wrench(samples, **sensor_options)
    out = dict(classify(region, s["wrench"], tol))
    out["wrench"], out["dropped"] = s["wrench"], s["dropped"]
    return out


def insert(geometry=None, *, compliance, depth_max, D=None, R1=None, R2=None, error=(0.0, 0.0),
           chamfer=0.0, chamfer_angle=45.0, steps=200):
    """Quasi-static insertion through a compliant support, as `dualpeg insert --json -`.

    geometry: the pegs (a Geometry; its l is not used) or None for the bundled
    two-point-inner parts; D (both holes' diameter) or R1 and R2: the holes;
    compliance: (kx, ktheta, lc); error: (eps0, theta0 in rad); chamfer: width
    at every mouth, chamfer_angle in degrees from the hole axis; depth_max: the
    tips' nominal depth at the last of `steps` steps.
    Returns the CLI's JSON object as a dict: "steps" (pose, state, forces,
    wrench, diagram point of every step), "summary" ("outcome": inserted,
    jammed or wedged; "depth", "peak_fz", "phases", "reason"), "input".
    ValueError for bad input (the CLI's message, keywords for flags),
    RuntimeError when the solver finds no checked equilibrium.
    """
    return _json.loads(_dualpeg._insert_json(
        geometry, _optional_real(D, "D"), _optional_real(R1, "R1"), _optional_real(R2, "R2"),
        _reals(compliance, 3, "compliance"), _reals(error, 2, "error"),
        _real(depth_max, "depth_max"), _real(chamfer, "chamfer"),
        _real(chamfer_angle, "chamfer_angle"), _whole(steps, "steps")))


def wedging(contacts, geometry=None):
    """Can a contact set wedge at a geometry, as `dualpeg wedge --contacts FILE --json -`.

    contacts: a contact-set file in the format of `dualpeg derive` (TOML;
    examples/contacts/); geometry: a Geometry, or None for the bundled
    one-point geometry (the CLI's default). Returns the CLI's JSON object as a
    dict: "possible", "reason", "witness" (normal and tangential force of each
    contact, normal forces summing to 1), "contacts" (evaluated positions and
    normals), "geometry", "ties_ignored". ValueError for a bad file or an
    expression without a value at the geometry (the CLI's message).
    """
    return _json.loads(_dualpeg._wedge_json(str(contacts), geometry))


def states(geometry=None, *, D=None, R1=None, R2=None, depth=None, tilt=None, depth_range=None,
           samples=200):
    """Which contact state real parts reach, and can it wedge, as `dualpeg states --json -`.

    geometry: the pegs (a Geometry; its l is replaced by the depth) or None for
    the bundled two-point-outer parts; D or R1 and R2: the holes (required).
    Either depth (with tilt: also the fit interval there and where pegs at
    that tilt get stuck) or depth_range=(A, B) with `samples` depths.
    Returns the CLI's JSON object as a dict: "geometry", and "depth", "tilts"
    (per tilt sign: theta_max, offset, active sites, mode, name, line,
    wedging), "wedging_onsets", "fit", "forming"; or "depth_range", "samples".
    """
    return _json.loads(_dualpeg._states_json(
        geometry, _optional_real(D, "D"), _optional_real(R1, "R1"), _optional_real(R2, "R2"),
        _optional_real(depth, "depth"), _optional_real(tilt, "tilt"),
        None if depth_range is None else _reals(depth_range, 2, "depth_range"),
        _whole(samples, "samples")))
