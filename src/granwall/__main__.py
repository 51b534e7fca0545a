"""``python -m granwall``: the same as the ``granwall`` command."""
import sys

from granwall.cli import main

if __name__ == "__main__":
    sys.exit(main())
