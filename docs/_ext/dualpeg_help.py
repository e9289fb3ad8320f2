"""The directive ``dualpeg-help``: the --help text of a dualpeg subcommand, as the
built command prints it (the one source of the man pages' options).

    ```{dualpeg-help} insert
    ```

runs ``$DUALPEG_CLI insert --help`` at build time and shows its output as a
literal block, without the last line that points to the man page itself. No
DUALPEG_CLI, or a command that fails, is an error of the build.
"""
import os
import subprocess

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.errors import ExtensionError


class DualpegHelp(Directive):
    required_arguments = 0
    optional_arguments = 2
    has_content = False

    def run(self):
        cli = os.environ.get("DUALPEG_CLI")
        if not cli:
            raise ExtensionError("dualpeg-help: set DUALPEG_CLI to the built dualpeg command")
        argv = ["dualpeg", *self.arguments, "--help"]  # argv[0] is the name the usage line shows
        done = subprocess.run(argv, executable=cli, stdin=subprocess.DEVNULL, capture_output=True,
                              text=True, timeout=60)
        if done.returncode != 0:
            raise ExtensionError(f"dualpeg-help: {' '.join(argv)} exited {done.returncode}: "
                                 f"{done.stderr.strip()}")
        lines = done.stdout.rstrip().split("\n")
        if lines and lines[-1].startswith("Manual: man dualpeg"):
            lines.pop()
        text = "\n".join(lines).rstrip() + "\n"
        return [nodes.literal_block(text, text)]


def setup(app):
    app.add_directive("dualpeg-help", DualpegHelp)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
