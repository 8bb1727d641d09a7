"""Shared fixtures of the Python tests of the LubRough pair law.

* ``tools/`` (relative to this file: ``<repo>/tools``) is put on ``sys.path``
  so that ``import lubrough.law`` works without installation.
* ``law_driver``: runs the C++ law driver named by the environment variable
  ``LUBROUGH_LAW_DRIVER`` (protocol: ``lubrough.law.format_driver_input`` /
  ``parse_driver_output``).  If the variable is unset, or names no executable
  file, every test that uses the driver FAILS (never skips) with a message
  saying so.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

TOOLS_DIR = Path(__file__).resolve().parents[2] / "tools"
if str(TOOLS_DIR) not in sys.path:
    sys.path.insert(0, str(TOOLS_DIR))

from lubrough import law  # noqa: E402

DRIVER_ENV = "LUBROUGH_LAW_DRIVER"


class LawDriver:
    """Runs the C++ driver; a missing driver fails the calling test."""

    def __init__(self, value):
        self.value = value

    def path(self) -> Path:
        """The driver's path, or ``pytest.fail`` with the reason."""
        if not self.value:
            pytest.fail(
                f"environment variable {DRIVER_ENV} is not set: it must name the "
                "C++ pair-law driver program (built with the package) so that "
                "lubrough/law.py can be compared with the C++ law", pytrace=False)
        p = Path(self.value)
        if not p.is_file():
            pytest.fail(f"{DRIVER_ENV}={self.value!r}: no such file (build the "
                        "pair-law driver first)", pytrace=False)
        if not os.access(p, os.X_OK):
            pytest.fail(f"{DRIVER_ENV}={self.value!r} is not executable",
                        pytrace=False)
        return p

    def run(self, params, steps, timeout=120.0):
        """Feed ``params`` and ``steps`` (rows ``un undot vtx vty``) to the
        driver; returns its output as an ``(nsteps, 10)`` array."""
        path = self.path()
        steps = [list(map(float, row)) for row in steps]
        text = law.format_driver_input(params, steps)
        try:
            proc = subprocess.run([str(path)], input=text, capture_output=True,
                                  text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f"driver {path} timed out after {timeout} s", pytrace=False)
        if proc.returncode != 0:
            pytest.fail(f"driver {path} exited with status {proc.returncode}\n"
                        f"header: {params.header_line()}\n"
                        f"stderr:\n{proc.stderr[-4000:]}", pytrace=False)
        try:
            out = law.parse_driver_output(proc.stdout)
        except ValueError as exc:
            pytest.fail(f"driver {path}: unreadable output: {exc}", pytrace=False)
        if out.shape[0] != len(steps):
            pytest.fail(f"driver {path} printed {out.shape[0]} lines for "
                        f"{len(steps)} steps\nstderr:\n{proc.stderr[-4000:]}",
                        pytrace=False)
        return out


@pytest.fixture(scope="session")
def law_driver():
    """The C++ pair-law driver (``$LUBROUGH_LAW_DRIVER``)."""
    return LawDriver(os.environ.get(DRIVER_ENV))
