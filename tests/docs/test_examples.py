"""The rules of tests/docs/examples.py, on small pages written here: what is
found as an example, and that a page whose output differs from the run fails."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import examples  # noqa: E402


def page(tmp_path, text):
    p = tmp_path / "page.md"
    p.write_text(text)
    return str(p)


def test_a_directive_with_an_argument_does_not_hide_the_blocks_after_it(tmp_path):
    # A MyST directive's fence has an argument (```{doxygenfile} x.hpp); its
    # closing fence must not open a block that swallows the sh block below.
    p = page(tmp_path, "```{note} a title\ntext\n```\n\n```sh\necho hi\n# hi\n```\n")
    found = examples.examples(p)
    assert [(e.kind, [c[1] for c in e.commands]) for e in found] == [("sh", ["echo hi"])]


def test_a_marked_block_is_not_run(tmp_path):
    p = page(tmp_path, "<!-- example: not run (a cluster) -->\n```sh\nfalse\n```\n")
    assert examples.examples(p) == []


def test_shown_output_must_be_what_the_command_prints(tmp_path):
    good = examples.examples(page(tmp_path, "```sh\necho hi\n# hi\n```\n"))
    bad = examples.examples(page(tmp_path, "```sh\necho hi\n# bye\n```\n"))
    assert examples.run(good[0], str(tmp_path), str(tmp_path)) is None
    assert "prints something other" in examples.run(bad[0], str(tmp_path), str(tmp_path))


def test_dots_and_durations_are_the_only_freedom(tmp_path):
    e = examples.examples(page(tmp_path, "```sh\nprintf 'a\\nb\\nc 1.5 s\\n'\n# a\n# ...\n# c 9 ms\n```\n"))
    assert examples.run(e[0], str(tmp_path), str(tmp_path)) is None
    e = examples.examples(page(tmp_path, "```sh\nprintf 'a\\nb\\n'\n# a\n```\n"))
    assert examples.run(e[0], str(tmp_path), str(tmp_path)) is not None


def test_every_guide_page_is_read(tmp_path):
    pages = {os.path.relpath(p, examples.ROOT) for p in examples.guide_pages()}
    assert {"README.md", os.path.join("docs", "insertion.md"),
            os.path.join("docs", "man", "dualpeg-insert.md")} <= pages
