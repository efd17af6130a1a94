// The compiled part of the Python package `lieslam`: the groups, the
// pose-graph solve, IMU preintegration, batch SLAM (per sample and on
// keyframes) with its data sets, the Monte Carlo runs, the filters and
// recorded IMU folders with fixes.
// Reader errors become lieslam.InputError, a ValueError with the command
// line's "FILE:LINE: what" message.
#include <pybind11/pybind11.h>

#include "lieslam/io/input_error.h"
#include "lieslam/version.h"
#include "python/bindings.h"

PYBIND11_MODULE(_lieslam, m) {
  m.doc() = "lieslam: state estimation on matrix Lie groups, on Ceres";
  pybind11::register_exception<lieslam::InputError>(m, "InputError",
                                                    PyExc_ValueError);
  m.attr("__version__") = lieslam::VersionString();
  lieslam::python::BindGroups(m);
  lieslam::python::BindPoseGraph(m);
  lieslam::python::BindPreintegration(m);
  lieslam::python::BindSlam(m);
  lieslam::python::BindMonteCarlo(m);
  lieslam::python::BindFilters(m);
  lieslam::python::BindRecorded(m);
}
