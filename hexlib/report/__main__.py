"""``python -m hexlib.report``: see :mod:`hexlib.report`."""
import sys

from hexlib.report import main

sys.exit(main())
