"""`hexakit --version` answers without importing numpy, pymunk or matplotlib (issue 12).

A behaviour test, not a timed one: what makes the start-up slow is importing the
numeric stack, so the test asserts that it is not imported. The time itself is measured
by ``benchmarks/bench_speed.py``.
"""

from __future__ import annotations

import subprocess
import sys

from hexakit import __version__

HEAVY = ("numpy", "pymunk", "matplotlib", "scipy")


def _imported_modules(*args: str) -> tuple[str, set[str]]:
    """Run ``python -X importtime -m hexakit ARGS``; its stdout and the modules it imported."""
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "hexakit", *args],
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    modules = {
        line.rsplit("|", 1)[-1].strip()
        for line in done.stderr.splitlines()
        if line.startswith("import time:") and "|" in line
    }
    return done.stdout, modules


def test_version_imports_no_numeric_stack() -> None:
    out, modules = _imported_modules("--version")
    assert out.strip() == f"hexakit {__version__}"
    assert "hexakit.cli" in modules  # the measurement sees hexakit's own imports
    heavy = sorted(m for m in modules if m.split(".")[0] in HEAVY)
    assert not heavy, f"hexakit --version imported {heavy[:5]}"


def test_import_hexakit_imports_no_numeric_stack() -> None:
    code = (
        "import sys, hexakit; "
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True
    )
    assert done.stdout.strip() == "[]"
