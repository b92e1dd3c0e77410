"""Make ``v0_2dev_pipeline.skops``: the 0.1 pipeline saved as skops by 0.2.dev.

Run from the repository root with the code before the package was laid out by
concept (branch ``layout`` before "Relayout by concept"), so that the file
names the classes by their old module paths (``skshapelet._detector...``)::

    python tests/data/make_skops_models.py tests/data
"""

import os
import sys
from pathlib import Path

sys.path.insert(0, os.getcwd())

from skshapelet._persistence import load_model, save_model  # noqa: E402


def main(out: Path) -> None:
    pipe = load_model(out / "v0_1_pipeline.joblib", trust_pickle=True)
    save_model(pipe, out / "v0_2dev_pipeline.skops")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
