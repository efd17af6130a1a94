// Python bindings of the Monte Carlo noise sweeps of the IMU batch SLAM
// (studies/monte_carlo.h): run_montecarlo writes the same files as
// `lieslam montecarlo --out` (lieslam/__init__.py reads them into numpy
// record arrays), montecarlo_merge joins shards. The run works in a thread
// of its own while the caller's thread, without the GIL between polls,
// watches for Ctrl-C: then no further trial starts, the running ones are
// written (a later resume=True run finishes) and KeyboardInterrupt is raised.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "python/bindings.h"
#include "studies/monte_carlo.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

struct MonteCarloRun {
  bool finished = false;
  size_t trials_written = 0;
  size_t trials_planned = 0;
};

MonteCarloRun RunMonteCarloWatched(const imu::MonteCarloConfig& config,
                                   imu::MonteCarloRunOptions options) {
  std::atomic<bool> stop{false};
  options.stop = &stop;
  std::future<imu::MonteCarloRunStatus> run;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    run = std::async(std::launch::async,
                     [&] { return imu::RunMonteCarlo(config, options); });
    // Python runs signal handlers only in the main thread with the GIL:
    // take it ten times a second to let SIGINT's handler run.
    while (run.wait_for(std::chrono::milliseconds(100)) !=
           std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        stop.store(true);
      }
    }
  }
  imu::MonteCarloRunStatus status;
  try {
    status = run.get();
  } catch (...) {
    if (interrupted) PyErr_Clear();
    throw;
  }
  if (interrupted) throw py::error_already_set();
  return {status.finished, status.trials_written, status.trials_planned};
}

MonteCarloRun RunMonteCarloFromPython(
    const std::string& out, const std::string& sweep,
    const std::optional<std::string>& levels, int trials,
    const std::string& approaches, const std::string& jacobians,
    const std::string& solver, int max_iterations, std::uint64_t seed,
    bool nees, bool solve_every_approach, double duration, double imu_rate,
    double measurement_rate, int num_landmarks, double max_range, int threads,
    const std::pair<int, int>& shard, bool resume, bool progress) {
  if (trials < 1) throw std::invalid_argument("trials must be >= 1");
  if (max_iterations < 0 || threads < 1) {
    throw std::invalid_argument("max_iterations must be >= 0 and threads >= 1");
  }
  if (shard.second < 1 || shard.first < 0 || shard.first >= shard.second) {
    throw std::invalid_argument("shard must be (I, N) with 0 <= I < N");
  }
  imu::MonteCarloConfig config;
  config.scenario.duration = duration;
  config.scenario.imu_rate = imu_rate;
  config.scenario.measurement_rate = measurement_rate;
  config.scenario.num_landmarks = num_landmarks;
  config.scenario.max_range = max_range;
  config.sweeps = imu::ParseNoiseSweeps(sweep);
  if (levels) config.levels = imu::ParseLevelRange(*levels);
  config.trials = trials;
  config.approaches = imu::ParseApproachList(approaches);
  config.modes = imu::ParseJacobianModeList(jacobians);
  config.solver = ParseSolverKind(solver);
  config.solver_name = solver;
  config.max_iterations = max_iterations;
  config.seed = seed;
  config.nees = nees;
  config.solve_every_approach = solve_every_approach;
  imu::MonteCarloRunOptions options;
  options.out_dir = out;
  options.threads = threads;
  options.shard_index = shard.first;
  options.shard_count = shard.second;
  options.resume = resume;
  if (progress) options.progress = stderr;
  return RunMonteCarloWatched(config, options);
}

}  // namespace

void BindMonteCarlo(py::module_& m) {
  py::class_<MonteCarloRun>(m, "MonteCarloRun",
                            "How far a run_montecarlo call got.")
      .def_readonly("finished", &MonteCarloRun::finished,
                    "Every planned trial written and summary.csv made.")
      .def_readonly("trials_written", &MonteCarloRun::trials_written)
      .def_readonly("trials_planned", &MonteCarloRun::trials_planned)
      .def("__repr__", [](const MonteCarloRun& r) {
        return "MonteCarloRun(finished=" + std::string(r.finished ? "True" : "False") +
               ", trials_written=" + std::to_string(r.trials_written) +
               ", trials_planned=" + std::to_string(r.trials_planned) + ")";
      });
  m.def("run_montecarlo", &RunMonteCarloFromPython, py::arg("out"),
        py::kw_only(), py::arg("sweep") = "all", py::arg("levels") = py::none(),
        py::arg("trials") = 25, py::arg("approaches") = "1-6",
        py::arg("jacobians") = "exact,thesis",
        py::arg("solver") = "gauss_newton", py::arg("max_iterations") = 30,
        py::arg("seed") = 1, py::arg("nees") = false,
        py::arg("solve_every_approach") = false, py::arg("duration") = 10.0,
        py::arg("imu_rate") = 100.0, py::arg("measurement_rate") = 10.0,
        py::arg("num_landmarks") = 10, py::arg("max_range") = 0.0,
        py::arg("threads") = 1, py::arg("shard") = std::pair<int, int>(0, 1),
        py::arg("resume") = false, py::arg("progress") = false,
        "The noise sweeps of `lieslam montecarlo` (same options, same files "
        "in `out`: trials.csv, iterations.csv, summary.csv, run.json; levels "
        "as 'START:STEP:END'). lieslam.montecarlo() also reads them back.");
  m.def(
      "montecarlo_merge",
      [](const std::string& out, const std::vector<std::string>& shards) {
        py::gil_scoped_release release;
        imu::MergeMonteCarlo(shards, out);
      },
      py::arg("out"), py::arg("shards"),
      "Merges the `out` folders of shard runs, as `lieslam montecarlo-merge`.");
}

}  // namespace lieslam::python
