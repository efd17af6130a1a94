// The parts of the Python module `lieslam` (python/module.cc), each bound in
// its own file, and what they share: arrays of states and vectors as numpy
// rows, option names checked against their choices, and solves run without
// the GIL that stop at Ctrl-C.
#ifndef LIESLAM_PYTHON_BINDINGS_H_
#define LIESLAM_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/solver/solve.h"

namespace lieslam::python {

void BindGroups(pybind11::module_& m);
void BindPoseGraph(pybind11::module_& m);
// Before BindSlam: the data sets and slam() name ImuNoiseDensity.
void BindPreintegration(pybind11::module_& m);
void BindSlam(pybind11::module_& m);
void BindMonteCarlo(pybind11::module_& m);
void BindFilters(pybind11::module_& m);
// After BindPreintegration (ImuNoiseDensity).
void BindRecorded(pybind11::module_& m);

// N x C row-major arrays (numpy's layout).
template <int C>
using Rows = Eigen::Matrix<double, Eigen::Dynamic, C, Eigen::RowMajor>;

// The storage vectors of `states`, one per row.
template <class G>
Rows<G::kNumParameters> StorageRows(const std::vector<G>& states) {
  Rows<G::kNumParameters> rows(states.size(), G::kNumParameters);
  for (size_t i = 0; i < states.size(); ++i) states[i].ToArray(rows.row(i).data());
  return rows;
}

template <int C>
Rows<C> VectorRows(const std::vector<Eigen::Matrix<double, C, 1>>& vectors) {
  Rows<C> rows(vectors.size(), C);
  for (size_t i = 0; i < vectors.size(); ++i) rows.row(i) = vectors[i].transpose();
  return rows;
}

// The choice named `value` of the option `argument`; std::invalid_argument
// (ValueError) listing the names otherwise.
template <class Enum>
Enum Choose(const std::string& argument, const std::string& value,
            std::initializer_list<std::pair<const char*, Enum>> choices) {
  std::string names;
  for (const auto& [name, choice] : choices) {
    if (value == name) return choice;
    names += (names.empty() ? "" : " | ") + std::string(name);
  }
  throw std::invalid_argument(argument + " must be " + names + ", got '" +
                              value + "'");
}

// For SolveOptions::should_stop: polls the interpreter's signal handlers
// (with the GIL) after every solver iteration. SIGINT's handler sets
// KeyboardInterrupt; from then on every poll answers true, so the solves that
// follow in the same call (incremental windows, GNC's rounds, other starts)
// stop at their first iteration too.
inline std::function<bool()> InterruptPoller() {
  auto interrupted = std::make_shared<bool>(false);
  return [interrupted] {
    if (!*interrupted) {
      pybind11::gil_scoped_acquire acquire;
      *interrupted = PyErr_CheckSignals() != 0;
    }
    return *interrupted;
  };
}

// The solve options of the Python functions' solver, max_iterations and
// threads arguments, stopping at Ctrl-C; std::invalid_argument (ValueError)
// for a bad value.
inline SolveOptions SolveOptionsOf(const std::string& solver, int max_iterations,
                                   int threads) {
  if (max_iterations < 0 || threads < 1) {
    throw std::invalid_argument("max_iterations must be >= 0 and threads >= 1");
  }
  SolveOptions options;
  options.solver = ParseSolverKind(solver);
  options.max_iterations = max_iterations;
  options.threads = threads;
  options.should_stop = InterruptPoller();
  return options;
}

// Runs `solve` without the GIL; raises the pending KeyboardInterrupt (set by
// InterruptPoller) instead of returning a half-finished result.
template <class Solve>
auto WithoutGil(Solve&& solve) {
  auto result = [&] {
    pybind11::gil_scoped_release release;
    return solve();
  }();
  if (PyErr_Occurred() != nullptr) throw pybind11::error_already_set();
  return result;
}

}  // namespace lieslam::python

#endif  // LIESLAM_PYTHON_BINDINGS_H_
