"""The workload of the kinematics benchmarks: perturbed lunar-rover designs over the stroke."""

from __future__ import annotations

import numpy as np

from hardpoint.corner import Corner
from hardpoint.io.corner_file import load_preset


def perturbed_designs(n_designs: int, n_travel: int, seed: int
                      ) -> tuple[Corner, np.ndarray, np.ndarray]:
    """The lunar-rover corner, ``n_designs`` copies of its points with the 8 arm and tie-rod
    points moved uniformly by up to +/-20 mm (seeded), and ``n_travel`` travel points over
    +/-120 mm: ``(corner, points (n_designs, 11, 3) mm, travel (n_travel,) mm)``."""
    corner = load_preset("lunar-rover")
    rng = np.random.default_rng(seed)
    points = np.repeat(corner.points[None], n_designs, axis=0)
    points[:, :8] += rng.uniform(-20.0, 20.0, (n_designs, 8, 3))
    return corner, points, np.linspace(-120.0, 120.0, n_travel)
