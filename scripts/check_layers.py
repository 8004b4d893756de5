#!/usr/bin/env python3
"""Fails on an #include that runs upwards between the project's folders.

Usage: python3 scripts/check_layers.py [ROOT]       (ROOT defaults to the repository of this script)
       python3 scripts/check_layers.py --self-test  (the checker on a tree with a planted upward include)

The folders, lowest first (each may include itself and any folder of a lower rank; folders of the
same rank are siblings and may not include each other):
  common < contact < collision/solver < {collision/tables, collision/calibration} < bulk/scene < bulk/sampling < bulk/run < {bulk/soft, bulk/event}
  < bulk/bed < bulk/io < app < python
The libraries of CMake follow the same order (one target per folder), so a header-level include
upwards would be a dependency cycle that the linker does not see.
Prints one line per problem (file:line: message) and exits 1 if there is any; exit 0 otherwise.
"""
import os
import re
import sys
import tempfile

RANKS = {
    "common": 0,
    "contact": 1,
    "collision/solver": 2,
    "collision/tables": 3,
    "collision/calibration": 3,
    "bulk/scene": 4,
    "bulk/sampling": 5,
    "bulk/run": 6,
    "bulk/soft": 7,
    "bulk/event": 7,
    "bulk/bed": 8,
    "bulk/io": 9,
    "app": 10,
    "python": 11,
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(path):
    """The ranked folder a repository path belongs to (the longest prefix in RANKS), or None."""
    best = None
    for folder in RANKS:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best):
                best = folder
    return best


def problems(root):
    found = []
    for folder in RANKS:
        top = os.path.join(root, folder)
        for dirpath, _, files in os.walk(top):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                own = folder_of(rel)
                if own != folder:
                    continue  # a file of a deeper ranked folder: checked under its own folder
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = folder_of(m.group(1))
                        if target is None or target == own:
                            continue
                        if RANKS[target] > RANKS[own]:
                            found.append(f"{rel}:{number}: {own}/ includes {m.group(1)} from {target}/, a folder above it")
                        elif RANKS[target] == RANKS[own]:
                            found.append(f"{rel}:{number}: {own}/ includes {m.group(1)} from its sibling {target}/")
    return found


def self_test():
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        write("bulk/run/engine.hpp", '#include "bulk/scene/scene.hpp"\n')  # downwards: fine
        write("bulk/scene/scene.cpp", '#include "bulk/bed/bed.hpp"\n')  # upwards
        write("bulk/soft/soft_engine.cpp", '#include "bulk/event/calendar.hpp"\n')  # sibling
        write("collision/solver/impact.cpp", '#include "collision/solver/outcome.hpp"\n#include <vector>\n')  # own folder
        got = problems(root)
        ok = (len(got) == 2 and got[0].startswith("bulk/scene/scene.cpp:1:") and "above it" in got[0]
              and got[1].startswith("bulk/soft/soft_engine.cpp:1:") and "sibling" in got[1])
        print("\n".join(got))
        print("self-test", "passed" if ok else "FAILED")
        return 0 if ok else 1


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    found = problems(root)
    for p in found:
        print(p)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
