"""Optimize a g2o pose graph from Python and plot it before and after in 3D.

    PYTHONPATH=build/python python3 scripts/examples/optimize_pose_graph.py \
        data/g2o/sphere2500-cut.g2o graph.png

Before: the file's vertices (init="file", no iterations); after: chordal and
Levenberg-Marquardt, as `lieslam pgo` does.
"""
import sys
from typing import List

import matplotlib  # type: ignore[import]  # Debian's 3.6 has no type hints
import numpy as np
import numpy.typing as npt

import lieslam

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # type: ignore[import]  # noqa: E402

Array = npt.NDArray[np.float64]


def positions(estimates: List[Array]) -> Array:
    """x, y, z of every pose (2D poses at z = 0; points skipped)."""
    rows = [e[:3] if e.size == 7 else np.array([e[0], e[1], 0.0])
            for e in estimates if e.size in (3, 7)]
    return np.array(rows)


def main(path: str, figure: str) -> None:
    before = lieslam.optimize_g2o(path, init="file", max_iterations=0)
    after = lieslam.optimize_g2o(path)
    print(after)
    plt.figure(figsize=(10, 5))
    for index, (title, result) in enumerate((("file", before),
                                             ("optimized", after))):
        axes = plt.subplot(1, 2, index + 1, projection="3d")
        p = positions(result.estimates)
        axes.plot(p[:, 0], p[:, 1], p[:, 2], linewidth=0.5)
        axes.set_title(f"{title}: cost {result.final_cost:.4g}")
    plt.savefig(figure, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
