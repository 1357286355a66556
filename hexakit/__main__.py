"""``python -m hexakit``: the ``hexakit`` command (:mod:`hexakit.cli`)."""

import sys

from hexakit.cli import main

sys.exit(main())
