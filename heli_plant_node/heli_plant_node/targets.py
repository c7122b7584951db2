"""The paper's printed numbers (shared/paper/*.yaml beside the repository), for validation."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from .errors import ModelError

_REPO = Path(__file__).resolve().parents[2]
_CANDIDATES = (_REPO.parent / "shared" / "paper", Path("/work/shared/paper"))


def paper_file(name: str) -> Path:
    """Path of a file in shared/paper (beside the repo, as laid out for sessions and CI)."""
    for d in _CANDIDATES:
        if (d / name).is_file():
            return d / name
    return _CANDIDATES[0] / name


@lru_cache(maxsize=4)
def _load(name: str) -> dict:
    path = paper_file(name)
    if not path.is_file():
        raise ModelError(f"validation data {name!r} not found beside the repository ({path})")
    return yaml.safe_load(path.read_text())


def validation_targets() -> dict:
    """validation_targets.yaml: eq. 25 trims, Table 1 modes, ..."""
    return _load("validation_targets.yaml")


def appendix_b(condition: str) -> np.ndarray:
    """Appendix B_p (nondimensional) with the spurious zero row removed: (41, 4).

    condition: 'hover_1kt' or 'level_40kt'.  42 rows are printed for 41 states; rows 7-11 (1-based)
    are zero and dropping the first of them puts every non-zero rotor row on a rate state
    (appendix_B_matrices.yaml), so row index 6 (0-based) is removed.
    """
    b = np.array(_load("appendix_B_matrices.yaml")[condition], dtype=float)
    if b.shape != (42, 4) or np.any(b[6:11] != 0):
        raise ModelError(f"appendix B_p {condition}: unexpected layout {b.shape}")
    return np.delete(b, 6, axis=0)


def eq25_trim(condition: str) -> dict[str, float]:
    """eq. 25 trim as name -> value ('hover' or 'level_80kt')."""
    t = validation_targets()
    return dict(zip(t["trim_unknowns"], t["trims"][condition]))
