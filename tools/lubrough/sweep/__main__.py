"""``python3 -m lubrough.sweep``: the command line (:func:`lubrough.sweep.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
