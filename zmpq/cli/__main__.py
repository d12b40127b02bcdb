"""Allow ``python -m zmpq.cli``."""

import sys

from zmpq.cli import main

if __name__ == "__main__":
    sys.exit(main())
