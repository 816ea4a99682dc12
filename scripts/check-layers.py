#!/usr/bin/env python3
"""Fails when a file of the library includes a folder above its own (docs/architecture.md, Layers).
A folder may include itself and any folder listed before it; front ends (apps/) may include all."""
import pathlib
import re
import sys

# Lowest first. Keep in the order of docs/architecture.md's table.
LAYERS = ["core", "volume", "settings", "io", "image", "ops", "pipeline", "analysis", "render", "document", "scene", "explore", "server"]

ROOT = pathlib.Path(__file__).resolve().parent.parent / "src" / "fathom"
INCLUDE = re.compile(r'^\s*#\s*include\s*"fathom/([a-z]+)/')


def main():
    problems = []
    folders = sorted(path.name for path in ROOT.iterdir() if path.is_dir())
    for folder in folders:
        if folder not in LAYERS:
            problems.append(f"src/fathom/{folder}/ is not a layer of scripts/check-layers.py (add it where it belongs)")
    for path in sorted(ROOT.rglob("*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        own = path.relative_to(ROOT).parts[0]
        if own not in LAYERS:
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            match = INCLUDE.match(line)
            if match and match.group(1) in LAYERS and LAYERS.index(match.group(1)) > LAYERS.index(own):
                problems.append(f"{path.relative_to(ROOT.parent.parent)}:{number}: {own}/ includes {match.group(1)}/, a layer above it")
    for problem in problems:
        print(problem)
    if problems:
        sys.exit(1)
    print("layers: " + " < ".join(LAYERS) + ": no include goes up")


if __name__ == "__main__":
    main()
