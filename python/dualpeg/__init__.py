"""dualpeg: jamming diagrams of dual peg-in-hole insertion, from Python.

The numbers come from the C++ libraries (dualpeg::model, dualpeg::solvers,
dualpeg::verify) through the extension module ``dualpeg._dualpeg``; each call
gives what the matching ``dualpeg`` subcommand gives (its ``--json`` output as a
dict, or numpy arrays).

Frame and signs (as everywhere in dualpeg): origin O midway between the peg
tips, x right, z down (insertion), M counter-clockwise positive as drawn with x
right and z down, M = p_z*F_x - p_x*F_z.  The diagram plane is X = Fx/Fz,
Y = M/(r*Fz).

Errors: bad input raises ValueError, a solver failure RuntimeError, with the
library's message (the text the CLI prints after "dualpeg: ", naming the
keyword where the CLI names its flag: ``box_points`` for ``--box-points``).

Examples
--------
>>> import numpy as np, dualpeg
>>> d = dualpeg.diagram("two-point-inner")
>>> d.lines.shape                  # tilt +, tilt -; columns dualpeg.LINE_COLUMNS
(2, 7)
>>> v = dualpeg.classify(d.region, np.array([[1.0, 10.0, 3.0]]))
>>> dualpeg.STATUS_NAMES[v["status"][0]]
'slide'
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
                       torque_scale)
from ._arguments import (optional_real as _optional_real, path as _path, real as _real,  # noqa: F401
                         reals as _reals, whole as _whole)
from .tolerance import tolerance  # noqa: F401  (Dask or local; runs in this process)

__all__ = ["MODES", "LINE_COLUMNS", "STATUS_NAMES", "Geometry", "Region", "Diagram", "diagram",
           "classify", "envelope", "verify", "data_dir", "sensor_to_wrench", "classify_sensor",
           "torque_scale", "tolerance", "insert", "design", "wedging", "states"]

INF = _math.inf


def data_dir():
    """The data directory that holds derivations/ and geometries/.

    Returns
    -------
    pathlib.Path
        ``$DUALPEG_DATA_DIR`` when it is set, else the ``share/dualpeg`` next to
        this package (in the build tree or an install). It is returned
        whether or not it exists: this function raises nothing.

    Examples
    --------
    >>> import dualpeg
    >>> (dualpeg.data_dir() / "geometries").is_dir()
    True
    """
    env = _os.environ.get("DUALPEG_DATA_DIR")
    if env:
        return _pathlib.Path(env)
    return (_pathlib.Path(__file__).resolve().parent / _DATA_FROM_PACKAGE).resolve()


def classify(region, wrenches, tol=1e-9, out=None):
    """Classify wrenches (Fx, Fz, M) against a slide region, as ``dualpeg classify``.

    The loop runs in C++ (lib's Classifier: the region's edges precomputed, one
    square root per wrench, the GIL released).

    Parameters
    ----------
    region : Region
        The slide region, from ``diagram(...).region`` or an envelope's
        ``"guaranteed_region"``.
    wrenches : array_like, shape (N, 3) or (3,)
        Rows (Fx, Fz, M) at O, in N and N*mm. One wrench of shape (3,) is
        judged by lib's scalar classify() (the CLI's ``--wrench`` path).
    tol : float, optional
        Within this distance of an edge the verdict is ``boundary``
        (default 1e-9, >= 0).
    out : dict, optional
        The dict of a previous call on N wrenches: its arrays are written in
        place and returned, so a loop over blocks of a trace allocates nothing.

    Returns
    -------
    dict
        For (N, 3): numpy arrays of length N: ``"status"`` (int8 codes, names in
        STATUS_NAMES: 0 slide, 1 jam, 2 boundary, 3 no-insertion-force), ``"x"``,
        ``"y"`` (NaN when Fz <= 0) and ``"margin"`` (signed distance to the
        nearest edge, > 0 inside; NaN when Fz <= 0 or the region is empty).
        For (3,): the same keys as Python scalars, ``"status"`` its name.

    Raises
    ------
    ValueError
        A wrench that is not finite, an array of the wrong shape or type (a
        complex array is refused, not cast), a negative tolerance, ``out`` of
        another length or with a single wrench.

    Examples
    --------
    >>> import numpy as np, dualpeg
    >>> region = dualpeg.diagram("two-point-inner").region
    >>> v = dualpeg.classify(region, np.array([[1.0, 10.0, 3.0], [0.0, 10.0, 300.0]]))
    >>> [dualpeg.STATUS_NAMES[s] for s in v["status"]]
    ['slide', 'jam']
    >>> dualpeg.classify(region, [1.0, 10.0, 3.0])["status"]
    'slide'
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
             solver="nlopt", nlopt_global="direct-l", max_iterations=200, any_spacing=False, parts=None,
             depth=None):
    """Worst cases over ranges of k (and q, mu), as ``dualpeg envelope`` (envelope.hpp).

    Parameters
    ----------
    mode : str
        ``"three-point-outer"``, ``"three-point-inner"`` or ``"four-point"``
        (the modes with a force ratio).
    geometry : Geometry, optional
        The pegs and holes; default the bundled geometry of the mode. Not
        with ``parts``.
    parts : str or path-like, optional
        A parts file of two pegs (as ``dualpeg envelope --parts FILE --depth
        L``): r1, r2, Sp = x2 - x1, Sh = X2 - X1 and mu, the wrench at the
        tips' midpoint; with ``depth``, the paper's l.
    depth : float, optional
        With ``parts``: the depth l (> 0).
    k_range, q_range, mu_range : tuple of two floats
        (lo, hi) of the force ratios (``math.inf`` allowed) and the friction;
        ``q_range`` only for four-point contact; without ``mu_range`` mu is
        the geometry's.
    samples : int, optional
        Points along X (default 201).
    solver : {"nlopt", "ipopt", "both"}, optional
        The optimiser (default "nlopt").
    nlopt_global : {"direct-l", "mlsl"}, optional
        NLopt's global stage on the first X.
    max_iterations : int, optional
        The optimisers' iteration limit; reaching it is a solver failure.
    any_spacing : bool, optional
        Analyse the mode even when Sp, Sh violate its condition.

    Returns
    -------
    dict
        ``"x"`` and ``"upper_min"``, ``"upper_max"``, ``"lower_guard"`` (arrays
        over the samples) with ``"<name>_at"`` dicts of ``"k"``, ``"q"``,
        ``"mu"`` arrays; ``"guaranteed_region"`` (a Region), ``"outer_area"``,
        ``"worst_case"``, ``"x_range"``, ``"mode"``, ``"geometry"``.

    Raises
    ------
    ValueError
        An inverted, negative or NaN range, mu <= 0, a mode without a force
        ratio, an unknown solver.
    RuntimeError
        An optimiser that does not converge or fails its optimality check.

    Examples
    --------
    >>> import dualpeg
    >>> e = dualpeg.envelope("three-point-outer", k_range=(0.5, 3), samples=11)
    >>> e["worst_case"]["k"], round(e["guaranteed_region"].area, 6)
    (3.0, 65.0)
    """
    if parts is not None:
        if geometry is not None:
            raise ValueError("parts holds the pegs, the holes and mu: give it without geometry")
        if depth is None:
            raise ValueError("parts needs depth")
        geometry = _dualpeg._pair_geometry(_path(parts, "parts"), _real(depth, "depth"))
    elif depth is not None:
        raise ValueError("depth goes with parts (a geometry has its l)")
    return _dualpeg._envelope(mode, geometry, _reals(k_range, 2, "k_range"),
                              None if q_range is None else _reals(q_range, 2, "q_range"),
                              None if mu_range is None else _reals(mu_range, 2, "mu_range"),
                              _whole(samples, "samples"), solver, nlopt_global,
                              _whole(max_iterations, "max_iterations"), any_spacing)


def verify(derivations=None, *, samples=10000, threads=1, full=False):
    """Check the paper's derivation step by step, as ``dualpeg verify --json -``.

    Parameters
    ----------
    derivations : str or path-like, optional
        A folder of derivation files (a manifest ``paper.toml`` and one file
        of steps per section); default the bundled paper,
        ``data_dir() / "derivations"``.
    samples : int, optional
        Random geometries of the numeric cross-check (default 10000).
    threads : int, optional
        Threads of the numeric cross-check (the report is the same for any).
    full : bool, optional
        Return the whole report instead of the steps.

    Returns
    -------
    list of dict or dict
        The steps (``"id"``, ``"holds"``, ``"kind"``, ``"what"``,
        ``"derived"`` …), or with ``full=True`` the whole report
        ``{"steps", "numeric", "summary"}``.

    Raises
    ------
    ValueError
        A folder that is not a derivation folder or a malformed file (the
        message names the file and line).

    Examples
    --------
    >>> import dualpeg
    >>> steps = dualpeg.verify(samples=100)
    >>> len(steps), sum(not s["holds"] for s in steps)
    (134, 13)
    """
    path = _pathlib.Path(derivations) if derivations is not None else data_dir() / "derivations"
    report = _json.loads(_dualpeg._verify_json(str(path), _whole(samples, "samples"),
                                               _whole(threads, "threads")))
    return report if full else report["steps"]


def sensor_to_wrench(samples, *, x_axis="+x", z_axis="+z", rotation_deg=0.0, offset=None,
                     origin=None, reports="on-tool", mass=0.0,
                     center_of_mass=(0.0, 0.0, 0.0), gravity=(0.0, 0.0, 1.0),
                     torque_unit="N*m", length_unit="mm", bias=None, bias_samples=0):
    """6-axis sensor samples to the diagram's wrenches (Fx, Fz, M) at O (sensor.hpp).

    Parameters
    ----------
    samples : array_like, shape (N, 6)
        Rows (Fx, Fy, Fz, Tx, Ty, Tz) in the sensor frame: forces in N,
        torques in ``torque_unit``.
    x_axis, z_axis : str, optional
        The sensor axes (with sign, e.g. ``"+x"``, ``"-y"``) along the
        diagram's +x and along the pegs' axis +z (down, insertion).
    rotation_deg : float, optional
        The sensor turned about the pegs' axis, in degrees.
    offset : float, optional
        The sensor origin this far above the tips' midpoint on the pegs' axis
        (the same as ``origin=(0, 0, -offset)``).
    origin : tuple of three floats, optional
        The sensor origin p_OS in the pegs' frame, in ``length_unit``
        (default O). Give ``offset`` or ``origin``, not both.
    reports : {"on-tool", "by-tool"}, optional
        Whether the sensor reports the wrench on the tool or by it.
    mass, center_of_mass, gravity : optional
        The tool's weight: mass in kg, its centre of mass and the direction
        of gravity in the pegs' frame.
    torque_unit : {"N*m", "N*mm"}, optional
    length_unit : {"mm", "m"}, optional
        The unit of the geometry, the offsets and the resulting M.
    bias : sequence of six floats, optional
        Subtracted from every sample first.
    bias_samples : int, optional
        Instead of ``bias``: the mean of the first N samples.

    Returns
    -------
    dict
        ``"wrench"`` (N, 3) of (Fx, Fz, M) at O, ``"dropped"`` (N, 3) of the
        out-of-plane parts (Fy, Mx, Mz) at O, and the ``"bias"`` used.

    Raises
    ------
    ValueError
        An unknown axis or unit, axes that are not perpendicular, ``offset``
        with ``origin``, a sample that is not finite, a bias of the wrong
        length, more bias samples than samples.

    Examples
    --------
    >>> import numpy as np, dualpeg
    >>> s = dualpeg.sensor_to_wrench(np.array([[0.0, 0.0, 10.0, 0.0, 0.003, 0.0]]), offset=100)
    >>> s["wrench"].tolist()           # Ty = 0.003 N*m = 3 N*mm; no Fx, so M at O is 3
    [[0.0, 10.0, 3.0]]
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
    """Sensor samples classified: ``sensor_to_wrench`` then ``classify``.

    Parameters
    ----------
    region : Region
        The slide region, as for ``classify``.
    samples : array_like, shape (N, 6)
        The sensor's rows, as for ``sensor_to_wrench``.
    tol : float, optional
        The boundary tolerance of ``classify``.
    **sensor_options
        The keywords of ``sensor_to_wrench`` (axes, offset, units, bias …).

    Returns
    -------
    dict
        ``classify``'s dict plus ``"wrench"`` and ``"dropped"``.

    Raises
    ------
    ValueError
        Bad input to either step (the message names the keyword).

    Examples
    --------
    >>> import numpy as np, dualpeg
    >>> region = dualpeg.diagram("two-point-inner").region
    >>> v = dualpeg.classify_sensor(region, np.array([[0.0, 0.0, 10.0, 0.0, 0.003, 0.0]]), offset=100)
    >>> dualpeg.STATUS_NAMES[v["status"][0]]
    'slide'
    """
    s = sensor_to_wrench(samples, **sensor_options)
    out = dict(classify(region, s["wrench"], tol))
    out["wrench"], out["dropped"] = s["wrench"], s["dropped"]
    return out


def _alone_with_parts(**given):
    """Refuses the pair's geometry keywords beside ``parts`` (insert, design)."""
    named = [name for name, value in given.items() if value is not None]
    if named:
        raise ValueError("parts holds the pegs, the holes, their chamfers and mu: give it without "
                         + ", ".join(named))


def insert(geometry=None, *, compliance, depth_max, D=None, R1=None, R2=None, error=(0.0, 0.0),
           chamfer=None, chamfer_angle=None, steps=200, parts=None):
    """Quasi-static insertion through a compliant support, as ``dualpeg insert --json -``
    (with ``parts``: ``dualpeg insert --parts FILE --json -``).

    Parameters
    ----------
    geometry : Geometry, optional
        The pegs (its ``l`` is not used); default the bundled two-point-inner
        parts. Not with ``parts``.
    compliance : tuple of three floats
        (kx, ktheta, lc): lateral stiffness (N/mm), angular stiffness
        (N*mm/rad), and the compliance centre's height above the tips.
    depth_max : float
        The tips' nominal depth at the last step.
    D : float, optional
        Both holes' diameter; or ``R1`` and ``R2``, the holes' radii.
    R1, R2 : float, optional
    error : tuple of two floats, optional
        (eps0, theta0): the support's lateral error and its tilt in rad.
    chamfer : float, optional
        The chamfer width at every mouth (default 0).
    chamfer_angle : float, optional
        The chamfer face's angle from the hole axis, in degrees (default 45).
    steps : int, optional
        Depth steps (default 200).
    parts : str or path-like, optional
        A parts file (any number of pegs up to 8, TOML; see geometries/parts/):
        the pegs, the holes with their own chamfers, and mu. Not with
        ``geometry``, ``D``, ``R1``, ``R2``, ``chamfer`` or ``chamfer_angle``;
        the sites are named ``peg{i}.{left|right}.{tip|mouth}``.

    Returns
    -------
    dict
        The CLI's JSON object: ``"steps"`` (pose, state, forces, wrench and
        diagram point of every step), ``"summary"`` (``"outcome"``: inserted,
        jammed or wedged; ``"depth"``, ``"peak_fz"``, ``"phases"``,
        ``"reason"``), ``"input"``.

    Raises
    ------
    ValueError
        Bad input (the CLI's message, with the keyword for a flag): no holes,
        a stiffness <= 0, an error that cannot enter the chamfer.
    RuntimeError
        The solver finds no checked equilibrium at a depth.

    Examples
    --------
    >>> import dualpeg
    >>> run = dualpeg.insert(D=10.05, chamfer=0.5, compliance=(10, 1e4, 50),
    ...                      error=(0.3, 0.002), depth_max=12, steps=240)
    >>> run["summary"]["outcome"], round(run["summary"]["peak_fz"], 3)
    ('inserted', 2.727)
    """
    if parts is not None:
        _alone_with_parts(geometry=geometry, D=D, R1=R1, R2=R2, chamfer=chamfer, chamfer_angle=chamfer_angle)
        return _json.loads(_dualpeg._row_insert_json(
            _path(parts, "parts"), _reals(compliance, 3, "compliance"), _reals(error, 2, "error"),
            _real(depth_max, "depth_max"), _whole(steps, "steps")))
    return _json.loads(_dualpeg._insert_json(
        geometry, _optional_real(D, "D"), _optional_real(R1, "R1"), _optional_real(R2, "R2"),
        _reals(compliance, 3, "compliance"), _reals(error, 2, "error"),
        _real(depth_max, "depth_max"), _real(0.0 if chamfer is None else chamfer, "chamfer"),
        _real(45.0 if chamfer_angle is None else chamfer_angle, "chamfer_angle"), _whole(steps, "steps")))


def design(geometry=None, *, error_box, mu_range, bounds, depth_max, D=None, R1=None, R2=None,
           chamfer=None, chamfer_angle=None, steps=60, box_points=5, mu_points=2, objective="peak-fz",
           solver="nlopt", reference_points=3, global_evaluations=60, local_evaluations=40,
           max_iterations=15, parts=None):
    """The support compliance within bounds that inserts for every error in a box
    and every mu in a range, with the least peak force, as ``dualpeg design --json -``.

    Parameters
    ----------
    geometry : Geometry, optional
        The pegs (its ``mu`` and ``l`` are not used); default the bundled
        two-point-inner parts.
    error_box : pair of (lo, hi) pairs
        ((eps0_lo, eps0_hi), (theta0_lo, theta0_hi)): the support's lateral
        error and its tilt in rad.
    mu_range : (lo, hi)
        The friction range (lo > 0).
    bounds : dict
        The compliance box: ``{"kx": (lo, hi), "ktheta": (lo, hi), "lc": (lo, hi)}``
        (stiffnesses > 0, the compliance centre's height lc >= 0).
    depth_max : float
        The tips' nominal depth at the last step of every run.
    D : float, optional
        Both holes' diameter; or ``R1`` and ``R2``, the holes' radii.
    R1, R2 : float, optional
    chamfer : float, optional
        The chamfer width at every mouth (default 0).
    chamfer_angle : float, optional
        The chamfer face's angle from the hole axis, in degrees (default 45).
    steps : int, optional
        Depth steps of each insertion run (default 60).
    box_points : int, optional
        The check's error grid, points per axis, 2 to 50 (default 5).
    mu_points : int, optional
        mu values from lo to hi, 1 to 20 (default 2: the ends).
    objective : str, optional
        What to minimise: ``"peak-fz"`` (the default and only one).
    solver : str, optional
        ``"nlopt"`` (default), ``"ipopt"`` or ``"both"``; the grid reference
        always runs.
    reference_points : int, optional
        The grid reference's points per free axis, 2 to 20 (default 3).
    global_evaluations, local_evaluations, max_iterations : int, optional
        NLopt DIRECT-L's and COBYLA's budgets, Ipopt's iteration limit
        (defaults 60, 40, 15).
    parts : str or path-like, optional
        A parts file (any number of pegs up to 8), as ``dualpeg design --parts
        FILE``: its pegs, holes and chamfers (its mu is echoed, the design's
        is ``mu_range``). Not with ``geometry``, ``D``, ``R1``, ``R2``,
        ``chamfer`` or ``chamfer_angle``.

    Returns
    -------
    dict
        The CLI's JSON object: ``"feasible"``, ``"compliance"`` (kx, ktheta,
        lc), ``"chosen_by"``, ``"peak_fz"``, ``"margin"``, ``"worst"``,
        ``"solvers"``, ``"reference"``, ``"input"``.

    Raises
    ------
    ValueError
        Bad input, the CLI's message with the keyword for its flag (e.g.
        ``box_points`` for ``--box-points``, ``bounds['kx']`` for
        ``--bounds KX``).
    RuntimeError
        An internal failure of NLopt or Ipopt.

    Examples
    --------
    >>> import dualpeg
    >>> r = dualpeg.design(D=10.05, chamfer=0.5, error_box=((-0.3, 0.3), (-0.002, 0.002)),
    ...                    mu_range=(0.2, 0.2), mu_points=1, depth_max=6, steps=20, box_points=2,
    ...                    bounds={"kx": (1, 100), "ktheta": (1e3, 1e3), "lc": (0, 0)},
    ...                    global_evaluations=8, local_evaluations=4)
    >>> r["feasible"], r["chosen_by"], r["compliance"]["kx"], round(r["peak_fz"], 4)
    (True, 'nlopt', 1.0, 0.4278)
    """
    if isinstance(error_box, (str, bytes)) or not hasattr(error_box, "__len__") or len(error_box) != 2:
        raise ValueError(f"error_box must be two (lo, hi) pairs (got {error_box!r})")
    if not isinstance(bounds, dict):
        raise ValueError(f"bounds must be a dict of (lo, hi) pairs (got {bounds!r})")
    for key in bounds:
        if not isinstance(key, str):
            raise ValueError(f"bounds has a key {key!r} that is not a string")
    if parts is not None:
        _alone_with_parts(geometry=geometry, D=D, R1=R1, R2=R2, chamfer=chamfer, chamfer_angle=chamfer_angle)
        parts = _path(parts, "parts")
    return _json.loads(_dualpeg._design_json(
        geometry, _optional_real(D, "D"), _optional_real(R1, "R1"), _optional_real(R2, "R2"),
        tuple(_reals(r, 2, f"error_box[{i}]") for i, r in enumerate(error_box)),
        _reals(mu_range, 2, "mu_range"), {k: _reals(v, 2, f"bounds[{k!r}]") for k, v in bounds.items()},
        _real(depth_max, "depth_max"), _real(0.0 if chamfer is None else chamfer, "chamfer"),
        _real(45.0 if chamfer_angle is None else chamfer_angle, "chamfer_angle"),
        _whole(steps, "steps"), _whole(box_points, "box_points"), _whole(mu_points, "mu_points"),
        objective, solver, _whole(reference_points, "reference_points"),
        _whole(global_evaluations, "global_evaluations"), _whole(local_evaluations, "local_evaluations"),
        _whole(max_iterations, "max_iterations"), parts))


def diagram(mode=None, geometry=None, *, k=None, q=None, any_spacing=False, parts=None, depth=None,
            tilt_sign="+"):
    """The jamming diagram of a mode, as ``dualpeg diagram --mode MODE``; or, with
    ``parts`` and ``depth``, of the state a row of pegs reaches, as ``dualpeg
    diagram --parts FILE --depth L``.

    Parameters
    ----------
    mode : str, optional
        A mode name (``dualpeg.MODES``). With ``parts``: ``"auto"`` or None
        (the state's), or the state's own paper mode (two pegs).
    geometry : Geometry, optional
        Default: the mode's bundled geometry. Not with ``parts``.
    k, q : float, optional
        The force ratios (>= 0, ``math.inf`` allowed; default 1), only for the
        modes that have them (with ``parts``: a state that is such a mode).
    any_spacing : bool, optional
        Skip the mode's spacing condition (Sp against Sh). Not with ``parts``.
    parts : str or path-like, optional
        A parts file (any number of pegs, TOML; see geometries/parts/), with
        ``depth``: the diagram of the state reached there (docs/slide-or-jam.md
        "--parts": its sites' lines, the other tilt's from the mirrored sites,
        M at the pegs' frame's origin over their mean radius).
    depth : float, optional
        With ``parts``: the depth of the pegs' frame below the mouths (> 0).
    tilt_sign : str, optional
        With ``parts``: the tilt sign whose state is drawn, ``"+"`` (default) or ``"-"``.

    Returns
    -------
    Diagram

    Raises
    ------
    ValueError
        An unknown mode, a ratio the mode does not have or out of range, a
        geometry that breaks the mode's condition; with parts a bad file (the
        entry named), a state without a line (named), a mode that is not the
        state's.

    Examples
    --------
    >>> import dualpeg
    >>> dualpeg.diagram("three-point-outer", k=2).k
    2.0
    >>> d = dualpeg.diagram(parts="geometries/parts/three-pins.toml", depth=1, tilt_sign="-")
    >>> d.mode is None, d.sites[1], round(d.lines[1, 1], 6)
    (True, ['peg2.left.tip', 'peg3.right.mouth'], -0.74)
    """
    if parts is not None:
        if geometry is not None or any_spacing:
            raise ValueError("parts holds the pegs, the holes and mu: give it without geometry or any_spacing")
        if depth is None:
            raise ValueError("parts needs depth")
        if not isinstance(tilt_sign, str):
            raise ValueError(f"tilt_sign must be '+' or '-' (got {tilt_sign!r})")
        return _dualpeg._row_diagram(_path(parts, "parts"), _real(depth, "depth"), mode,
                                     _optional_real(k, "k"), _optional_real(q, "q"), tilt_sign)
    if depth is not None:
        raise ValueError("depth goes with parts (a geometry has its l)")
    if tilt_sign != "+":
        raise ValueError("tilt_sign goes with parts (here both tilts' lines are drawn)")
    if mode is None:
        raise ValueError("give a mode (dualpeg.MODES), or parts with depth")
    return _dualpeg.diagram(mode, geometry, k=k, q=q, any_spacing=any_spacing)


def wedging(contacts=None, geometry=None, *, parts=None, depth=None):
    """Can a contact set wedge at a geometry, as ``dualpeg wedge --contacts FILE --json -``;
    or, with ``parts`` and ``depth``, the state a row of pegs reaches, as
    ``dualpeg wedge --parts FILE --depth L --json -``.

    Parameters
    ----------
    contacts : str or path-like
        A contact-set file in the format of ``dualpeg derive`` (TOML; see
        examples/contacts/).
    geometry : Geometry, optional
        The geometry its symbols are evaluated at; default the bundled
        one-point geometry (the CLI's default).
    parts : str or path-like, optional
        Instead of ``contacts``: a parts file (any number of pegs, TOML;
        see geometries/parts/), with ``depth``.
    depth : float, optional
        With ``parts``: the depth of the pegs' frame below the mouths (> 0).

    Returns
    -------
    dict
        The CLI's JSON object: ``"possible"``, ``"reason"``, ``"witness"``
        (normal and tangential force of each contact, the normal forces
        summing to 1), ``"contacts"`` (evaluated positions and normals),
        ``"geometry"``, ``"ties_ignored"``.

    Raises
    ------
    ValueError
        A missing or malformed file, or an expression without a value at the
        geometry (the CLI's message).

    Examples
    --------
    >>> import dualpeg
    >>> g = dualpeg.Geometry(mu=0.2, l=5, d=10, sp=30, sh=29.98)
    >>> dualpeg.wedging("examples/contacts/two-point-outer.toml", g)["possible"]   # l = 5 < mu (Sp + d) = 8
    True
    >>> w = dualpeg.wedging(parts="geometries/parts/three-pins.toml", depth=0.5)
    >>> [(t["tilt"], len(t["contacts"]), t["possible"]) for t in w["tilts"]]
    [('+', 2, True), ('-', 0, False)]
    """
    if parts is not None:
        if contacts is not None or geometry is not None:
            raise ValueError("give either contacts (with geometry) or parts with depth, not both")
        if depth is None:
            raise ValueError("parts needs depth")
        return _json.loads(_dualpeg._row_wedge_json(_path(parts, "parts"), _real(depth, "depth")))
    if depth is not None:
        raise ValueError("depth goes with parts (a contact set's positions use the geometry's l)")
    if contacts is None:
        raise ValueError("give contacts (a contact-set file) or parts with depth")
    return _json.loads(_dualpeg._wedge_json(_path(contacts, "contacts"), geometry))


def states(geometry=None, *, D=None, R1=None, R2=None, depth=None, tilt=None, depth_range=None,
           samples=200, parts=None):
    """Which contact state real parts reach, and can it wedge, as ``dualpeg states --json -``.

    Parameters
    ----------
    geometry : Geometry, optional
        The pegs (its ``l`` is replaced by the depth); default the bundled
        two-point-outer parts.
    D : float, optional
        Both holes' diameter; or ``R1`` and ``R2`` (the holes are required).
    R1, R2 : float, optional
    depth : float, optional
        One depth; with ``tilt`` also the fit interval there and the depth
        where pegs at that tilt get stuck.
    tilt : float, optional
        A tilt in rad (with ``depth``).
    depth_range : tuple of two floats, optional
        Instead of ``depth``: (A, B), swept at ``samples`` depths.
    samples : int, optional
        Depths of the sweep (2 to 100000, default 200).
    parts : str or path-like, optional
        Instead of ``geometry`` and the holes: a parts file, any number of
        pegs (TOML; see geometries/parts/), as ``dualpeg states --parts``.

    Returns
    -------
    dict
        The CLI's JSON object: ``"geometry"``, and ``"depth"``, ``"tilts"``
        (per tilt sign: ``theta_max``, ``offset``, ``active`` sites, ``mode``,
        ``name``, ``line``, ``wedging``), ``"wedging_onsets"``, ``"fit"``,
        ``"forming"``; or ``"depth_range"`` and ``"samples"``. With
        ``parts``: ``"parts"`` instead of ``"geometry"``, the general site
        names (``peg2.left.tip``), a ``"bound"`` pair of sites per tilt, no
        ``"line"``, ``"forming"`` or ``"wedging_onsets"``.

    Raises
    ------
    ValueError
        No holes, a hole not larger than its peg, overlapping holes, pegs
        that miss untilted, a depth <= 0, a tilt of pi/2 or more in size.

    Examples
    --------
    >>> import dualpeg
    >>> st = dualpeg.states(D=10.05, depth=5)
    >>> [(t["tilt"], t["name"], t["wedging"]["possible"]) for t in st["tilts"]]
    [('+', 'two-point outer contact (paper §2.3)', True), ('-', 'two-point outer contact (paper §2.3)', True)]
    >>> st = dualpeg.states(parts="geometries/parts/three-pins.toml", depth=2)
    >>> [(t["tilt"], t["active"], t["wedging"]["possible"]) for t in st["tilts"]]
    [('+', ['peg1.left.mouth', 'peg1.right.tip'], False), ('-', ['peg1.right.mouth', 'peg2.left.tip'], False)]
    """
    if parts is not None:
        if geometry is not None or D is not None or R1 is not None or R2 is not None:
            raise ValueError("parts holds the pegs, the holes and mu: give it without geometry, D, R1, R2")
        return _json.loads(_dualpeg._row_states_json(
            _path(parts, "parts"), _optional_real(depth, "depth"), _optional_real(tilt, "tilt"),
            None if depth_range is None else _reals(depth_range, 2, "depth_range"),
            _whole(samples, "samples")))
    return _json.loads(_dualpeg._states_json(
        geometry, _optional_real(D, "D"), _optional_real(R1, "R1"), _optional_real(R2, "R2"),
        _optional_real(depth, "depth"), _optional_real(tilt, "tilt"),
        None if depth_range is None else _reals(depth_range, 2, "depth_range"),
        _whole(samples, "samples")))
