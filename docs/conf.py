# Sphinx configuration of the dualpeg site (docs/): the guide in Markdown (MyST),
# the C++ API from the headers (Doxygen XML through Breathe), the Python API
# from the module's docstrings (numpy style), and the man pages (docs/man/,
# built from each subcommand's --help). Built by the CMake target `docs`
# (docs/CMakeLists.txt), which sets the environment below; warnings are errors.
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "_ext"))

project = "dualpeg"
author = "the dualpeg authors"
copyright = "the dualpeg authors"
version = release = os.environ.get("DUALPEG_VERSION", "")

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "dualpeg_help"]
if os.environ.get("DUALPEG_DOXYGEN_XML"):
    extensions.append("breathe")
    breathe_projects = {"dualpeg": os.environ["DUALPEG_DOXYGEN_XML"]}
    breathe_default_project = "dualpeg"
    breathe_default_members = ("members",)

source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "CMakeLists.txt", "Doxyfile.in", "man/_*"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 4  # [text](page.md#a-heading) links, checked like any reference
suppress_warnings = []
nitpicky = False

html_theme = "furo"
html_title = "dualpeg"
html_static_path = []

# The Python API (docs/api/python.md): numpy-style docstrings.
napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # pybind11 signatures carry C++ types

# One man page per subcommand, plus dualpeg(1): docs/man/dualpeg-CMD.md.
# The one table of subcommands (docs/man/commands.tsv), also read by docs/CMakeLists.txt.
_commands = dict(line.rstrip("\n").split("\t", 1)
                 for line in open(os.path.join(os.path.dirname(__file__), "man", "commands.tsv"), encoding="utf-8")
                 if line.strip() and not line.startswith("#"))
man_pages = [("man/dualpeg", "dualpeg", "jamming analysis of dual peg-in-hole insertion",
              [author], 1)]
man_pages += [(f"man/dualpeg-{c}", f"dualpeg-{c}", what, [author], 1)
              for c, what in _commands.items()]
man_show_urls = False
