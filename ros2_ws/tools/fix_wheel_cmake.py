"""Point the ROS wheels' exported CMake files at this interpreter (run once per venv).

The PyPI ROS 2 wheels were built in a manylinux image and their exported CMake targets name
that image's Python include dir and numpy include dir. Building an interface package against
them (rosidl generator_py) needs this machine's paths instead.
"""

from __future__ import annotations

import sys
import sysconfig
from pathlib import Path

import numpy

OLD_PY = "/opt/python/cp311-cp311/include/python3.11"
OLD_NP = "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include"


def main() -> int:
    prefix = Path(sys.prefix)
    new_py = sysconfig.get_paths()["include"]
    new_np = numpy.get_include()
    changed = 0
    for path in (prefix / "share").rglob("*.cmake"):
        text = path.read_text(errors="surrogateescape")
        if OLD_PY not in text and OLD_NP not in text:
            continue
        path.write_text(text.replace(OLD_NP, new_np).replace(OLD_PY, new_py),
                        errors="surrogateescape")
        changed += 1
    print(f"fix_wheel_cmake: rewrote {changed} CMake files under {prefix / 'share'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
