"""Entry point of ``python3 -m flocksim_plot RUN_DIR``."""

import sys

from flocksim_plot.cli import main

sys.exit(main())
