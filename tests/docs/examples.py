#!/usr/bin/env python3
"""The pages' examples, run as written: every command a page shows runs, and
every output it shows is what the command prints now.

Usage: tests/docs/examples.py BUILD_DIR [PAGE.md ...]
       tests/docs/examples.py BUILD_DIR --list [PAGE.md ...]   (what would run)
With no PAGE: README.md, every page of the guide (docs/**/*.md) and the
examples in the docstrings of the Python module (python/dualpeg/__init__.py).

What is an example (the rules a page is written to):
  * Every ```sh block is run, one command at a time, in order, with bash, from a
    scratch directory that holds the repository's examples/, geometries/,
    derivations/ and scripts/ (links), build/ (a link to BUILD_DIR) and an empty
    docs/figures/ (so that a figure an example writes lands in the scratch
    directory, never over the page's own). `dualpeg` is the build's command and
    `python3` the interpreter the build's Python module is for (PATH). Each
    command must exit 0.
  * A command is a line that does not start with '#', with its '\\' continuation
    lines. The lines starting with '# ' right below it are its output as the page
    shows it (without the '# '); its standard output and standard error together
    must be exactly those lines.
  * A plain ``` block right after a ```sh block (at most two lines of prose
    between them, such as "prints") is the output of that block's last command.
  * A plain ``` block whose first line starts with '$ ' is a transcript: each
    '$ ' line (with its '\\' continuation lines) is a command, and the lines
    below it, up to the next '$ ' line, are its output as the page shows it.
  * A ```python block runs as a script with python3, from the same scratch
    directory, with PYTHONPATH=build/python; it must exit 0.
  * A block opened right below the line `<!-- example: not run (REASON) -->` is
    not run (a set-up line, a cluster job script): the reason is the page's.
  * The docstrings' `>>>` examples of the Python module (the package, its
    tolerance module and the C++ bindings) run with doctest (from
    the same scratch directory; '...' in an expected output is any text).
What may differ between the page and the run (nothing else):
  * blanks at the ends of lines, and blank lines at the end;
  * a line '...' (or '…') in the page's output stands for any number of lines,
    and '...' inside a line for any text;
  * a duration: a number followed by ' s', ' ms', ' us' or ' µs' (a run's
    timing is not part of the answer).

Prints each example's place and verdict, then 'N passed, N failed'; exit 1 if any
example failed.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SKIP = re.compile(r"^<!-- example: not run \((.+)\) -->$")
DURATION = re.compile(r"\b\d+(?:\.\d+)?(?:e[+-]?\d+)? ?(?:s|ms|us|µs)\b")
TIMEOUT = 900


class Example:
    def __init__(self, page, line, kind, commands):
        self.page, self.line, self.kind = page, line, kind
        self.commands = commands  # [(line, text, expected lines or None)]

    def where(self):
        return f"{os.path.relpath(self.page, ROOT)}:{self.line}"


def fences(lines):
    """(start index, info string, body lines, end index) of each fenced block."""
    i = 0
    while i < len(lines):
        m = re.match(r"^```(\S*)(?:\s.*)?$", lines[i])  # info: its first word
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and lines[j].rstrip() != "```":
            j += 1
        yield i, m.group(1), lines[i + 1:j], j
        i = j + 1


def split_commands(body, first_line):
    """[(line, command text, expected output lines or None)] of an sh block."""
    out = []
    i = 0
    while i < len(body):
        line = body[i]
        if not line.strip() or line.startswith("#"):
            i += 1
            continue
        start = i
        text = line
        while text.endswith("\\") and i + 1 < len(body):
            i += 1
            text = text + "\n" + body[i]
        i += 1
        shown = []
        while i < len(body) and body[i].startswith("# "):
            shown.append(body[i][2:])
            i += 1
        out.append((first_line + start, text, shown or None))
    return out


def split_transcript(body, first_line):
    """[(line, command text, expected output lines)] of a '$ ' transcript block."""
    out = []
    i = 0
    while i < len(body):
        if not body[i].startswith("$ "):
            raise SystemExit(f"line {first_line + i}: a transcript line that is neither '$ ' nor output")
        start, text = i, body[i][2:]
        while text.endswith("\\") and i + 1 < len(body):
            i += 1
            text = text + "\n" + body[i]
        i += 1
        shown = []
        while i < len(body) and not body[i].startswith("$ "):
            shown.append(body[i])
            i += 1
        out.append((first_line + start, text, shown))
    return out


def examples(page):
    with open(page, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks = list(fences(lines))
    found = []
    for n, (start, info, body, end) in enumerate(blocks):
        transcript = info == "" and body and body[0].startswith("$ ")
        if info not in ("sh", "python") and not transcript:
            continue
        before = lines[start - 1].strip() if start > 0 else ""
        if SKIP.match(before):
            continue
        if transcript:
            found.append(Example(page, start + 1, "sh", split_transcript(body, start + 2)))
            continue
        if info == "python":
            found.append(Example(page, start + 1, "python", [(start + 2, "\n".join(body), None)]))
            continue
        commands = split_commands(body, start + 2)
        if not commands:
            continue
        # A plain block right after: the last command's output.
        if n + 1 < len(blocks):
            nstart, ninfo, nbody, _ = blocks[n + 1]
            prose = [l for l in lines[end + 1:nstart] if l.strip()]
            if ninfo == "" and len(prose) <= 2 and nstart - end <= 4:
                line, text, shown = commands[-1]
                if shown is not None:
                    raise SystemExit(f"{page}:{line}: output shown twice (as '# ' lines and as a block)")
                commands[-1] = (line, text, nbody)
        found.append(Example(page, start + 1, "sh", commands))
    return found


def guide_pages():
    """README.md and every Markdown page under docs/, in a stable order."""
    pages = [os.path.join(ROOT, "README.md")]
    for folder, dirs, files in os.walk(os.path.join(ROOT, "docs")):
        dirs[:] = sorted(d for d in dirs if not d.startswith(("_", ".")))
        pages += [os.path.join(folder, f) for f in sorted(files) if f.endswith(".md")]
    return pages


def docstring_examples():
    """The Python module's docstring examples, as one example run by doctest."""
    # The package, its tolerance module and the bindings (Geometry, diagram, …).
    code = ("import doctest, sys, dualpeg\n"
            "mods = [dualpeg, sys.modules['dualpeg.tolerance'], dualpeg._dualpeg]\n"
            "rs = [doctest.testmod(m, optionflags=doctest.ELLIPSIS) for m in mods]\n"
            "sys.exit(1 if any(r.failed or not r.attempted for r in rs) else 0)")
    return Example(os.path.join(ROOT, "python", "dualpeg", "__init__.py"), 1, "python",
                   [(1, code, None)])


def normalise(lines):
    out = [DURATION.sub("<duration>", l.rstrip()) for l in lines]
    while out and not out[-1]:
        out.pop()
    return out


def line_matches(shown, got):
    """A shown line against a printed one: '...' inside the line is any text."""
    if "..." not in shown:
        return shown == got
    pattern = ".*".join(re.escape(part) for part in shown.split("..."))
    return re.fullmatch(pattern, got) is not None


def matches(shown, got):
    """Whether got matches shown, where a shown '...' line matches any lines."""
    if not shown:
        return not got
    if shown[0].strip() in ("...", "…"):
        return any(matches(shown[1:], got[k:]) for k in range(len(got) + 1))
    return bool(got) and line_matches(shown[0], got[0]) and matches(shown[1:], got[1:])


def scratch(build):
    d = tempfile.mkdtemp(prefix="dualpeg-examples-")
    for item in ("examples", "geometries", "derivations", "scripts", "benchmarks"):
        os.symlink(os.path.join(ROOT, item), os.path.join(d, item))
    os.symlink(os.path.abspath(build), os.path.join(d, "build"))
    os.makedirs(os.path.join(d, "docs", "figures"))
    return d


def run(example, build, cwd):
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([os.path.join(os.path.abspath(build), "cli"),
                                   os.path.dirname(sys.executable), env.get("PATH", "")])
    env["PYTHONPATH"] = os.path.join(os.path.abspath(build), "python")
    env.pop("DUALPEG_CLI", None)
    for line, text, shown in example.commands:
        argv = ([sys.executable, "-c", text] if example.kind == "python"
                else ["bash", "-e", "-o", "pipefail", "-c", text])
        try:
            done = subprocess.run(argv, cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            return f"line {line}: did not finish in {TIMEOUT} s"
        got = done.stdout.decode("utf-8", "replace").split("\n")
        if done.returncode != 0:
            return f"line {line}: exit status {done.returncode}:\n  " + "\n  ".join(got[-15:])
        if shown is not None and not matches(normalise(shown), normalise(got)):
            return (f"line {line}: prints something other than the page shows\n--- page\n"
                    + "\n".join(shown) + "\n--- run\n" + "\n".join(got).rstrip())
    return None


def main():
    args = [a for a in sys.argv[1:] if a != "--list"]
    if not args:
        raise SystemExit(__doc__)
    build, pages = args[0], args[1:] or guide_pages()
    found = [e for p in pages for e in examples(p)]
    if not args[1:]:
        found.append(docstring_examples())
    if "--list" in sys.argv:
        for e in found:
            for line, text, shown in e.commands:
                print(f"{os.path.relpath(e.page, ROOT)}:{line}: {text.splitlines()[0]}"
                      + ("" if shown is None else f"  [{len(shown)} lines shown]"))
        return 0
    cwd = scratch(build)
    passed = failed = 0
    try:
        for e in found:
            why = run(e, build, cwd)
            if why is None:
                passed += 1
                print(f"ok     {e.where()}")
            else:
                failed += 1
                print(f"FAILED {e.where()}: {why}")
    finally:
        shutil.rmtree(cwd, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
