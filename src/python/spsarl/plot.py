"""`python3 -m spsarl.plot LOGS... --out DIR`: Fig. 2 learning curves, the
experiments/analysis/learning_curves.py script that this package carries (spsarl/analysis/)."""
from __future__ import annotations

import os
import sys


def main(argv=None) -> int:
    # The analysis scripts import each other as top-level modules.
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "analysis"))
    from . import logs  # noqa: F401  (one spsarl_logs module for the package and the scripts)
    import learning_curves

    if argv is None:
        sys.argv[0] = "python3 -m spsarl.plot"  # argparse's usage line
    return learning_curves.main(argv)


if __name__ == "__main__":
    sys.exit(main())
