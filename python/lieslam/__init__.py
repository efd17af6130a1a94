"""lieslam: state estimation on matrix Lie groups, on Ceres.

The groups (SO2, SE2, SO3, SE3, SE23, ExtendedPoseBias) with numpy arrays in
the project's storage and tangent order, and the g2o pose-graph solve
(optimize_g2o) with the options of `lieslam pgo`.
"""
from ._lieslam import (SE2, SE3, SE23, SO2, SO3, ExtendedPoseBias, InputError,
                       PoseGraphResult, __version__, optimize_g2o)

__all__ = ["SO2", "SE2", "SO3", "SE3", "SE23", "ExtendedPoseBias",
           "InputError", "PoseGraphResult", "optimize_g2o", "__version__"]
