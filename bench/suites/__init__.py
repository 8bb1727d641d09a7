"""The suites of bench/run.py, one module each; common holds what they share (they import it and
nothing else of this package)."""
