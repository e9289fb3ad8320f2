#!/usr/bin/env python3
"""Hostile-user probe of the dualpeg command (issue 9).

Runs a few hundred invocations with bad input of every kind (numbers, paths,
special files, files, ranges, options, CSV, TOML) and some valid ones, each with
an argument vector (no shell), a timeout and a fresh scratch directory, and
counts the outcomes:

  clean refusal     bad input: exit 2, one line on stderr starting "dualpeg:"
  accepted          valid input: exit 0 (and the expected output exists)
  silently accepted bad input that exited 0
  crash             killed by a signal, or exit 3 "internal error"
  hang              did not finish within the timeout
  wrong exit        any other status than the one expected (e.g. 3 for bad input)
  partial file      a refused run left its output file or a temporary behind
  wrong output      the exit was right but the case's own check of the output failed

Usage: tests/cli/probe.py [path/to/dualpeg] [--every=N]   (default build/cli/dualpeg, every case)
Prints every failure and the counts; exit status 1 if any failure.
"""
import os
import shutil
import stat
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ARGS = [a for a in sys.argv[1:] if not a.startswith("--every=")]
# --every=N runs every N-th case only (the sanitizer build, where each run is ~5x slower)
EVERY = int(next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--every=")), "1"))
DUALPEG = os.path.abspath(ARGS[0] if ARGS else os.path.join(ROOT, "build/cli/dualpeg"))
TIMEOUT = 60

GEOM = ["--mu", "0.2", "--l", "5", "--d", "10", "--sp", "30", "--sh", "30.02"]
BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e999", "1e-320", "0x10", "0x1p3", " 1",
               "1 ", "", "abc", "1,5", "1e", "--", "1_0", "٣", "1" * 5000, "\x1b[2J", "1\n2", "+-1"]
MODES = ["one-point", "two-point-inner", "two-point-outer", "three-point-outer", "three-point-inner",
         "four-point"]


class Case:
    def __init__(self, args, want, out=None, stdin=None, setup=None, label=None, stdout=None, check=None):
        self.args, self.want, self.out, self.stdin, self.setup = args, want, out, stdin, setup
        self.stdout = stdout  # a path to open as standard output (e.g. /dev/full)
        self.check = check  # check(d, stdout bytes, stderr text) -> what is wrong, or None
        self.label = label or " ".join(a if len(a) < 40 else a[:37] + "..." for a in args)


def cases(d):
    c = []
    # Numbers in every geometry flag.
    for flag in ["--mu", "--l", "--d", "--sp", "--sh"]:
        for bad in BAD_NUMBERS:
            g = list(GEOM)
            g[g.index(flag) + 1] = bad
            c.append(Case(["diagram", "--mode", "two-point-inner"] + g, 2))
    # Domain and scale limits.
    for flag, bad in [("--mu", "0"), ("--mu", "-1"), ("--l", "0"), ("--d", "-10"), ("--sp", "5"),
                      ("--mu", "1e-14"), ("--mu", "1e14"), ("--l", "1e-16"), ("--l", "1e308"),
                      ("--d", "1e-30"), ("--sp", "1e20"), ("--sh", "1e-300"), ("--l", "1e-12")]:
        g = list(GEOM)
        g[g.index(flag) + 1] = bad
        for mode in ["two-point-inner", "three-point-inner"]:
            c.append(Case(["classify", "--mode", mode] + g + ["--wrench", "1,10,1000"], 2))
    # Ratios.
    for bad in BAD_NUMBERS + ["-1", "-0.5"]:
        if bad not in ("inf",):
            c.append(Case(["diagram", "--mode", "four-point", "--k", bad], 2))
            c.append(Case(["diagram", "--mode", "four-point", "--q", bad], 2))
    c.append(Case(["diagram", "--mode", "four-point", "--k", "inf", "--q", "inf"], 0))
    for mode in MODES[:3]:
        c.append(Case(["diagram", "--mode", mode, "--k", "2"], 2))
    c.append(Case(["diagram", "--mode", "three-point-outer", "--q", "2"], 2))
    # Modes and subcommands.
    for bad in ["five-point", "", "ONE-POINT", "\x1b[31m", "one-point\n"]:
        c.append(Case(["diagram", "--mode", bad], 2))
    for argv in [["bogus"], [], ["diagram"], ["--bogus"], ["diagram", "--mode", "one-point", "--speed", "3"],
                 ["diagram", "--mode", "one-point", "extra"]]:
        c.append(Case(argv, 2))
    c.append(Case(["--version"], 0))
    c.append(Case(["--help"], 0))
    # Output paths.
    for opt, ext in [("--json", ".json"), ("--csv", ".csv"), ("--svg", ".svg"), ("--png", ".png"), ("--pdf", ".pdf")]:
        for bad in ["nodir/x" + ext, d + "/ro/x" + ext if os.geteuid() != 0 else "/proc/x" + ext,
                    d, "", d + "/file.txt/x" + ext, "/dev/full"]:
            c.append(Case(["diagram", "--mode", "one-point", opt, bad], 2, out=bad if bad and bad != d else None))
        c.append(Case(["diagram", "--mode", "one-point", opt, d + "/x$(touch PWNED)" + ext], 0, out=d + "/x$(touch PWNED)" + ext))
        c.append(Case(["diagram", "--mode", "one-point", opt, d + "/q\"\n!touch PWNED\n" + ext], 0, out=d + "/q\"\n!touch PWNED\n" + ext))
        c.append(Case(["diagram", "--mode", "one-point", opt, "/dev/null"], 0))
    for opt, good in [("--svg", ".png"), ("--png", ".svg"), ("--pdf", ".txt")]:
        c.append(Case(["diagram", "--mode", "one-point", opt, d + "/x" + good], 2, out=d + "/x" + good))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "-", "--csv", "-"], 2))
    c.append(Case(["diagram", "--mode", "one-point", "--json", d + "/a", "--csv", d + "/./a"], 2, out=d + "/a"))
    c.append(Case(["diagram", "--mode", "one-point", "--json", d + "/fifo"], 0, setup="fifo"))
    c.append(Case(["diagram", "--mode", "one-point", "--json", d + "/link"], 0, setup="link"))
    c.append(Case(["diagram", "--mode", "one-point", "--json", d + "/sock"], 2, setup="socket"))
    for opt, ext in [("--svg", ".svg"), ("--png", ".png"), ("--ratio-svg", ".svg"), ("--ratio-png", ".png"),
                     ("--json", ".json"), ("--csv", ".csv")]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", opt, "nodir/x" + ext], 2))
    c.append(Case(["verify", "--samples", "10", "--report", d + "/file.txt"], 2))
    c.append(Case(["verify", "--samples", "10", "--report", d + "/nodir/sub"], 2))
    c.append(Case(["verify", "--samples", "10", "--report", ""], 2))
    c.append(Case(["verify", "--samples", "10", "--json", "nodir/v.json"], 2))
    # Input files.
    for bad in ["nope.toml", d, "/dev/zero", "", d + "/bin.toml", d + "/deep.toml", d + "/big.toml",
                d + "/unknown.toml", d + "/nan.toml", d + "/tiny.toml"]:
        c.append(Case(["diagram", "--mode", "two-point-inner", "--geometry", bad], 2))
    # Ranges.
    for bad in ["2:1", "-1:1", "nan:1", "1-2", "1:2:3", ":1", "1:", "0x0:1", " 0:1", "1e-320:1e-319", "0:1e999",
                "a:b", "inf:inf:1", ""]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", bad], 2))
    for bad in ["0:0.3", "0.1:inf", "0.1:1e300", "-1:1", "0.3:0.1", "1e-14:1"]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--mu-range", bad], 2))
    for ok in ["1e-300:1e-299", "0:inf", "1e20:inf", "0:0"]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", ok], 0))
    for bad in ["1", "0", "-5", "1000001", "0x10", "2.5", "1e3.5", ""]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--samples", bad], 2))
    c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--samples", "1e3"], 0))
    for bad in ["1,,2", "1,", "", "-1", "nan", "x"]:
        c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--fan-k", bad], 2))
    c.append(Case(["envelope", "--mode", "two-point-inner", "--k-range", "0:1"], 2))
    c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--q-range", "0:1"], 2))
    c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--solver", "ipopt",
                   "--nlopt-global", "mlsl"], 2))
    c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--solver", "magic"], 2))
    c.append(Case(["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--max-iterations", "-1"], 2))
    # Wrenches and CSV.
    for bad in ["1,2", "1,2,3,4", "1,x,2", "nan,1,1", "1,inf,1", "1e10,1e-300,0", "", ",,", "0x1,1,1", "1;2;3"]:
        c.append(Case(["classify", "--mode", "two-point-inner", "--wrench", bad], 2))
    c.append(Case(["classify", "--mode", "two-point-inner"], 2))
    c.append(Case(["classify", "--mode", "two-point-inner", "--wrench", "1,10,3", "--csv", d + "/w.csv"], 2))
    c.append(Case(["classify", "--mode", "two-point-inner", "--csv", d + "/w.csv", "--json", d + "/j.json"], 2, out=d + "/j.json"))
    c.append(Case(["classify", "--mode", "two-point-inner", "--wrench", "1,10,3", "--out", d + "/o.csv"], 2, out=d + "/o.csv"))
    for bad in ["/dev/zero", d, "nope.csv", d + "/dup.csv", d + "/longline.csv", d + "/noheadercol.csv"]:
        c.append(Case(["classify", "--mode", "two-point-inner", "--csv", bad, "--out", d + "/o.csv"], 2, out=d + "/o.csv"))
    for ok in ["w.csv", "bom.csv", "garbage-rows.csv"]:
        c.append(Case(["classify", "--mode", "two-point-inner", "--csv", d + "/" + ok, "--out", d + "/o.csv"], 0, out=d + "/o.csv"))
    c.append(Case(["classify", "--mode", "two-point-inner", "--csv", "-"], 0, stdin=d + "/w.csv"))
    c.append(Case(["classify", "--mode", "two-point-inner", "--csv", "-"], 2, stdin="/dev/zero"))
    for bad in ["nan", "-1", "x", "inf"]:
        c.append(Case(["classify", "--mode", "two-point-inner", "--wrench", "1,10,3", "--tol", bad], 2))
    # Valid runs of every mode (must still work).
    for mode in MODES:
        c.append(Case(["diagram", "--mode", mode, "--json", d + "/ok-" + mode + ".json"], 0, out=d + "/ok-" + mode + ".json"))
    c.append(Case(["diagram", "--mode", "two-point-inner", "--svg", d + "/ok.svg", "--png", d + "/ok.png"], 0, out=d + "/ok.svg"))
    c += cases_python(d)
    c += cases_output(d)
    c += cases_states(d)
    c += cases_tolerance_counts(d)
    c += cases_stepsolver(d)
    c += cases_tolerance_laws(d)
    c += cases_envelope(d)
    c += cases_insertion(d)
    c += cases_errors(d)
    c += cases_parts(d)
    c += cases_tolerance_rows(d)
    c += cases_diagram_rows(d)
    return c + model_cases(d) + cases_misc(d)


HOLES = ["--D", "10.05"]
INSERT = ["insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,50", "--error", "0.3,0.002",
          "--depth-max", "4", "--steps", "20"]


def with_value(argv, flag, value):
    """argv with the value after flag replaced (or flag and value appended)."""
    a = list(argv)
    if flag in a:
        a[a.index(flag) + 1] = value
    else:
        a += [flag, value]
    return a


def model_cases(d):
    """The subcommands of the part-geometry model: states, wedge, insert, tolerance (and merge),
    classify --sensor and --mode auto, each with hostile numbers, paths and files."""
    c = []
    states = ["states"] + HOLES + ["--depth", "5"]
    study = d + "/study.toml"
    for flag, extra in [("--D", ["0", "-1", "10", "9"]), ("--depth", ["0", "-1", "1e308"]),
                        ("--tilt", ["1.5708", "-2", "1e308"])]:
        for bad in BAD_NUMBERS + extra:
            c.append(Case(with_value(states, flag, bad), 2))
    for flag in ["--R1", "--R2"]:
        for bad in ["5", "4.9", "nan", "inf", "1e-320", "25"]:
            c.append(Case(["states", "--R1", "5.02", "--R2", "5.02", "--depth", "5"][:0] +
                          with_value(["states", "--R1", "5.02", "--R2", "5.02", "--depth", "5"], flag, bad), 2))
    c.append(Case(["states", "--D", "10.05", "--R1", "5.02", "--depth", "5"], 2))
    for bad in ["2:1", "0:1", "nan:5", "1:inf", "1:1e999", "", "1", "-1:5"]:
        c.append(Case(["states"] + HOLES + ["--depth-range", bad, "--samples", "10"], 2))
    for bad in ["1", "0", "-3", "1e8", "2.5", "", "nan", "0x10"]:
        c.append(Case(["states"] + HOLES + ["--depth-range", "1:5", "--samples", bad], 2))
    c.append(Case(["states"] + HOLES + ["--depth", "5", "--svg", d + "/m.svg"], 2, out=d + "/m.svg"))
    c.append(Case(["states", "--depth", "5"], 2))
    c.append(Case(["states"] + HOLES + ["--depth", "5", "--depth-range", "1:5"], 2))
    for opt, ext in [("--json", ".json"), ("--csv", ".csv"), ("--svg", ".svg"), ("--png", ".png")]:
        sweep = ["states"] + HOLES + ["--depth-range", "1:5", "--samples", "20"]
        for bad in ["nodir/x" + ext, d, "", d + "/file.txt/x" + ext, "/dev/full"]:
            c.append(Case(sweep + [opt, bad], 2, out=bad if bad and bad != d else None))
        c.append(Case(sweep + [opt, d + "/x$(touch PWNED)`touch PWNED`'\"\n" + ext], 0,
                      out=d + "/x$(touch PWNED)`touch PWNED`'\"\n" + ext))
        c.append(Case(sweep + [opt, "/dev/null"], 0))
    c.append(Case(["states"] + HOLES + ["--depth", "5", "--json", d + "/fifo"], 0, setup="fifo"))
    c.append(Case(["states"] + HOLES + ["--depth", "5", "--json", "-"], 2, stdout="/dev/full"))
    c.append(Case(["states"] + HOLES + ["--depth", "5"], 2, stdout="/dev/full"))
    c.append(Case(["states", "--geometry", d + "/holes-nan.toml", "--depth", "5"], 2))
    c.append(Case(["states", "--geometry", d + "/holes-overlap.toml", "--depth", "5"], 2))
    c.append(Case(["states", "--geometry", d + "/holes.toml", "--depth", "5", "--json", d + "/s.json"], 0,
                  out=d + "/s.json"))
    # Modes from the geometry.
    c.append(Case(["classify"] + HOLES + ["--mode", "auto", "--wrench", "1,10,3"], 0))
    c.append(Case(["classify"] + HOLES + ["--mode", "four-point", "--wrench", "1,10,3"], 2))
    c.append(Case(["classify", "--mode", "auto", "--wrench", "1,10,3"], 2))
    c.append(Case(["diagram"] + HOLES + ["--mode", "auto", "--json", d + "/dg.json"], 0, out=d + "/dg.json"))
    # Contact sets.
    for bad in ["nope.toml", d, "/dev/zero", "", d + "/bin.toml", d + "/deep.toml", d + "/big.toml",
                d + "/contacts-unknown.toml", d + "/contacts-nan.toml", d + "/contacts-none.toml",
                d + "/contacts-inject.toml", d + "/contacts-deepexpr.toml", d + "/contacts-many.toml"]:
        c.append(Case(["wedge", "--contacts", bad], 2))
    c.append(Case(["wedge", "--contacts", d + "/contacts.toml", "--json", d + "/w.json"], 0, out=d + "/w.json"))
    c.append(Case(["wedge", "--contacts", d + "/contacts.toml", "--json", "nodir/w.json"], 2))
    c.append(Case(["wedge", "--contacts", d + "/contacts.toml", "--mu", "nan"], 2))
    # Insertion.
    for flag, bads in [("--compliance", ["0,1e4,50", "-10,1e4,50", "10,nan,50", "10,1e4", "10,1e4,50,1", "10,,50",
                                         "10,inf,50", "10,1e4,-1", "", "1e-320,1e4,50"]),
                       ("--error", ["nan,0", "0.3", "0.3,2", "1e999,0", "50,0", "0.3,0.002,1", ""]),
                       ("--chamfer", ["-1", "nan", "0.5,0", "0.5,90", "0.5,-45", "0.5,", "100", ""]),
                       ("--depth-max", ["0", "-1", "nan", "inf", "1e-320", ""]),
                       ("--steps", ["0", "-5", "2.5", "1e12", "nan", "", "0x10"])]:
        for bad in bads:
            c.append(Case(with_value(INSERT, flag, bad), 2))
    c.append(Case(["insert", "--chamfer", "0.5", "--compliance", "10,1e4,50", "--depth-max", "4"], 2))
    for opt, ext in [("--json", ".json"), ("--csv", ".csv"), ("--svg", ".svg"), ("--png", ".png")]:
        for bad in ["nodir/x" + ext, d, d + "/file.txt/x" + ext, "/dev/full"]:
            c.append(Case(INSERT + [opt, bad], 2, out=bad if bad != d else None))
        c.append(Case(INSERT + [opt, d + "/i$(touch PWNED)`touch PWNED`'\"" + ext], 0,
                      out=d + "/i$(touch PWNED)`touch PWNED`'\"" + ext))
    c.append(Case(INSERT + ["--json", "-"], 0))
    c.append(Case(INSERT + ["--json", "-"], 2, stdout="/dev/full"))
    # Tolerance studies.
    tol = ["tolerance", study, "--samples", "2000"]
    for bad in ["nope.toml", d, "/dev/zero", d + "/bin.toml", d + "/deep.toml", d + "/big.toml",
                d + "/study-unknown-dist.toml", d + "/study-negative-sd.toml", d + "/study-no-mass.toml",
                d + "/study-nan.toml", d + "/study-unknown-key.toml", d + "/study-cannot-enter.toml"]:
        c.append(Case(["tolerance", bad, "--samples", "100"], 2))
    for flag, bads in [("--samples", ["0", "-1", "2.5", "nan", "1e30", "", "0x10", "abc"]),
                       ("--seed", ["-1", "nan", "1.5", "", "18446744073709551616", "abc"]),
                       ("--threads", ["0", "-1", "1e9", "nan", "2.5", ""]),
                       ("--shard", ["2/2", "-1/2", "0/0", "1", "a/b", "0/2/3", "", "nan/2"])]:
        for bad in bads:
            c.append(Case(with_value(tol, flag, bad), 2))
    for opt, ext in [("--json", ".json"), ("--csv", ".csv"), ("--svg", ".svg"), ("--png", ".png")]:
        for bad in ["nodir/x" + ext, d, d + "/file.txt/x" + ext, "/dev/full"]:
            c.append(Case(tol + [opt, bad], 2, out=bad if bad != d else None))
        c.append(Case(tol + [opt, d + "/t$(touch PWNED)`touch PWNED`'\"" + ext], 0,
                      out=d + "/t$(touch PWNED)`touch PWNED`'\"" + ext))
    c.append(Case(tol + ["--shard", "0/2", "--json", d + "/p0.json"], 0, out=d + "/p0.json"))
    c.append(Case(tol + ["--json", "-"], 2, stdout="/dev/full"))
    for bad in [[d + "/nope.json"], [d + "/bin.toml"], [d + "/deep.json"], [d + "/big.toml"], ["/dev/zero"],
                [d + "/part-bad.json"], [d + "/part-wrongtype.json"], [d + "/part0.json", d + "/part0.json"],
                [d + "/part0.json"], [d]]:
        c.append(Case(["tolerance", "merge"] + bad + ["--json", d + "/m.json"], 2, out=d + "/m.json",
                      setup="parts"))
    c.append(Case(["tolerance", "merge", d + "/part0.json", d + "/part1.json", "--json", d + "/m.json"], 0,
                  out=d + "/m.json", setup="parts"))
    # Sensor logs.
    sensor = ["classify", "--mode", "two-point-inner", "--sensor", d + "/ft.csv", "--sensor-offset", "120",
              "--out", d + "/v.csv"]
    for flag, bads in [("--sensor-offset", ["nan", "inf", "", "1e999"]),
                       ("--sensor-x", ["+w", "xx", "", "+z", "\x1b[2J"]),
                       ("--sensor-rotation", ["nan", "inf", ""]),
                       ("--tool-mass", ["-1", "nan", "inf"]),
                       ("--tool-com", ["1,2", "nan,0,0", ""]),
                       ("--gravity", ["nan,0,1", "1,2", "1,2,"]),
                       ("--torque-unit", ["Nm", ""]),
                       ("--bias-samples", ["-1", "2.5", "nan", "1e12", ""]),
                       ("--bias", ["1,2,3", "nan,0,0,0,0,0"]),
                       ("--sensor-columns", ["Fx,Fy", "Fx,Fx,Fz,Tx,Ty,Tz", "a,b,c,d,e,f", ""])]:
        for bad in bads:
            c.append(Case(with_value(sensor, flag, bad), 2, out=d + "/v.csv"))
    for bad in ["/dev/zero", d, "nope.csv", d + "/longline.csv", d + "/w.csv", d + "/bin.toml"]:
        c.append(Case(with_value(sensor, "--sensor", bad), 2, out=d + "/v.csv"))
    c.append(Case(sensor + ["--tool-mass", "0.5", "--gravity", "0,0,0"], 2, out=d + "/v.csv"))
    c.append(Case(sensor, 0, out=d + "/v.csv"))
    c.append(Case(with_value(sensor, "--out", "/dev/full"), 2))
    c.append(Case(with_value(sensor, "--sensor", "-"), 0, out=d + "/v.csv", stdin=d + "/ft.csv"))
    return c


def cases_output(d):
    """Issue 20, items 1-4: where outputs go. A figure name the command derives (FILE-diagram.svg,
    FILE-depth.svg, a --report folder's REPORT.md) never follows a link planted there; no output may
    be one of the run's inputs (after links, standard input included); /dev/stdout, /dev/stderr and
    /dev/fd/N are the streams they name (a pipe works); a user's text reaches the terminal with its
    control characters escaped. The files these cases need are planted here, in the case's own
    directory (cases(d) is called with it before the run)."""
    c = []
    p = lambda name: os.path.join(d, name)
    geometry = "mu = 0.2\nl = 5\nd = 10\nsp = 30\nsh = 30.02\n"
    wrenches = "fx,fz,m\n0,10,0\n1,10,300\n"
    if os.path.isdir(d) and not os.path.exists(p("victim")):
        for name, text in [("victim", "precious\n"), ("g.toml", geometry), ("in.csv", wrenches),
                           ("in-ft.csv", "time,Fx,Fy,Fz,Tx,Ty,Tz\n0,0.1,0,5,0,0.01,0\n"),
                           ("in-study.toml", STUDY), ("in-contacts.toml", CONTACT_SET),
                           ("esc-study.toml", STUDY.replace('name = "probe study"', 'name = "a\\u001b[2Jb\\u0007"')),
                           ("esc-contacts.toml", CONTACT_SET.replace('name = "f1"', 'name = "f\\u001b]0;x\\u0007"'))]:
            with open(p(name), "w") as f:
                f.write(text)
        os.symlink("g.toml", p("g-link.toml"))
        os.makedirs(p("rep"))
        for planted in ["l-diagram.svg", "t-depth.svg", "rep/REPORT.md"]:
            os.symlink(p("victim"), p(planted))
        os.mkfifo(p("f-diagram.svg"))
        shutil.copytree(os.path.join(ROOT, "derivations"), p("dv"), ignore=shutil.ignore_patterns("states"))
        one = p("dv/2.1-one-point.toml")
        with open(one) as f:
            text = f.read().replace('title = "one-point contact"', 'title = "one\\u001b[2Jpoint"')
        with open(one, "w") as f:
            f.write(text)

    def unchanged(name, text):
        def check(d_, out, err):
            with open(os.path.join(d_, name)) as f:
                return None if f.read() == text else f"{name} was changed"
        return check

    def no_escape(d_, out, err):
        return "a control character reached the terminal" if b"\x1b" in out or "\x1b" in err else None

    def is_json(d_, out, err):
        try:
            import json
            json.loads(out)
            return None
        except ValueError:
            return "standard output is not the JSON"

    # 1. Derived names: a planted link (or FIFO) is refused, the victim untouched.
    victim = unchanged("victim", "precious\n")
    c.append(Case(INSERT + ["--svg", p("l.svg")], 2, out=p("l.svg"), check=victim))
    c.append(Case(INSERT + ["--png", p("f.png")], 0, out=p("f.png")))  # another format's sibling: free
    c.append(Case(INSERT + ["--svg", p("f.svg")], 2, out=p("f.svg")))
    c.append(Case(["tolerance", p("in-study.toml"), "--samples", "50", "--svg", p("t.svg")], 2, out=p("t.svg"),
                  check=victim))
    c.append(Case(["verify", "--samples", "10", "--report", p("rep")], 2, check=victim))
    # 2. Control characters from a study, a contact set, a derivation folder, a path.
    c.append(Case(["tolerance", p("esc-study.toml"), "--samples", "50"], 0, check=no_escape))
    c.append(Case(["wedge", "--contacts", p("esc-contacts.toml")], 0, check=no_escape))
    c.append(Case(["derive", "--contacts", p("esc-contacts.toml")], 0, check=no_escape))
    c.append(Case(["diagram", "--mode", "one-point", "--geometry", p("no\x1b[2J.toml")], 2, check=no_escape))
    c.append(Case(["verify", "--samples", "10", "--derivations", p("dv"), "--report", p("rep2")], 0,
                  out=p("rep2/REPORT.md"),
                  check=lambda d_, out, err: "REPORT.md holds ESC" if "\x1b" in open(os.path.join(d_, "rep2/REPORT.md")).read()
                  else no_escape(d_, out, err)))
    # 3. An output that is one of the inputs.
    for argv, name, text in [
            (["tolerance", p("in-study.toml"), "--samples", "50", "--json", p("in-study.toml")], "in-study.toml", STUDY),
            (["tolerance", p("in-study.toml"), "--samples", "50", "--csv", p("in-study.toml")], "in-study.toml", STUDY),
            (["classify", "--mode", "two-point-inner", "--csv", p("in.csv"), "--out", p("in.csv")], "in.csv", wrenches),
            (["classify", "--mode", "two-point-inner", "--sensor", p("in-ft.csv"), "--sensor-offset", "120", "--out",
              p("in-ft.csv")], "in-ft.csv", None),
            (["diagram", "--mode", "two-point-inner", "--geometry", p("g.toml"), "--json", p("g.toml")], "g.toml", geometry),
            (["diagram", "--mode", "two-point-inner", "--geometry", p("g.toml"), "--csv", p("g-link.toml")], "g.toml",
             geometry),
            (["states", "--geometry", p("g.toml"), "--D", "10.05", "--depth", "5", "--csv", p("g.toml")], "g.toml",
             geometry),
            (["envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--geometry", p("g.toml"), "--json",
              p("g-link.toml")], "g.toml", geometry),
            (INSERT + ["--geometry", p("g.toml"), "--json", p("g.toml")], "g.toml", geometry),
            (["wedge", "--contacts", p("in-contacts.toml"), "--json", p("in-contacts.toml")], "in-contacts.toml",
             CONTACT_SET),
            (["derive", "--contacts", p("in-contacts.toml"), "--out", p("in-contacts.toml")], "in-contacts.toml",
             CONTACT_SET),
            (["verify", "--samples", "10", "--paper", p("in-contacts.toml"), "--json", p("in-contacts.toml")],
             "in-contacts.toml", CONTACT_SET)]:
        c.append(Case(argv, 2, check=unchanged(name, text) if text else None))
    c.append(Case(["classify", "--mode", "two-point-inner", "--csv", "-", "--out", p("in.csv")], 2, stdin=p("in.csv"),
                  check=unchanged("in.csv", wrenches)))
    c.append(Case(["tolerance", "merge", p("part0.json"), p("part1.json"), "--json", p("part1.json")], 2,
                  setup="parts",
                  check=lambda d_, out, err: None if "dualpeg-tolerance-partial" in open(os.path.join(d_, "part1.json")).read()
                  else "the part was overwritten"))
    # 4. Streams by name: standard output is a pipe here.
    for name in ["/dev/stdout", "/proc/self/fd/1", "/dev/fd/1"]:
        c.append(Case(["diagram", "--mode", "one-point", "--json", name], 0, check=is_json))
    c.append(Case(["states"] + HOLES + ["--depth", "5", "--json", "/dev/stdout"], 0, check=is_json))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "/dev/stderr"], 0,
                  check=lambda d_, out, err: None if '"mode": "one-point"' in err else "the JSON is not on stderr"))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "/dev/stdout", "--csv", "-"], 2))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "/proc/self/fd/1", "--svg", "/dev/stdout"], 2))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "/dev/fd/9"], 2))
    c.append(Case(INSERT + ["--svg", "/dev/stdout"], 2))
    c.append(Case(["diagram", "--mode", "one-point", "--json", "/dev/stdout"], 2, stdout="/dev/full"))
    return c


def names_entry(field):
    """A check that the refusal names `field` and lets no escape reach the terminal."""
    def check(_d, _out, err):
        if "\x1b" in err:
            return "an escape reached the terminal"
        return None if field in err else f"does not name {field}"
    return check


PINS = "mu = 0.2\n[[peg]]\nx = -12.0\nr = 3.0\n[[peg]]\nx = 0.0\nr = 2.5\n[[hole]]\nx = -12.0\nR = 3.02\n" \
       "[[hole]]\nx = 0.01\nR = 2.53\n"


def parts_files():
    """Hostile parts files (issue 23): each is refused naming its entry."""
    peg, hole = "[[peg]]\nx = {}\nr = {}\n", "[[hole]]\nx = {}\nR = {}\n"
    return {
        "parts.toml": PINS,
        "parts-nan.toml": PINS.replace("x = 0.0\n", "x = nan\n"),
        "parts-inf.toml": PINS.replace("r = 2.5", "r = inf"),
        "parts-missing-r.toml": PINS.replace("r = 2.5\n", ""),
        "parts-no-mu.toml": PINS.replace("mu = 0.2\n", ""),
        "parts-zero.toml": "mu = 0.2\n",
        "parts-seventeen.toml": "mu = 0.2\n" + "".join(peg.format(10 * i, 1) for i in range(17)) +
                                "".join(hole.format(10 * i, 1.1) for i in range(17)),
        "parts-unequal.toml": PINS + peg.format(20, 1),
        "parts-overlap-pegs.toml": PINS.replace("x = 0.0\n", "x = -7.0\n"),
        "parts-overlap-holes.toml": PINS.replace("x = 0.01", "x = -6.4"),
        "parts-wide-peg.toml": PINS.replace("R = 2.53", "R = 2.4"),
        "parts-miss.toml": PINS.replace("x = 0.01", "x = 0.3"),
        "parts-unknown.toml": PINS + "colour = 'red'\n",
        "parts-unknown-escape.toml": PINS + "\"\\u001b[2J\" = 1\n",  # TOML's escape: the key holds ESC
        "parts-not-table.toml": "mu = 0.2\npeg = 3\n",
        "parts-string.toml": PINS.replace("r = 3.0", "r = '3.0'"),
        "parts-chamfer-angle.toml": PINS.replace("R = 2.53", "R = 2.53\nchamfer = 0.1\nchamfer_angle = 90"),
        "parts-tiny.toml": PINS.replace("r = 2.5", "r = 1e-13").replace("R = 2.53", "R = 2e-13"),
    }


def cases_parts(d):
    """--parts (issue 23) on states and wedge: every hostile file exits 2 naming its entry and
    writes nothing; mixing it with the dual-peg options is refused; the good file runs."""
    c = []
    fields = {"parts-nan.toml": "peg2.x", "parts-inf.toml": "peg2.r", "parts-missing-r.toml": "peg2.r",
              "parts-no-mu.toml": "mu", "parts-zero.toml": "peg", "parts-seventeen.toml": "peg",
              "parts-unequal.toml": "hole", "parts-overlap-pegs.toml": "peg2.x",
              "parts-overlap-holes.toml": "hole2.x", "parts-wide-peg.toml": "hole2.R",
              "parts-miss.toml": "hole2.x", "parts-unknown.toml": "colour", "parts-unknown-escape.toml": "\\x1b",
              "parts-not-table.toml": "peg", "parts-string.toml": "peg1.r",
              "parts-chamfer-angle.toml": "hole2.chamfer_angle", "parts-tiny.toml": "peg2.r"}

    for name, field in fields.items():
        for argv in (["states", "--depth", "2"], ["states", "--depth-range", "1:3", "--samples", "5"],
                     ["wedge", "--depth", "2"]):
            c.append(Case(argv + ["--parts", name, "--json", d + "/p.json"], 2, out=d + "/p.json",
                          check=names_entry(field)))
    good = ["--parts", "parts.toml"]
    for argv in (["states", "--depth", "2", "--mu", "0.3"], ["states", "--depth", "2", "--D", "10"],
                 ["states", "--depth", "2", "--geometry", "holes.toml"], ["wedge", "--depth", "2", "--r1", "1"],
                 ["wedge"], ["wedge", "--depth", "0"], ["wedge", "--depth", "nan"],
                 ["states", "--depth", "2", "--json", "parts.toml"], ["states"]):
        c.append(Case(argv + good + ["--json", d + "/p.json"] if "--json" not in argv else argv + good, 2,
                      out=d + "/p.json"))
    c.append(Case(["wedge", "--depth", "2", "--contacts", "contacts.toml"] + good, 2))
    c.append(Case(["states", "--depth", "2", "--parts", "file.txt"], 2))
    c.append(Case(["states", "--depth", "2", "--parts", "ro"], 2))
    c.append(Case(["states", "--depth", "2", "--parts", "big.toml"], 2))
    c.append(Case(["states", "--depth", "2", "--parts", "deep.toml"], 2))
    c.append(Case(["states", "--depth", "2", "--parts", "bin.toml"], 2))
    for argv in (["states", "--depth", "2", "--tilt", "0.001"], ["states", "--depth-range", "1:3"],
                 ["wedge", "--depth", "2"]):
        c.append(Case(argv + good + ["--json", d + "/p.json"], 0, out=d + "/p.json"))
    c.append(Case(["states", "--depth", "2"] + good + ["--json", "-"], 2, stdout="/dev/full", label="parts to /dev/full"))
    # The insertion and the design of a row (insert/design --parts): the same hostile files, the
    # pair's chamfer and geometry beside the file, a landing outside the chamfers, bad numbers.
    run = ["--compliance", "10,1e4,0", "--depth-max", "5", "--steps", "5"]
    design = ["--error-box", "0:0,0:0", "--mu-range", "0.2:0.2", "--bounds", "KX=1:2,KTHETA=1e3:1e4,LC=0:0",
              "--depth-max", "3", "--steps", "5", "--box-points", "2", "--reference-points", "2",
              "--global-evaluations", "2", "--local-evaluations", "2"]
    for name, field in fields.items():
        c.append(Case(["insert"] + run + ["--parts", name, "--json", d + "/p.json"], 2, out=d + "/p.json",
                      check=names_entry(field)))
        c.append(Case(["envelope", "--mode", "three-point-outer", "--depth", "5", "--k-range", "0:2", "--parts", name,
                       "--json", d + "/p.json"], 2, out=d + "/p.json", check=names_entry(field)))
        c.append(Case(["design"] + design + ["--parts", name, "--json", d + "/p.json"], 2, out=d + "/p.json",
                      check=names_entry(field)))
    for argv in (["insert"] + run + ["--chamfer", "0.2"], ["insert"] + run + ["--D", "10"],
                 ["insert"] + run + ["--geometry", "holes.toml"], ["insert"] + run + ["--error", "5,0"],
                 ["insert"] + run + ["--error", "nan,0"], ["insert", "--compliance", "1e20,1e4,0", "--depth-max", "5"],
                 ["insert", "--compliance", "10,1e4,0", "--depth-max", "1e300"],
                 ["insert"] + run + ["--svg", "parts.toml"],
                 ["design"] + design + ["--chamfer", "0.2"], ["design"] + design + ["--mu", "0.3"]):
        c.append(Case(argv + good + (["--json", d + "/p.json"] if "--svg" not in argv else []), 2,
                      out=d + "/p.json"))
    c.append(Case(["insert"] + run + good + ["--json", d + "/p.json", "--csv", d + "/p.csv"], 0, out=d + "/p.json"))
    c.append(Case(["insert"] + run + good + ["--json", "-"], 2, stdout="/dev/full", label="insert --parts to /dev/full"))
    return c


ROW_STUDY = "mu = 0.2\ndepth = 2.0\n[[peg]]\nx = -12.0\nr = 3.0\n[[peg]]\nx = 0.0\n" \
            "r = { dist = \"uniform\", lo = 2.49, hi = 2.5 }\n[[peg]]\nx = 12.0\nr = 3.0\n" \
            "[[hole]]\nx = -12.0\nR = 3.02\n[[hole]]\nx = { dist = \"normal\", mean = 0.0, sd = 0.005 }\n" \
            "R = 2.53\n[[hole]]\nx = 12.0\nR = 3.02\n"


def cases_tolerance_rows(d):
    """Issue 23: tolerance studies of a row of pegs ([[peg]]/[[hole]] with laws). Every hostile study
    exits 2 naming its entry or key and writes no report; what rows do not have yet (--shard, --csv,
    figures, merging a partial of a row study) is refused saying so; the good study runs."""
    import json
    top, entries = ROW_STUDY.split("[[peg]]", 1)
    entries = "[[peg]]" + entries
    peg, hole = "[[peg]]\nx = {}\nr = {}\n", "[[hole]]\nx = {}\nR = {}\n"
    fixed = ROW_STUDY.replace('{ dist = "uniform", lo = 2.49, hi = 2.5 }', "2.5").replace(
        '{ dist = "normal", mean = 0.0, sd = 0.005 }', "0.01")
    studies = {  # name -> (text, what the message must name)
        "row-nan.toml": (ROW_STUDY.replace("x = 0.0", "x = nan"), "peg2.x"),
        "row-inf-law.toml": (ROW_STUDY.replace("hi = 2.5", "hi = inf"), "peg2.r"),
        "row-neg-r.toml": (ROW_STUDY.replace("lo = 2.49", "lo = -1"), "peg2.r"),
        "row-reversed.toml": (ROW_STUDY.replace("lo = 2.49, hi = 2.5", "lo = 2.5, hi = 2.49"), "peg2.r"),
        "row-missing-R.toml": (ROW_STUDY.replace("R = 2.53\n", ""), "hole2.R"),
        "row-string-x.toml": (ROW_STUDY.replace("x = 12.0", "x = '12'", 1), "peg3.x"),
        "row-no-mu.toml": (ROW_STUDY.replace("mu = 0.2\n", ""), "mu"),
        "row-no-depth.toml": (ROW_STUDY.replace("depth = 2.0\n", ""), "depth"),
        "row-zero-depth.toml": (ROW_STUDY.replace("depth = 2.0", "depth = 0.0"), "depth"),
        "row-mu-law.toml": (ROW_STUDY.replace("mu = 0.2", "mu = { dist = 'normal', mean = 0.2, sd = 0.1 }"), "mu"),
        "row-sp.toml": ("sp = 30.0\n" + ROW_STUDY, "sp"),
        "row-D.toml": ("D = 10.0\n" + ROW_STUDY, "D"),
        "row-theta0.toml": ("theta0 = 0.001\n" + ROW_STUDY, "theta0"),
        "row-eps0.toml": ("eps0 = 0.001\n" + ROW_STUDY, "eps0"),
        "row-compliance.toml": (top + "[compliance]\nkx = 10.0\n" + entries, "compliance"),
        "row-wrench.toml": (top + "[wrench]\nX = 0.0\nY = 0.0\n" + entries, "wrench"),
        "row-chamfer.toml": (ROW_STUDY.replace("R = 2.53", "R = 2.53\nchamfer = 0.1"), "hole2.chamfer"),
        "row-entry-key.toml": (ROW_STUDY.replace("r = 3.0", "r = 3.0\ncolour = 1", 1), "peg1"),
        "row-escape-key.toml": ("\"\\u001b[2J\" = 1\n" + ROW_STUDY, "\\x1b"),  # a TOML escape: the key holds ESC
        "row-unequal.toml": (ROW_STUDY + peg.format(30, 1), "hole"),
        "row-seventeen.toml": (top + "".join(peg.format(10 * i, 1) for i in range(17)) +
                               "".join(hole.format(10 * i, 1.1) for i in range(17)), "peg"),
        # Parts without spread that cannot be assembled are refused (with spread they are an outcome).
        "row-overlap.toml": (fixed.replace("x = 12.0\nR", "x = 0.5\nR"), "hole3.x"),
        "row-wide-peg.toml": (fixed.replace("R = 3.02", "R = 2.9", 1), "hole1.R"),
        "row-not-table.toml": (top + "peg = 3\n", "peg"),
        "row-entry-not-table.toml": (top + "hole = [1]\n" + entries.split("[[hole]]")[0], "hole"),
        "row-samples.toml": ("samples = 0\n" + ROW_STUDY, "samples"),
    }

    c = []
    for name, (_text, field) in studies.items():
        c.append(Case(["tolerance", name, "--samples", "50", "--json", d + "/r.json"], 2, out=d + "/r.json",
                      check=names_entry(field)))
    for flags, flag in [(["--shard", "0/2", "--json", d + "/r.json"], "--shard"),
                        (["--csv", d + "/r.csv"], "--csv"), (["--svg", d + "/r.svg"], "--svg"),
                        (["--png", d + "/r.png"], "--png")]:
        c.append(Case(["tolerance", "row.toml", "--samples", "50"] + flags, 2, out=flags[-1], check=names_entry(flag)))
    # A partial whose study is a row study: merge refuses it (rows are not sharded yet).
    partial = {"format": "dualpeg-tolerance-partial", "version": 1, "study_source": "row.toml",
               "study_toml": ROW_STUDY, "samples": 10, "seed": 1, "shard_count": 1, "shards": [0], "tally": {}}
    c.append(Case(["tolerance", "merge", "row-part.json", "--json", d + "/r.json"], 2, out=d + "/r.json",
                  check=names_entry("run whole")))

    def is_row_report(_d, _out, _err):
        with open(_d + "/r.json") as f:
            got = json.load(f)
        names_ok = [e["input"] for e in got["sensitivity"]["ranking"]] == ["hole2.x", "peg2.r"] or \
            sorted(e["input"] for e in got["sensitivity"]["ranking"]) == ["hole2.x", "peg2.r"]
        return None if got["study"]["kind"] == "row" and got["samples"] == 200 and names_ok else "not the row report"
    for threads in ("1", "2"):
        c.append(Case(["tolerance", "row.toml", "--samples", "200", "--threads", threads, "--json", d + "/r.json"],
                      0, out=d + "/r.json", check=is_row_report))
    if os.path.isdir(d):
        for name, (text, _field) in {**studies, "row.toml": (ROW_STUDY, "")}.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        with open(os.path.join(d, "row-part.json"), "w") as f:
            json.dump(partial, f)
    return c


def cases_diagram_rows(d):
    """diagram --parts F --depth L (issue 23): every hostile parts file exits 2 naming its entry
    and writes no file (JSON, CSV, SVG); mixing with the dual-peg options, a bad depth or tilt
    sign, a paper mode for three pegs, a ratio the state has not, and a state without a line
    (a peg leaving its hole) are refused; the good file runs."""
    c = []
    fields = {"parts-nan.toml": "peg2.x", "parts-no-mu.toml": "mu", "parts-zero.toml": "peg",
              "parts-overlap-holes.toml": "hole2.x", "parts-miss.toml": "hole2.x",
              "parts-unknown-escape.toml": "\\x1b", "parts-tiny.toml": "peg2.r"}

    for name, field in fields.items():
        for out in ("--json", "--csv", "--svg"):
            path = d + ("/r.svg" if out == "--svg" else "/r.txt")
            c.append(Case(["diagram", "--parts", name, "--depth", "2", out, path], 2, out=path, check=names_entry(field)))
    good = ["--parts", "parts.toml"]
    for argv in (["--depth", "2", "--mu", "0.3"], ["--depth", "2", "--D", "10"], ["--depth", "2", "--l", "2"],
                 ["--depth", "2", "--geometry", "holes.toml"], ["--depth", "2", "--any-spacing"], [],
                 ["--depth", "0"], ["--depth", "-1"], ["--depth", "nan"], ["--depth", "inf"], ["--depth", "1e-320"],
                 ["--depth", "\x1b[2J"], ["--depth", "2", "--tilt-sign", "0"], ["--depth", "2", "--mode", "four-point"],
                 ["--depth", "2", "--mode", "auto", "--k", "2"], ["--depth", "2", "--q", "inf"],
                 ["--depth", "1e-9"], ["--depth", "2", "--json", "parts.toml"]):
        c.append(Case(["diagram"] + argv + good + (["--json", d + "/r.json"] if "--json" not in argv else []), 2,
                      out=d + "/r.json"))
    c.append(Case(["diagram", "--depth", "2", "--mode", "two-point-inner"], 2))
    c.append(Case(["diagram", "--depth", "2"] + good + ["--json", "-", "--csv", "-"], 2))
    for out in (["--json", d + "/r.json"], ["--csv", d + "/r.json"], ["--tilt-sign", "-", "--json", d + "/r.json"]):
        c.append(Case(["diagram", "--depth", "2"] + good + out, 0, out=d + "/r.json"))
    c.append(Case(["diagram", "--depth", "2"] + good + ["--json", "-"], 2, stdout="/dev/full",
                  label="diagram parts to /dev/full"))
    # classify --parts: the same refusals, and the ranges (the paper modes' guaranteed region).
    wrench = ["--wrench", "1,10,3"]
    for name, field in list(fields.items())[:3]:
        c.append(Case(["classify", "--parts", name, "--depth", "2"] + wrench + ["--json", d + "/r.json"], 2,
                      out=d + "/r.json", check=names_entry(field)))
    for argv in (["--depth", "2", "--k-range", "0:1"], ["--depth", "2", "--mu-range", "0.1:0.2"], [],
                 ["--depth", "2", "--D", "10"], ["--depth", "0"], ["--depth", "1e-9"],
                 ["--depth", "2", "--tilt-sign", "x"]):
        c.append(Case(["classify"] + argv + good + wrench + ["--json", d + "/r.json"], 2, out=d + "/r.json"))
    c.append(Case(["classify", "--depth", "2", "--D", "10.05"] + wrench, 2))
    c.append(Case(["classify", "--depth", "2"] + good + ["--wrench", "nan,10,3", "--json", d + "/r.json"], 2,
                  out=d + "/r.json"))
    c.append(Case(["classify", "--depth", "2"] + good + wrench + ["--json", d + "/r.json"], 0, out=d + "/r.json"))
    c.append(Case(["classify", "--depth", "2"] + good + ["--csv", "-", "--out", d + "/r.csv"], 0, out=d + "/r.csv",
                  stdin=d + "/w.csv"))
    return c


# Issue 20, items 10, 15, 16, 17: sensor columns, the tool's weight, decimals in contact sets,
# the compliance box's quantities.
def misc_files():
    return {
    "ft-dup.csv": "time,Fx,Fy,Fz,Tx,Ty,Tz,FZ\n0,0.1,0,5,0,0.01,0,5\n",
    "ft-duptime.csv": "time,Fx,Fy,Fz,Tx,Ty,Tz,Time\n0,0.1,0,5,0,0.01,0,1\n",
    "contacts-decimal.toml": CONTACT_SET.replace('x = "-Sp/2 - r"', 'x = "-0.5*Sp - 1.0*r"'),
    "contacts-13digits.toml": CONTACT_SET.replace('z = "0"', 'z = "0.1234567890123"'),
    "contacts-exponent.toml": CONTACT_SET.replace('z = "0"', 'z = "1e99999999"'),
    "contacts-float-name.toml": CONTACT_SET.replace('z = "0"', 'z = "r1e3"'),
    }


def cases_misc(d):
    c = []
    sensor = ["classify", "--mode", "two-point-inner", "--sensor", d + "/ft.csv", "--sensor-offset", "120",
              "--out", d + "/v.csv"]
    for bad in ["tiem", "Fx,", "\x1b[2J"]:
        c.append(Case(with_value(sensor, "--sensor-time-column", bad), 2, out=d + "/v.csv"))
    c.append(Case(with_value(sensor, "--sensor-time-column", "time"), 0, out=d + "/v.csv"))
    for log in ["ft-dup.csv", "ft-duptime.csv"]:
        c.append(Case(with_value(sensor, "--sensor", d + "/" + log), 2, out=d + "/v.csv"))
    for mass, com in [("1e308", "0,0,0"), ("1e300", "1e10,0,0"), ("1e307", "1e300,0,0")]:
        c.append(Case(sensor + ["--tool-mass", mass, "--tool-com", com], 2, out=d + "/v.csv"))
    c.append(Case(sensor + ["--tool-mass", "1e6", "--tool-com", "0,0,-50"], 0, out=d + "/v.csv"))
    for bad in ["13digits", "exponent", "float-name"]:
        c.append(Case(["wedge", "--contacts", d + "/contacts-" + bad + ".toml"], 2))
    c.append(Case(["wedge", "--contacts", d + "/contacts-decimal.toml", "--json", d + "/w.json"], 0,
                  out=d + "/w.json"))
    design = ["design", "--D", "10.05", "--chamfer", "0.5", "--error-box", "-0.3:0.3,-0.002:0.002",
              "--mu-range", "0.15:0.25", "--depth-max", "6"]
    for bad in ["KX=1:100,KTHETA=1e2:1e5,LC=-1:60", "KX=1:100,KTHETA=1e2:1e5,LC=0:inf",
                "KX=0:100,KTHETA=1e2:1e5,LC=0:60", "KX=1:inf,KTHETA=1e2:1e5,LC=0:60",
                "KX=1:100,KTHETA=-1:1e5,LC=0:60", "KX=1:100,KTHETA=1e2:nan,LC=0:60"]:
        c.append(Case(design + ["--bounds", bad], 2))
    return c


def cases_python(d):
    """The argument vectors dualpeg.tolerance() now gives the command (flags, then `--`
    and the study path, so a path starting with `-` is a path), the capped read of the
    study through them, and the sensor pose the module refuses as the command does
    (offset with origin). The Python-only classes (complex arrays, bool or fractional
    counts, Ctrl-C in a long call) are in tests/python/test_arguments.py and
    test_interrupt.py: they are not argument vectors of the command."""
    c = []
    local = ["tolerance", "--json", "-", "--threads", "1", "--samples", "50"]
    c.append(Case(local + ["--", d + "/study.toml"], 0))
    for bad in ["-nope.toml", "--samples", "-", "/dev/zero", d, d + "/big.toml", "nope.toml"]:
        c.append(Case(local + ["--", bad], 2))
    shard = ["tolerance", "--shard", "0/3", "--json", d + "/p.json", "--samples", "50"]
    c.append(Case(shard + ["--", d + "/study.toml"], 0, out=d + "/p.json"))
    c.append(Case(shard + ["--", "-study.toml"], 2, out=d + "/p.json"))
    c.append(Case(["classify", "--mode", "two-point-inner", "--sensor", d + "/ft.csv", "--sensor-offset", "1",
                   "--sensor-origin", "0,0,1", "--out", d + "/v.csv"], 2, out=d + "/v.csv"))
    return c


def cases_states(d):
    """Issue 20, item 6: sweep sizes. Counts beyond the one range (2 ... 100000, CLI and Python)
    are refused before any work and leave no file; a large sweep streams to its files."""
    c = []
    sweep = ["states"] + HOLES + ["--depth-range", "1:5"]
    for bad in ["100001", "3000000", "10000000", "1e7", "1e18", "18446744073709551615", "2^20"]:
        c.append(Case(sweep + ["--samples", bad, "--json", d + "/big.json"], 2, out=d + "/big.json"))
    c.append(Case(sweep + ["--samples", "20000", "--json", d + "/big.json", "--csv", d + "/big.csv"], 0,
                  out=d + "/big.json"))
    # A depth out of scale with the pegs (depth/r outside 1e-12 .. 1e12): 1e300 used to give
    # "no contact" at theta = 0, for two pegs and rows alike.
    def out_of_scale(_d, _out, err):
        return None if "out of scale" in err else "does not say the depth is out of scale"
    for argv in (["states"] + HOLES + ["--depth", "1e300"], ["states"] + HOLES + ["--depth", "1e-300"],
                 ["states"] + HOLES + ["--depth-range", "1e299:1e300", "--samples", "3"],
                 ["states", "--parts", "parts.toml", "--depth", "1e300"],
                 ["states", "--parts", "parts.toml", "--depth-range", "1e-300:1", "--samples", "3"],
                 ["wedge", "--parts", "parts.toml", "--depth", "1e300"],
                 ["diagram", "--parts", "parts.toml", "--depth", "1e300"]):
        c.append(Case(argv + ["--json", d + "/s.json"], 2, out=d + "/s.json", check=out_of_scale))
    return c


FIXED_STUDY = "samples = 10\nseed = 1\nsp = 30.0\nsh = 30.0\nd = 10.0\nD = 10.05\nmu = 0.2\ndepth = 5.0\n"


def fixed_partial(i):
    """Shard i of 2 of FIXED_STUDY, written by hand: every one of its 5 samples is inserted untilted, its
    wedging-free depth 5 in the last of 100 depth bins; every input is fixed, so no decile counts."""
    t = {"samples": 5, "outcomes": [0, 5, 0, 0, 0], "no_entry": [0, 0, 0], "two_points": 0,
         "two_point_min": 0.0, "two_point_max": 0.0, "depth_wedges": [0] * 100, "depth_no_wedge": [0] * 100,
         "depth_target": [0] * 99 + [5], "by_bin": [[[0] * 5 for _ in range(10)] for _ in range(12)]}
    return {"format": "dualpeg-tolerance-partial", "version": 1, "study_source": "fixed.toml",
            "study_toml": FIXED_STUDY, "samples": 10, "seed": 1, "shard_count": 2, "shards": [i], "tally": t}


def cases_tolerance_counts(d):
    """Issue 20 items 8, 9, 12, 14: one range for every sample count (1 to 2^53) through every command, one
    exact grammar for counts, seeds and --shard, a study file's counts blamed on its key, merge trusting
    no count inside a part, and a study with every input fixed asked for figures. The study files and
    partials are written here, into the case's directory (when it exists: the first call only counts)."""
    import json
    c = []
    files = {"fixed.toml": FIXED_STUDY, "p0.json": json.dumps(fixed_partial(0)),
             "p1.json": json.dumps(fixed_partial(1))}
    for name, line in [("zero", "samples = 0"), ("negative", "samples = -1"), ("wide", "samples = 18446744073709551616"),
                       ("half", "samples = 2.5"), ("bool", "samples = true"), ("hex", 'samples = "0x10"'),
                       ("seed-neg", "seed = -1"), ("seed-float", "seed = 1e19"), ("seed-wide", "seed = 18446744073709551616")]:
        files[f"counts-{name}.toml"] = FIXED_STUDY.replace("samples = 10" if "samples" in line else "seed = 1", line)
    files["counts-seed-max.toml"] = FIXED_STUDY.replace("seed = 1", "seed = 18446744073709551615  # 2^64 - 1")
    files["counts-seed-string.toml"] = FIXED_STUDY.replace("seed = 1", 'seed = "1e19"')

    def broken(name, change):
        j = fixed_partial(1)
        change(j)
        files[f"bad-{name}.json"] = json.dumps(j)
        c.append(Case(["tolerance", "merge", d + "/p0.json", d + f"/bad-{name}.json", "--json", d + "/m.json"], 2,
                      out=d + "/m.json"))

    fixed = d + "/fixed.toml"
    # Sample counts beyond the one range, through every command that takes one.
    for wide in ["18446744073709551615", "18446744073709547520", "9007199254740993", "1e300"]:
        c.append(Case(["tolerance", fixed, "--samples", wide, "--json", d + "/r.json"], 2, out=d + "/r.json"))
        c.append(Case(["states"] + HOLES + ["--depth-range", "1:5", "--samples", wide], 2))
        c.append(Case(["envelope", "--mode", "two-point-inner", "--k-range", "0:1", "--samples", wide], 2))
        c.append(Case(["verify", "--samples", wide], 2))
    # One grammar: exact beyond 2^53, the same maximum for every bad seed, --shard as every count.
    for bad in ["-1", "18446744073709551616", "1e20", "1.5", "-0.5e1"]:
        c.append(Case(["tolerance", fixed, "--seed", bad], 2))
    for bad in ["1e9/1e9", "0/1e10", "0.5/2", "0/inf"]:
        c.append(Case(["tolerance", fixed, "--shard", bad, "--json", d + "/s.json"], 2, out=d + "/s.json"))
    c.append(Case(["tolerance", fixed, "--seed", "1e19", "--json", d + "/r.json"], 0, out=d + "/r.json"))
    c.append(Case(["tolerance", fixed, "--shard", "0/1e3", "--json", d + "/s.json"], 0, out=d + "/s.json"))
    # The study file's counts: refused naming the file's key; a seed up to 2^64 - 1 read.
    for name in ["zero", "negative", "wide", "half", "bool", "hex", "seed-neg", "seed-float", "seed-wide"]:
        c.append(Case(["tolerance", d + f"/counts-{name}.toml", "--samples", "10", "--json", d + "/r.json"], 2,
                      out=d + "/r.json"))
    for name in ["seed-max", "seed-string"]:
        c.append(Case(["tolerance", d + f"/counts-{name}.toml", "--json", d + "/r.json"], 0, out=d + "/r.json"))
    # Every input fixed: nothing to draw by input decile; said before the work.
    for opt, ext in [("--svg", ".svg"), ("--png", ".png")]:
        c.append(Case(["tolerance", fixed, opt, d + "/f" + ext], 2, out=d + "/f" + ext))
        c.append(Case(["tolerance", "merge", d + "/p0.json", d + "/p1.json", opt, d + "/f" + ext], 2,
                      out=d + "/f" + ext))
    # Merge: the hand-made parts are accepted; each broken relation or key is refused.
    c.append(Case(["tolerance", "merge", d + "/p0.json", d + "/p1.json", "--json", d + "/m.json"], 0,
                  out=d + "/m.json"))
    tally = lambda j: j["tally"]  # noqa: E731
    broken("negative", lambda j: tally(j)["outcomes"].__setitem__(1, -5))
    broken("huge", lambda j: tally(j)["outcomes"].__setitem__(1, 1e300))
    broken("string", lambda j: tally(j)["outcomes"].__setitem__(1, "5"))
    broken("unsummed", lambda j: tally(j)["outcomes"].__setitem__(2, 1))
    broken("no-entry", lambda j: tally(j)["no_entry"].__setitem__(0, 1))
    broken("min", lambda j: tally(j).update(two_point_min=-1.0))
    broken("extremes", lambda j: tally(j).update(two_point_max=1.0))
    broken("bin", lambda j: tally(j)["depth_target"].__setitem__(99, 6))
    broken("decile", lambda j: tally(j)["by_bin"][0][0].__setitem__(1, 5))
    broken("bins", lambda j: tally(j).update(depth_target=[5]))
    broken("key", lambda j: j.update(comment="x"))
    broken("tally-key", lambda j: tally(j).update(verdicts=[0] * 5))
    broken("missing", lambda j: j.pop("seed"))
    broken("study", lambda j: j.update(study_toml="sp = ["))
    broken("study-invalid", lambda j: j.update(study_toml=FIXED_STUDY.replace("mu = 0.2", "mu = -0.2")))
    broken("version", lambda j: j.update(version=2))
    broken("shards", lambda j: j.update(shards=[1, 1]))
    broken("shard-samples", lambda j: j.update(samples=12))  # shard 1 of 2 of 12 holds 6, the tally 5
    broken("samples-zero", lambda j: j.update(samples=0))
    if os.path.isdir(d):
        for name, text in files.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
    return c


def cases_stepsolver(d):
    """`insert --solver`: an unknown solver name, and a flag that belongs to Ipopt given with the
    active-set solver (it would be ignored), are refused naming the flag; both solvers run."""
    c = []
    run = INSERT + ["--json", d + "/s.json"]
    for bad in ["newton", "", "Ipopt", "active_set", "\x1b[2J"]:
        c.append(Case(run + ["--solver", bad], 2, out=d + "/s.json"))
    c.append(Case(run + ["--solver", "active-set", "--ipopt-max-iterations", "5"], 2, out=d + "/s.json"))
    c.append(Case(run + ["--solver", "active-set", "--ipopt-every-step"], 2, out=d + "/s.json"))
    for ok in ["active-set", "ipopt"]:
        c.append(Case(run + ["--solver", ok, "--minimise-every-step"], 0, out=d + "/s.json"))
    return c


def cases_tolerance_laws(d):
    """Issue 21: the study file's laws come from one table (lib tolerance_laws.hpp). For each law, each of
    its keys missing, not a number or not finite, a key it does not take, and `dist` not a string are
    refused naming the input; each law given well is accepted and the --json report writes it back under
    the same keys (the reader and the report share the table)."""
    import json
    c = []
    laws = {"fixed": {"value": "0.001"}, "normal": {"mean": "0.0", "sd": "0.001"},
            "uniform": {"lo": "-0.002", "hi": "0.002"}}
    files = {}

    def names_theta0(_d, _out, err):
        return None if ": theta0: " in err else "the message does not name theta0"

    def study(name, law):
        files[name] = FIXED_STUDY + "theta0 = { " + law + " }\n"
        return d + "/" + name

    def written_back(dist, keys):
        def check(_d, _out, _err):
            with open(_d + "/r.json") as f:
                got = json.load(f)["study"]["inputs"]["theta0"]
            want = {"dist": dist, **{k: float(v) for k, v in keys.items()}}
            return None if all(got.get(k) == v for k, v in want.items()) else f"theta0 written as {got}"
        return check

    for dist, keys in laws.items():
        given = ", ".join(f"{k} = {v}" for k, v in keys.items())
        c.append(Case(["tolerance", study(f"law-{dist}.toml", f'dist = "{dist}", {given}'), "--json",
                       d + "/r.json"], 0, out=d + "/r.json", check=written_back(dist, keys)))
        for key in keys:
            for bad, what in [(None, "missing"), ('"x"', "string"), ("nan", "nan"), ("inf", "inf")]:
                law = ", ".join([f'dist = "{dist}"'] + [f"{k} = {bad if k == key else v}" for k, v in keys.items()
                                                        if k != key or bad is not None])
                c.append(Case(["tolerance", study(f"law-{dist}-{key}-{what}.toml", law),
                               "--json", d + "/r.json"], 2, out=d + "/r.json", check=names_theta0))
        c.append(Case(["tolerance", study(f"law-{dist}-extra.toml", f'dist = "{dist}", {given}, tol = 1'),
                       "--json", d + "/r.json"], 2, out=d + "/r.json", check=names_theta0))
    for name, law in [("truncate-scalar", 'dist = "normal", mean = 0.0, sd = 0.001, truncate = 1'),
                      ("truncate-empty", 'dist = "normal", mean = 0.0, sd = 0.001, truncate = [1, 1]'),
                      ("dist-number", "dist = 3"), ("dist-unknown", 'dist = "Fixed", value = 0'),
                      ("dist-band-as-law", 'dist = "band", value = 0')]:
        c.append(Case(["tolerance", study(f"law-{name}.toml", law), "--json", d + "/r.json"], 2,
                      out=d + "/r.json", check=names_theta0))
    if os.path.isdir(d):
        for name, text in files.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
    return c


def cases_envelope(d):
    """The envelope study in lib (its words are enums at the option), and Ipopt from several
    threads: an unknown --solver / --nlopt-global word is refused naming the flag; the Ipopt ->
    NLopt fallback answers (exit 0, said on stderr and in the JSON); a study with a compliance on
    4 threads runs its insertions at once (it crashed in MUMPS without the Ipopt lock)."""
    c = []
    env = ["envelope", "--mode", "four-point", "--k-range", "0:inf", "--q-range", "0:inf", "--json",
           d + "/e.json"]
    for flag in ["--solver", "--nlopt-global"]:
        for bad in ["Both", "", "ipopt,nlopt", "direct_l", "\x1b[2J"]:
            c.append(Case(env + [flag, bad], 2, out=d + "/e.json"))

    def fell_back(d_, out, err):
        return None if "note: Ipopt failed" in err else "no fallback note on stderr"
    c.append(Case(env + ["--mu-range", "0.01:10", "--samples", "21", "--solver", "ipopt"], 0,
                  out=d + "/e.json", check=fell_back))
    wrist = os.path.join(ROOT, "examples/tolerance/dowel-pins-h7h6-wrist.toml")
    c.append(Case(["tolerance", wrist, "--samples", "100", "--threads", "4", "--json", d + "/t.json"], 0,
                  out=d + "/t.json"))
    return c

def cases_insertion(d):
    """`insert`: compliance scales too far apart to compute with (a stiffness ratio Kθ/(Kx·r²) or Lc/r
    beyond 1e-12 .. 1e12) are refused naming the field; a jam's last step is no equilibrium: its JSON
    has "fz": null and no normal forces, and the summary says the force is unbounded."""
    import json
    c = []
    run = INSERT + ["--json", d + "/i.json"]
    for bad in ["1e20,1e4,50", "1e-3,1e20,50", "1e300,1,0", "10,1e4,1e14"]:
        c.append(Case(with_value(run, "--compliance", bad), 2, out=d + "/i.json"))

    def jam_check(_d, out, _err):
        doc = json.loads(out)
        last = doc["steps"][-1]
        if doc["summary"]["outcome"] != "jammed":
            return "not jammed: " + doc["summary"]["outcome"]
        if last["wrench"]["fz"] is not None or last["balance_residual"] is not None:
            return "the jam step reports an fz or a balance residual"
        if any(f["normal"] is not None for f in last["forces"]) or not doc["summary"]["fz_unbounded_at_end"]:
            return "the jam step reports normal forces, or the summary does not say unbounded"
        return None
    jam = ["insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,4000", "--error", "-20,0.005",
           "--depth-max", "15", "--steps", "300", "--json", "-"]
    c.append(Case(jam, 0, check=jam_check, label="insert: a jam's last step has fz null"))
    # A zero-width fit of unequal clearances lies right of 0 (at x = 0.002): a landing beside it does
    # not enter (refused naming the flag, no output); typed in decimals a zero-width fit that misses by
    # round-off (40.02 - 40 against 0.001 + 0.019) fits.
    beside = ["insert", "--mu", "0.2", "--r1", "5", "--r2", "4", "--sp", "30", "--sh", "30.02", "--R1", "5.012",
              "--R2", "4.008", "--compliance", "20,1e5,0", "--error", "0.001,0.002", "--depth-max", "10",
              "--json", d + "/z.json"]
    c.append(Case(beside, 2, out=d + "/z.json", label="insert: a landing beside a one-offset fit"))
    # A depth out of scale with the pegs (depth_max/r outside 1e-12 .. 1e12) names the flag, no file.
    for bad in ["1e-300", "1e14"]:
        c.append(Case(with_value(INSERT, "--depth-max", bad) + ["--json", d + "/i.json"], 2, out=d + "/i.json"))
    c.append(Case(["insert", "--mu", "0.2", "--r1", "5", "--r2", "5", "--sp", "40", "--sh", "40.02", "--R1",
                   "5.001", "--R2", "5.019", "--compliance", "20,1e5,0", "--error=-0.009,-0.002", "--depth-max",
                   "5", "--steps", "10", "--json", "-"], 0, label="insert: a zero-width fit missed by round-off"))
    return c


def cases_errors(d):
    """Fields (errors.hpp): the library names an input by its own name, the command prints its
    flag (cli/support/spelling.hpp). A refusal from the library's check names the flag, never the
    library's name of the field (a field missing from the command's table would show it); an
    option word is refused by its one table naming the flag."""
    c = []
    library_names = ("error_box", "bounds.", "mu_range", "box_points", "error.eps0", "any_spacing",
                     "depth_max", "ipopt_iterations", "reference_points")

    def names_flag(flag):
        def check(_d, _out, err):
            if flag not in err:
                return f"does not name {flag}"
            leaked = [n for n in library_names if n in err]
            return f"names the library's field {leaked[0]}" if leaked else None
        return check
    design = ["design", "--D", "10.05", "--chamfer", "0.5", "--mu-range", "0.15:0.25", "--depth-max", "6",
              "--bounds", "KX=1:100,KTHETA=1e2:1e5,LC=0:60", "--json", d + "/d.json"]
    for box, flag in [("0.3:-0.3,0:0.001", "--error-box EPS:"), ("0:0.1,0.002:-0.002", "--error-box THETA:"),
                      ("-2:2,0:0.001", "--error-box corner"), ("nan:1,0:0", "--error-box EPS")]:
        c.append(Case(design + ["--error-box=" + box], 2, out=d + "/d.json", check=names_flag(flag)))
    ok_box = ["--error-box=-0.3:0.3,0:0.001"]
    for flag, bads in [("--solver", ["all", "NLOPT", "\x1b[2J"]), ("--objective", ["mean-fz", "\x1b[2J"]),
                       ("--bounds", ["KX=1:10,KY=1:10,LC=0:1", "KX=1:10,KX=1:10,LC=0:1", "kx=1:10,ktheta=1:10,lc=0:1"])]:
        for bad in bads:
            c.append(Case(design + ok_box + [flag, bad], 2, out=d + "/d.json", check=names_flag(flag)))
    c.append(Case(with_value(INSERT, "--error", "3,0") + ["--json", d + "/i.json"], 2, out=d + "/i.json",
                  check=names_flag("(--error EPS0)")))
    c.append(Case(["diagram", "--mode", "two-point-outer"] + GEOM + ["--json", d + "/g.json"], 2,
                  out=d + "/g.json", check=names_flag("--any-spacing")))
    states = ["diagram", "--mode", "auto", "--D", "10.05", "--mu", "0.2", "--l", "5", "--d", "10", "--sp", "30",
              "--sh", "30", "--json", d + "/g.json"]
    sensor = ["classify", "--mode", "two-point-inner", "--sensor", d + "/ft.csv", "--sensor-offset", "120",
              "--out", d + "/v.csv"]
    for argv, flag, out in [(states, "--tilt-sign", "/g.json"), (sensor, "--sensor-reports", "/v.csv"),
                            (sensor, "--torque-unit", "/v.csv"), (sensor, "--length-unit", "/v.csv")]:
        for bad in ["x", "\x1b[2J"]:
            c.append(Case(argv + [flag, bad], 2, out=d + out, check=names_flag(flag)))
    return c


def prepare(d):
    os.makedirs(os.path.join(d, "ro"))
    os.chmod(os.path.join(d, "ro"), 0o500)
    files = {
        "file.txt": "x",
        "bin.toml": "\x00\xff\xfe" * 100,
        "deep.toml": "mu = " + "[" * 10000 + "]" * 10000 + "\n",
        "big.toml": "# " + "x" * (5 << 20) + "\n",
        "unknown.toml": "mu = 0.2\nl = 5\nd = 10\nsp = 30\nsh = 30.02\nspeed = 3\n",
        "nan.toml": "mu = nan\nl = 5\nd = 10\nsp = 30\nsh = 30.02\n",
        "tiny.toml": "mu = 0.2\nl = 1e-16\nd = 10\nsp = 30\nsh = 30.02\n",
        "w.csv": "fx,fz,m\n0,10,0\n1,10,300\n",
        "bom.csv": "\ufefffx,fz,m\r\n\"0\",10,0\r\n",
        "garbage-rows.csv": "fx,fz,m\n1,2\nabc,1,1\n=cmd|' /c calc'!A0,10,0\n1,1e-320,1\n1,0,1\n\x00\x01,\x02\n",
        "dup.csv": "fx,fz,fx,m\n1,2,3,4\n",
        "longline.csv": "1," + "9" * 70000 + ",3\n",
        "noheadercol.csv": "fx,fz,moment\n1,2,3\n",
        "holes.toml": "mu = 0.2\nd = 10\nsp = 30\nsh = 29.98\nD = 10.05\n",
        "holes-nan.toml": "mu = 0.2\nd = 10\nsp = 30\nsh = 29.98\nD = nan\n",
        "holes-overlap.toml": "mu = 0.2\nd = 10\nsp = 11\nsh = 11\nD = 11.5\n",
        "contacts.toml": CONTACT_SET,
        "contacts-unknown.toml": CONTACT_SET + "colour = 'red'\n",
        "contacts-nan.toml": CONTACT_SET.replace('z = "0"', 'z = "nan"'),
        "contacts-none.toml": "name = 'empty'\n",
        "contacts-inject.toml": CONTACT_SET.replace('z = "0"', 'z = "system(\'touch PWNED\')"'),
        "contacts-deepexpr.toml": CONTACT_SET.replace('z = "0"', 'z = "' + "(" * 20000 + "1" + ")" * 20000 + '"'),
        "contacts-many.toml": "name = 'many'\n" + "[[contact]]\nname = 'f'\nx = '1'\nz = '0'\nn = 1\n" * 5000,
        "study.toml": STUDY,
        "study-unknown-dist.toml": STUDY.replace('dist = "normal"', 'dist = "cauchy"'),
        "study-negative-sd.toml": STUDY.replace("sd = 0.03", "sd = -0.03"),
        "study-no-mass.toml": STUDY.replace("truncate = [0.05, 0.3]", "truncate = [0.5, 0.6]"),
        "study-nan.toml": STUDY.replace("depth = 8.0", "depth = nan"),
        "study-unknown-key.toml": STUDY + "speed = 3\n",
        "study-cannot-enter.toml": STUDY.replace('D = 10.05', 'D = 10.0001').replace("sh = 30.0", "sh = 31.0"),
        "deep.json": "[" * 20000 + "]" * 20000,
        "part-bad.json": "{\"shard\": ",
        "part-wrongtype.json": "{\"shard\": \"x\", \"counts\": [1, 2]}",
        "ft.csv": "time,Fx,Fy,Fz,Tx,Ty,Tz\n" + "".join(f"{i / 1000:.3f},0.1,0,5,0,0.01,0\n" for i in range(50)),
    }
    files.update(misc_files())
    files.update(parts_files())
    for name, text in files.items():
        with open(os.path.join(d, name), "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(text)


CONTACT_SET = """name = "two-point outer"
[[contact]]
name = "f1"
x = "-Sp/2 - r"
z = "-l"
n = 1

[[contact]]
name = "f2"
x = "Sp/2 + r"
z = "0"
n = -1
"""

STUDY = """name = "probe study"
samples = 1000
seed = 7
sp = 30.0
sh = 30.0
d = 10.0
D = 10.05
mu = { dist = "normal", mean = 0.15, sd = 0.03, truncate = [0.05, 0.3] }
eps0 = 0.0
theta0 = { dist = "band", nominal = 0.0, tol = 0.001745, read = "normal" }
capture = 0.3
depth = 8.0
"""


def setup_special(d, kind):
    if kind == "parts":
        for i in range(2):
            subprocess.run([DUALPEG, "tolerance", os.path.join(d, "study.toml"), "--samples", "1000",
                            "--shard", f"{i}/2", "--json", os.path.join(d, f"part{i}.json")], check=True,
                           capture_output=True, timeout=TIMEOUT)
        return None
    if kind == "fifo":
        p = os.path.join(d, "fifo")
        os.mkfifo(p)
        return subprocess.Popen(["cat", p], stdout=subprocess.DEVNULL)
    if kind == "link":
        os.symlink("target.json", os.path.join(d, "link"))
    if kind == "socket":
        import socket
        s = socket.socket(socket.AF_UNIX)
        s.bind(os.path.join(d, "sock"))
        return s
    return None


def main():
    counts = dict.fromkeys(["tried", "clean refusal", "accepted", "silently accepted", "crash", "hang",
                            "wrong exit", "partial file", "wrong output"], 0)
    failures = []
    base = tempfile.mkdtemp(prefix="dualpeg-probe-")
    try:
        probe_dirs = []
        n = len(cases(os.path.join(base, "x")))
        for i in range(0, n, EVERY):
            d = os.path.join(base, f"c{i:04d}")
            os.makedirs(d)
            prepare(d)
            case = cases(d)[i]
            helper = setup_special(d, case.setup) if case.setup else None
            before = set(os.listdir(d))
            counts["tried"] += 1
            stdin = open(case.stdin, "rb") if case.stdin else subprocess.DEVNULL
            try:
                out = open(case.stdout, "wb") if case.stdout else subprocess.PIPE
                p = subprocess.run([DUALPEG] + case.args, cwd=d, stdin=stdin, stdout=out, stderr=subprocess.PIPE,
                                   timeout=TIMEOUT)
                if case.stdout:
                    out.close()
                status, err = p.returncode, p.stderr.decode("utf-8", "replace")
            except subprocess.TimeoutExpired:
                status, err = None, ""
            finally:
                if case.stdin:
                    stdin.close()
            if helper is not None:
                if hasattr(helper, "wait"):
                    try:
                        helper.wait(timeout=5)
                    except subprocess.TimeoutExpired:
                        helper.kill()
                else:
                    helper.close()
            if os.path.exists(os.path.join(d, "PWNED")) or os.path.exists("PWNED"):
                failures.append(("INJECTION", case.label))
            left = set(os.listdir(d)) - before
            temps = [f for f in left if ".tmp" in f]
            if status is None:
                kind = "hang"
            elif status < 0 or (status == 3 and "internal error" in err):
                kind = "crash"
            elif case.want == 2 and status == 0:
                kind = "silently accepted"
            elif status != case.want:
                kind = "wrong exit"
            elif case.want == 2:
                lines = err.strip().split("\n")
                kind = "clean refusal" if lines[0].startswith("dualpeg: ") and len(lines) == 1 else "wrong exit"
            else:
                kind = "accepted"
                if case.out and not os.path.exists(case.out):
                    kind = "wrong exit"
            if temps or (status != 0 and case.out and case.out.startswith(d + "/") and os.path.exists(case.out)
                         and os.path.basename(case.out) not in before):
                counts["partial file"] += 1
                failures.append(("partial file", case.label + f" left {temps or case.out}"))
            if case.check and kind in ("clean refusal", "accepted"):
                wrong = case.check(d, p.stdout or b"", err)
                if wrong:
                    kind = "wrong output"
                    failures.append((kind, f"{case.label}: {wrong}"))
            counts[kind] += 1
            if kind not in ("clean refusal", "accepted", "wrong output"):
                failures.append((kind, f"{case.label} -> {status}: {err.strip()[:200]}"))
            os.chmod(os.path.join(d, "ro"), 0o700)
            probe_dirs.append(d)
            shutil.rmtree(d, ignore_errors=True)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    for kind, what in failures:
        print(f"{kind}: {what!r}")
    print(" | ".join(f"{k} {v}" for k, v in counts.items()))
    if counts["clean refusal"] < 500 // EVERY or counts["accepted"] < 50 // EVERY:
        failures.append(("too few", "the probe ran fewer cases than it was written for"))
        print("too few cases ran")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
