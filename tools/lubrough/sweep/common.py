"""What every module of lubrough.sweep shares: the repository root and the exceptions."""

from pathlib import Path

REPO = Path(__file__).resolve().parents[3]


class SweepError(RuntimeError):
    """A sweep cannot proceed (bad arguments, incompatible output file)."""


class PointError(RuntimeError):
    """One point failed (LAMMPS error, missing results); carries the log tail."""

    def __init__(self, message, log_tail=""):
        super().__init__(message)
        self.log_tail = log_tail


class PointBusy(PointError):
    """Another process is running the same point (its work directory is locked)."""
