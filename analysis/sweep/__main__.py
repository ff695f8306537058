"""python3 -m analysis.sweep: the sweep command line (analysis.sweep.cli)."""
import sys

from .cli import main

sys.exit(main())
