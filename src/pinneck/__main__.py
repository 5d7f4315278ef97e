"""``python -m pinneck``: the command line (:func:`pinneck.apps.cli.main`)."""

import sys

from pinneck.apps.cli import main

sys.exit(main())
