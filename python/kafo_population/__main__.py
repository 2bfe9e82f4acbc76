import sys

from .cli import main

# Guarded: LocalCluster's worker processes are started with multiprocessing's spawn, which
# re-imports the main module under another name.
if __name__ == "__main__":
    sys.exit(main())
