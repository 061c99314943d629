"""`python -m workers [--url URL] [--burst] [--queue NAME]`: run one rq worker on the service's queue."""

import sys

from runtime.worker import main

if __name__ == "__main__":
    sys.exit(main())
