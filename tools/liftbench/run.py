#!/usr/bin/env python3
"""Run the lift benchmark: python3 tools/liftbench/run.py --help"""

import sys

from liftbench.cli import main

if __name__ == "__main__":
    sys.exit(main())
