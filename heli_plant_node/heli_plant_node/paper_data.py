"""The numbers the paper prints (eq. 25 trims, Table 1 modes, appendix B_p, MPC examples).

Copied verbatim into config/paper/ so that validation and tests work from a plain clone.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import yaml

#: The repository's config/ directory (the package is installed editable from the checkout).
CONFIG_DIR = Path(__file__).resolve().parents[2] / "config"
PAPER_DIR = CONFIG_DIR / "paper"


@cache
def validation_targets() -> dict[str, Any]:
    """config/paper/validation_targets.yaml as a dict."""
    return yaml.safe_load((PAPER_DIR / "validation_targets.yaml").read_text())


def appendix_B(condition: str) -> np.ndarray:
    """The appendix B_p (nondimensional, 41 x 4) for "hover_1kt" or "level_40kt".

    The paper prints 42 rows for 41 states; rows 7-11 (1-based) are all zero and one of them is
    spurious. Dropping row 7 (index 6) puts every non-zero rotor row on a rate state
    (beta_0_dot, beta_c_dot, ...), where the controls enter the second-order blade equations.
    """
    data = yaml.safe_load((PAPER_DIR / "appendix_B_matrices.yaml").read_text())
    rows = np.array(data[condition], dtype=float)
    if rows.shape != (42, 4) or np.any(rows[6:11] != 0.0):
        raise ValueError(f"appendix B_p {condition}: unexpected layout {rows.shape}")
    return np.delete(rows, 6, axis=0)
