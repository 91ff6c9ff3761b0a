import sys

from hexlib.cli import main

sys.exit(main())
