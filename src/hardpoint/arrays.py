"""The array types of the package's signatures, defined once.

``FloatArray`` is a float64 array (lengths in mm, angles in deg or rad, forces in N: the
unit is in the name that holds it); ``BoolArray`` a boolean mask. Shapes are given in each
docstring, e.g. ``(n_designs, n_travel)``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

__all__ = ["BoolArray", "FloatArray"]
