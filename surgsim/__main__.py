"""``python -m surgsim`` runs the CLI."""

import sys

from surgsim.cli import main

# Guarded: worker processes started by "spawn" import this module as __mp_main__.
if __name__ == "__main__":
    sys.exit(main())
