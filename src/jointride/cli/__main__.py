"""``python -m jointride.cli``: the command line."""

import sys

from . import main

if __name__ == "__main__":  # not when a worker process imports it
    sys.exit(main())
