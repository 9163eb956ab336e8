"""``python -m elastokin``: the command line (:mod:`elastokin.cli`)."""

import sys

from .cli import main

sys.exit(main())
