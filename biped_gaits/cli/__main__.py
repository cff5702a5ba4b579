"""``python -m biped_gaits.cli``: the same as ``biped-gaits``."""

import sys

from . import main

sys.exit(main())
