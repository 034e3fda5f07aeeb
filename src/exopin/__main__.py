"""``python -m exopin``: the ``exopin`` command."""

import sys

from exopin.cli import main

sys.exit(main())
