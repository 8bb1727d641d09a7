"""The sections of doc/performance.md, one module each (bench/report.py assembles them):
common <- effects, dt, inertia, yade, costs, accuracy (and accuracy <- the others it cites)."""
