#!/usr/bin/env python3
"""Writes the references that fathom prints from its own descriptions into the docs and schema/:
the operations (`fathom ops --markdown`), the coloring and render settings (`fathom settings
--markdown`), the formats (`fathom formats --markdown`) and the document's JSON Schema (`fathom
schema`). With --check it changes nothing and fails when any of them is out of date (make test
runs it so).

    scripts/update-generated.py [--check] [path/to/fathom]
"""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# (fathom's arguments, the file, whether the output is the whole file or a marked section of it)
GENERATED = [
    ("ops --markdown", "docs/operations.md", "section"),
    ("settings --markdown", "docs/rendering.md", "section"),
    ("formats --markdown", "docs/formats.md", "section"),
    ("schema", "schema/transfer-function.schema.json", "whole"),
]


def main():
    args = [a for a in sys.argv[1:] if a != "--check"]
    check = "--check" in sys.argv[1:]
    fathom = args[0] if args else str(ROOT / "build" / "fathom")
    stale = []
    for arguments, name, kind in GENERATED:
        output = subprocess.run([fathom, *arguments.split()], check=True, capture_output=True, text=True).stdout
        path = ROOT / name
        text = path.read_text()
        if kind == "whole":
            updated = output
        else:
            lines = output.splitlines(keepends=True)
            begin, end = lines[0], lines[-1]
            first, last = text.find(begin), text.find(end)
            if first < 0 or last < first:
                sys.exit(f"{name}: no markers for `fathom {arguments}`; put its output there once by hand")
            updated = text[:first] + output + text[last + len(end):]
        if updated != text:
            stale.append(name)
            if not check:
                path.write_text(updated)
    if check and stale:
        sys.exit("out of date (run scripts/update-generated.py after building): " + ", ".join(stale))
    print(("stale: " if stale else "current: ") + ", ".join(stale or [n for _, n, _ in GENERATED]))


if __name__ == "__main__":
    main()
