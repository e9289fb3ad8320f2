#!/usr/bin/env python3
"""Doxygen's INPUT_FILTER for lib/include/dualpeg/*.hpp (docs/Doxyfile.in).

The headers document themselves in plain // comments (the project's one comment
style). For Doxygen, line for line (so its line numbers stay right):
  * the comment block that opens the file becomes the file's documentation
    (`/// @file NAME` in front of its first line);
  * a block of // lines outside function bodies becomes the documentation of
    the declaration below it (///);
  * a trailing `// text` after a member's `;` becomes `///< text`;
  * lines indented inside a comment (formulas, usage) stay as written
    (@verbatim), and a backslash is text, not a Doxygen command.
"""
import re
import sys

COMMENT = re.compile(r"^(\s*)//(?!/) ?(.*)$")
TRAILING = re.compile(r"^([^\"/]*;)\s*//(?!/) ?(.*)$")
OPENS_SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b")
OPENS_BODY = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(->[^{]*)?\{|=\s*\{|\]\s*\{")


def escape(text):
    return text.replace("\\", "\\\\").replace("@", "\\@")


def comment_block(indent, texts, first_of_file, name):
    """The /// lines of one comment block (same number of lines)."""
    out = []
    n = len(texts)
    i = 0
    while i < n:
        t = texts[i]
        if t.startswith("  ") and i > 0:  # a run of indented lines: kept as written
            j = i
            while j + 1 < n and texts[j + 1].startswith("  "):
                j += 1
            for k in range(i, j + 1):
                line = texts[k]
                if k == i:
                    line = "@verbatim " + line
                if k == j:
                    line = line + " @endverbatim"
                out.append(f"{indent}/// {line}")
            i = j + 1
            continue
        out.append(f"{indent}/// {escape(t)}")
        i += 1
    if first_of_file:
        out[0] = out[0].replace("/// ", f"/// @file {name} ", 1)
    return out


def doxygen(lines, name):
    out = []
    body = 0  # depth of braces that open function bodies or initialisers
    i = 0
    first = True
    while i < len(lines):
        m = COMMENT.match(lines[i])
        if m and body == 0:
            j = i
            texts = []
            while j < len(lines) and COMMENT.match(lines[j]):
                texts.append(COMMENT.match(lines[j]).group(2))
                j += 1
            out += comment_block(m.group(1), texts, first and i == 0, name)
            first = False
            i = j
            continue
        line = lines[i]
        t = TRAILING.match(line)
        out.append(f"{t.group(1)}  ///< {escape(t.group(2))}" if t and body == 0 else line)
        code = line.split("//", 1)[0]
        for ch in code:
            if ch == "{":
                if body or OPENS_BODY.search(code) or not OPENS_SCOPE.search(code):
                    body += 1
            elif ch == "}" and body:
                body -= 1
        i += 1
    return out


if __name__ == "__main__":
    path = sys.argv[1]
    with open(path, encoding="utf-8") as f:
        text = f.read()
    sys.stdout.write("\n".join(doxygen(text.split("\n"), path.rsplit("/", 1)[-1])))
