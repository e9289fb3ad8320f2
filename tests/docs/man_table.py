"""Every subcommand of `dualpeg --help` has its row in docs/man/commands.tsv (the one table the
man builder and CMake read) and its page docs/man/dualpeg-NAME.md, and nothing else does.

Usage: man_table.py DUALPEG"""
import os
import subprocess
import sys

DOCS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "man")


def subcommands(cli):
    text = subprocess.run([cli, "--help"], capture_output=True, text=True, check=True).stdout
    lines = text.split("Subcommands:\n", 1)[1].splitlines()
    return {line.split()[0] for line in lines if line.startswith("  ") and line.strip()}


def main():
    commands = subcommands(sys.argv[1])
    with open(os.path.join(DOCS, "commands.tsv"), encoding="utf-8") as f:
        rows = [line.split("\t")[0] for line in f if line.strip() and not line.startswith("#")]
    pages = {n[len("dualpeg-"):-len(".md")] for n in os.listdir(DOCS) if n.startswith("dualpeg-")}
    problems = []
    if len(rows) != len(set(rows)):
        problems.append(f"commands.tsv lists a name twice: {sorted(rows)}")
    for what, names in (("commands.tsv", set(rows)), ("docs/man pages", pages)):
        if names != commands:
            problems.append(f"{what}: missing {sorted(commands - names)}, extra {sorted(names - commands)}")
    print("\n".join(problems) or f"{len(commands)} subcommands, each with its row and its page")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
