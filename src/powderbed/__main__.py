"""`python -m powderbed ...`: the `powderbed` command."""

import sys

from powderbed.cli import main

sys.exit(main())
