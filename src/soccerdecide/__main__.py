"""`python -m soccerdecide` runs the command line."""

import sys

from soccerdecide.cli import main

sys.exit(main())
