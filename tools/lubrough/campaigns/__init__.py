"""The campaigns of tools/lubrough-validate: one module per campaign (its points, runs and report
section), what several share in ``common``, the report in ``report`` and the command line in
``cli``. The campaign modules import ``common`` only; ``report`` and ``cli`` import the campaigns."""
