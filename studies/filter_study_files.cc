// The folder runs of the filter studies (studies/filter_study.h): run.txt,
// trials.csv grown by whole jobs, resume, shards and their merge.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lieslam/io/atomic_file.h"
#include "lieslam/solver/timing.h"
#include "studies/filter_study.h"

namespace lieslam::filter {
namespace {

constexpr char kCsvHeader[] =
    "level_index,level,trial,filter,attitude_rmse,position_rmse,nees_inside";

// The options that decide the rows, one `key=value` per line.
std::string RunText(const StudyOptions& options) {
  std::ostringstream text;
  char number[64];
  text << "filter-study\nsweep=" << options.sweep << "\nlevels=";
  for (size_t i = 0; i < options.levels.size(); ++i) {
    std::snprintf(number, sizeof(number), "%.17g", options.levels[i]);
    text << (i > 0 ? "," : "") << number;
  }
  text << "\ntrials=" << options.trials << "\nseed=" << options.seed
       << "\nbias=" << (options.bias ? 1 : 0) << "\n";
  if (!options.data.empty()) text << "data=" << options.data << "\n";
  if (options.own_errors) text << "own_errors=1\n";
  return text.str();
}

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The options back from run.txt (the filter list is the study's own).
StudyOptions ParseRunText(const std::string& text, const std::string& path) {
  StudyOptions options;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line != "filter-study") throw std::runtime_error(path + ": not a filter-study run");
  while (std::getline(in, line)) {
    const size_t equals = line.find('=');
    if (equals == std::string::npos) throw std::runtime_error(path + ": bad line '" + line + "'");
    const std::string key = line.substr(0, equals), value = line.substr(equals + 1);
    if (key == "sweep") {
      options.sweep = value;
    } else if (key == "levels") {
      options.levels.clear();
      std::istringstream items(value);
      for (std::string item; std::getline(items, item, ',');) {
        options.levels.push_back(std::stod(item));
      }
    } else if (key == "trials") {
      options.trials = std::stoi(value);
    } else if (key == "seed") {
      options.seed = std::stoull(value);
    } else if (key == "bias") {
      options.bias = value == "1";
    } else if (key == "data") {
      options.data = value;
    } else if (key == "own_errors") {
      options.own_errors = value == "1";
    }
  }
  return options;
}

// The complete rows of trials.csv; a last line without its newline (a run
// stopped mid-write) is dropped.
std::vector<TrialResult> ReadRows(const std::string& path) {
  const std::string text = ReadWhole(path);
  std::vector<TrialResult> rows;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  size_t consumed = 0;
  while (std::getline(in, line)) {
    ++number;
    consumed += line.size() + 1;
    if (number == 1) {
      if (line != kCsvHeader) throw std::runtime_error(path + ":1: not a filter-study trials.csv");
      continue;
    }
    if (consumed > text.size()) break;  // no newline: partial
    std::istringstream fields(line);
    std::string f[7];
    for (std::string& field : f) std::getline(fields, field, ',');
    try {
      TrialResult r;
      r.level_index = std::stoi(f[0]);
      r.level = std::stod(f[1]);
      r.trial = std::stoi(f[2]);
      r.filter = f[3];
      r.attitude_rmse = std::stod(f[4]);
      r.position_rmse = std::stod(f[5]);
      r.nees_inside = std::stod(f[6]);
      rows.push_back(r);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad row");
    }
  }
  return rows;
}

// Rows in job order, and within a job in the study's filter order; the
// complete jobs (every filter present once) in *complete.
std::vector<TrialResult> Ordered(const StudyOptions& options,
                                 const std::vector<TrialResult>& rows,
                                 std::set<int>* complete, const std::string& what) {
  const std::vector<StudyFilter> filters = StudyFiltersOf(options);
  std::map<std::string, int> order;
  for (size_t f = 0; f < filters.size(); ++f) order[filters[f].name] = static_cast<int>(f);
  std::map<int, std::vector<const TrialResult*>> by_job;
  for (const TrialResult& r : rows) {
    const auto found = order.find(r.filter);
    if (found == order.end()) throw std::runtime_error(what + ": unknown filter '" + r.filter + "'");
    std::vector<const TrialResult*>& slot = by_job[r.level_index * options.trials + r.trial];
    slot.resize(filters.size(), nullptr);
    if (slot[found->second] != nullptr) {
      throw std::runtime_error(what + ": job (level " + std::to_string(r.level_index) +
                               ", trial " + std::to_string(r.trial) + ") twice");
    }
    slot[found->second] = &r;
  }
  std::vector<TrialResult> ordered;
  for (const auto& [job, slot] : by_job) {
    if (std::find(slot.begin(), slot.end(), nullptr) != slot.end()) continue;
    complete->insert(job);
    for (const TrialResult* r : slot) ordered.push_back(*r);
  }
  return ordered;
}

void WriteFile(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.Commit();
}

// The rows of trials.csv without its header line.
std::string RowsText(const std::vector<TrialResult>& rows) {
  const std::string csv = StudyCsv(rows);
  return csv.substr(csv.find('\n') + 1);
}

}  // namespace

StudyRunStatus RunFilterStudyInFolder(const StudyOptions& options,
                                      const StudyRunOptions& run) {
  if (run.shard_count < 1 || run.shard_index < 0 || run.shard_index >= run.shard_count) {
    throw std::invalid_argument("--shard must be I/N with 0 <= I < N");
  }
  CheckStudyOptions(options);
  std::filesystem::create_directories(run.out_dir);
  const std::string run_path = run.out_dir + "/run.txt";
  const std::string trials_path = run.out_dir + "/trials.csv";
  const std::string run_text = RunText(options);
  std::vector<TrialResult> kept;
  if (run.resume && std::filesystem::exists(run_path)) {
    if (ReadWhole(run_path) != run_text) {
      throw std::runtime_error(run_path + ": a run with other options; --resume "
                               "continues only the same run");
    }
    std::set<int> complete;
    kept = Ordered(options, ReadRows(trials_path), &complete, trials_path);
  } else if (!run.resume && std::filesystem::exists(trials_path)) {
    throw std::runtime_error(trials_path + ": exists (--resume continues it)");
  }
  WriteFile(run_path, run_text);
  WriteFile(trials_path, StudyCsv(kept));
  std::set<int> done;
  Ordered(options, kept, &done, trials_path);
  const int count = static_cast<int>(options.levels.size()) * options.trials;
  std::vector<int> todo;
  StudyRunStatus status;
  for (int job = run.shard_index; job < count; job += run.shard_count) {
    ++status.jobs_planned;
    if (done.count(job) == 0) todo.push_back(job);
  }
  status.jobs_done = status.jobs_planned - todo.size();
  AppendFile trials(trials_path);
  const auto start = std::chrono::steady_clock::now();
  double last_report = -1.0;
  const size_t resumed = status.jobs_done;
  if (run.progress != nullptr) {
    std::fprintf(run.progress, "filter-study: %zu of %zu jobs to run in %s\n", todo.size(),
                 status.jobs_planned, run.out_dir.c_str());
  }
  RunFilterStudyJobs(
      options, todo,
      [&](int, const std::vector<TrialResult>& rows) {
        trials.Append(RowsText(rows));
        ++status.jobs_done;
        const double seconds = SecondsSince(start);
        if (run.progress != nullptr &&
            (seconds - last_report >= 1.0 || status.jobs_done == status.jobs_planned)) {
          last_report = seconds;
          const double rate = (status.jobs_done - resumed) / std::max(seconds, 1e-9);
          std::fprintf(run.progress, "filter-study: %zu/%zu jobs, %.1f jobs/s, ETA %.0f s\n",
                       status.jobs_done, status.jobs_planned, rate,
                       (status.jobs_planned - status.jobs_done) / std::max(rate, 1e-9));
        }
      },
      run.stop);
  status.finished = status.jobs_done == status.jobs_planned;
  if (status.finished) {
    std::set<int> complete;
    const std::vector<TrialResult> rows =
        Ordered(options, ReadRows(trials_path), &complete, trials_path);
    WriteFile(trials_path, StudyCsv(rows));
    if (run.shard_count == 1) {
      WriteFile(run.out_dir + "/summary.md", StudySummaryTable(options, rows));
    }
  }
  return status;
}

void MergeFilterStudy(const std::vector<std::string>& shard_dirs,
                      const std::string& out_dir) {
  if (shard_dirs.empty()) throw std::invalid_argument("filter-study-merge: no shard folders");
  const std::string run_text = ReadWhole(shard_dirs[0] + "/run.txt");
  const StudyOptions options = ParseRunText(run_text, shard_dirs[0] + "/run.txt");
  std::vector<TrialResult> rows;
  for (const std::string& dir : shard_dirs) {
    if (ReadWhole(dir + "/run.txt") != run_text) {
      throw std::runtime_error(dir + "/run.txt: a shard of another run");
    }
    const std::vector<TrialResult> shard = ReadRows(dir + "/trials.csv");
    rows.insert(rows.end(), shard.begin(), shard.end());
  }
  std::set<int> complete;
  const std::vector<TrialResult> ordered = Ordered(options, rows, &complete, "filter-study-merge");
  const size_t count = options.levels.size() * options.trials;
  if (complete.size() != count) {
    throw std::runtime_error("filter-study-merge: " + std::to_string(complete.size()) +
                             " of " + std::to_string(count) + " jobs complete");
  }
  std::filesystem::create_directories(out_dir);
  WriteFile(out_dir + "/run.txt", run_text);
  WriteFile(out_dir + "/trials.csv", StudyCsv(ordered));
  WriteFile(out_dir + "/summary.md", StudySummaryTable(options, ordered));
}

}  // namespace lieslam::filter
