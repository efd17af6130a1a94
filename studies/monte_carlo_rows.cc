#include "studies/monte_carlo_rows.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "lieslam/io/input_error.h"

namespace lieslam::imu {
namespace {

// One complete row of trials.csv or iterations.csv, split at its commas;
// its file's column names name the fields in the messages.
class Row {
 public:
  Row(const std::string& name, int line, const std::string& text,
      const std::vector<std::string>& columns)
      : name_(name), line_(line), fields_(Split(text, ',')), columns_(columns) {
    if (fields_.size() != columns_.size()) {
      Fail("expected " + std::to_string(columns_.size()) +
           " comma-separated fields, got " + std::to_string(fields_.size()));
    }
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(name_, line_, what);
  }

  // Any number strtod reads whole, "nan" and "inf" included: Number writes
  // them for a solve that diverged.
  double Double(size_t i) const {
    double value = 0.0;
    if (!ParseDouble(fields_[i], &value)) Expected(i, "a number");
    return value;
  }

  // The inverse of OptionalNumber; "nan" is read too (files of older
  // versions).
  double OptionalDouble(size_t i) const {
    return fields_[i].empty() ? std::numeric_limits<double>::quiet_NaN()
                              : Double(i);
  }

  int Count(size_t i) const {
    int value = 0;
    if (!ParseInt(fields_[i], &value) || value < 0) {
      Expected(i, "a non-negative integer");
    }
    return value;
  }

  NoiseSweep Sweep(size_t i) const {
    for (NoiseSweep sweep : kAllSweeps) {
      if (fields_[i] == NoiseSweepName(sweep)) return sweep;
    }
    Expected(i, "gyro, accel, gyro_bias, accel_bias or landmark");
  }

  JacobianMode Mode(size_t i) const {
    for (JacobianMode mode : {JacobianMode::kExact, JacobianMode::kThesis}) {
      if (fields_[i] == JacobianModeName(mode)) return mode;
    }
    Expected(i, "exact or thesis");
  }

  [[noreturn]] void Expected(size_t i, const std::string& what) const {
    Fail(columns_[i] + " must be " + what + ", got '" +
         PrintableField(fields_[i]) + "'");
  }

 private:
  const std::string& name_;
  const int line_;
  const std::vector<std::string> fields_;
  const std::vector<std::string>& columns_;
};

// The column names of a header constant.
std::vector<std::string> Columns(const std::string& header) {
  return Split(header.substr(0, header.size() - 1), ',');
}

// The key columns of a row (the first six of both files).
struct RowKey {
  PlannedTrial planned;
  int approach = 0;
  JacobianMode mode = JacobianMode::kExact;
};

RowKey ReadRowKey(const Row& row) {
  RowKey key;
  key.planned.key.sweep = row.Sweep(0);
  key.planned.key.level_index = row.Count(1);
  key.planned.level = row.Double(2);
  key.planned.key.trial = row.Count(3);
  key.approach = row.Count(4);
  if (key.approach < 1 || key.approach > kNumApproaches) {
    row.Expected(4, "1 to " + std::to_string(kNumApproaches));
  }
  key.mode = row.Mode(5);
  return key;
}

Accuracy ReadAccuracy(const Row& row, size_t first) {
  Accuracy r;
  r.attitude_rmse_deg = row.Double(first);
  r.velocity_rmse = row.Double(first + 1);
  r.position_rmse = row.Double(first + 2);
  r.gyro_bias_rmse = row.Double(first + 3);
  r.accel_bias_rmse = row.Double(first + 4);
  r.landmark_rmse = row.Double(first + 5);
  return r;
}

std::string KeyText(const TrialKey& key) {
  return std::string(NoiseSweepName(key.sweep)) + ":" +
         std::to_string(key.level_index) + ":" + std::to_string(key.trial);
}

}  // namespace

// The trial keys' names and order are defined here, with the rows that
// spell them, rather than beside the runs (monte_carlo.cc), so that the
// rows' readers link without the solvers.
const char* NoiseSweepName(NoiseSweep sweep) {
  switch (sweep) {
    case NoiseSweep::kGyro: return "gyro";
    case NoiseSweep::kAccel: return "accel";
    case NoiseSweep::kGyroBias: return "gyro_bias";
    case NoiseSweep::kAccelBias: return "accel_bias";
    case NoiseSweep::kLandmark: return "landmark";
  }
  return "";
}

bool TrialKey::operator<(const TrialKey& other) const {
  return std::make_tuple(static_cast<int>(sweep), level_index, trial) <
         std::make_tuple(static_cast<int>(other.sweep), other.level_index,
                         other.trial);
}

bool TrialKey::operator==(const TrialKey& other) const {
  return sweep == other.sweep && level_index == other.level_index &&
         trial == other.trial;
}

NoiseSweep ParseOneSweep(const std::string& name) {
  for (NoiseSweep sweep : kAllSweeps) {
    if (name == NoiseSweepName(sweep)) return sweep;
  }
  throw std::invalid_argument(
      "sweep must be gyro, accel, gyro_bias, accel_bias, landmark or all, "
      "got '" + name + "'");
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0';
}

bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || parsed < INT_MIN || parsed > INT_MAX) {
    return false;
  }
  *value = static_cast<int>(parsed);
  return true;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

std::string Seconds(double seconds) {
  const int size = std::snprintf(nullptr, 0, "%.6f", seconds);
  std::string text(static_cast<size_t>(size), '\0');
  std::snprintf(text.data(), text.size() + 1, "%.6f", seconds);
  return text;
}

std::string OptionalNumber(double value) {
  return std::isnan(value) ? std::string() : Number(value);
}

std::string KeyColumns(const PlannedTrial& trial, const SolveResult& solve) {
  return std::string(NoiseSweepName(trial.key.sweep)) + "," +
         std::to_string(trial.key.level_index) + "," + Number(trial.level) +
         "," + std::to_string(trial.key.trial) + "," +
         std::to_string(solve.approach) + "," + JacobianModeName(solve.mode);
}

std::string AccuracyColumns(const Accuracy& r) {
  return Number(r.attitude_rmse_deg) + "," + Number(r.velocity_rmse) + "," +
         Number(r.position_rmse) + "," + Number(r.gyro_bias_rmse) + "," +
         Number(r.accel_bias_rmse) + "," + Number(r.landmark_rmse);
}

std::string TrialRows(const TrialResult& result) {
  std::string rows;
  for (const SolveResult& s : result.solves) {
    rows += KeyColumns(result.planned, s) + "," + Number(s.final_cost) + "," +
            std::to_string(s.iterations) + "," + (s.converged ? "1" : "0") +
            "," + AccuracyColumns(s.accuracy) + "," + OptionalNumber(s.nees) +
            "," + Seconds(s.time) + "\n";
  }
  return rows;
}

std::string IterationRows(const TrialResult& result) {
  std::string rows;
  for (const SolveResult& s : result.solves) {
    for (size_t i = 0; i < s.history.size(); ++i) {
      rows += KeyColumns(result.planned, s) + "," + std::to_string(i) + "," +
              Number(s.history[i].cost) + "," +
              AccuracyColumns(s.history[i].accuracy) + "\n";
    }
  }
  return rows;
}

std::vector<std::string> CompleteLines(std::istream& in,
                                       const std::string& name,
                                       const std::string& header) {
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  std::vector<std::string> lines;
  size_t begin = 0;
  while (true) {
    const size_t end = content.find('\n', begin);
    if (end == std::string::npos) break;
    lines.push_back(content.substr(begin, end - begin));
    begin = end + 1;
  }
  if (lines.empty()) return {};
  if (lines.front() + "\n" != header) {
    throw InputError(name, 1, "unexpected header");
  }
  lines.erase(lines.begin());
  return lines;
}

std::map<TrialKey, TrialResult> ReadTrialsCsv(std::istream& in,
                                              const std::string& name) {
  const std::vector<std::string> columns = Columns(kTrialsHeader);
  const std::vector<std::string> lines = CompleteLines(in, name, kTrialsHeader);
  std::map<TrialKey, TrialResult> trials;
  for (size_t i = 0; i < lines.size(); ++i) {
    // Line 1 is the header.
    const Row row(name, static_cast<int>(i) + 2, lines[i], columns);
    const RowKey key = ReadRowKey(row);
    SolveResult solve;
    solve.approach = key.approach;
    solve.mode = key.mode;
    solve.final_cost = row.Double(6);
    solve.iterations = row.Count(7);
    const int converged = row.Count(8);
    if (converged > 1) row.Expected(8, "0 or 1");
    solve.converged = converged == 1;
    solve.accuracy = ReadAccuracy(row, 9);
    solve.nees = row.OptionalDouble(15);
    solve.time = row.Double(16);
    TrialResult& trial = trials[key.planned.key];
    for (const SolveResult& other : trial.solves) {
      if (other.approach == solve.approach && other.mode == solve.mode) {
        row.Fail("a second row of trial " + KeyText(key.planned.key) +
                 ", approach " + std::to_string(solve.approach) + ", " +
                 JacobianModeName(solve.mode));
      }
    }
    trial.planned = key.planned;
    trial.solves.push_back(solve);
  }
  return trials;
}

void ReadIterationsCsv(std::istream& in, const std::string& name,
                       std::map<TrialKey, TrialResult>* trials) {
  const std::vector<std::string> columns = Columns(kIterationsHeader);
  const std::vector<std::string> lines =
      CompleteLines(in, name, kIterationsHeader);
  for (size_t i = 0; i < lines.size(); ++i) {
    const Row row(name, static_cast<int>(i) + 2, lines[i], columns);
    const RowKey key = ReadRowKey(row);
    const int iteration = row.Count(6);
    IterationResult record;
    record.cost = row.Double(7);
    record.accuracy = ReadAccuracy(row, 8);
    const auto trial = trials->find(key.planned.key);
    if (trial == trials->end()) continue;
    for (SolveResult& solve : trial->second.solves) {
      if (solve.approach == key.approach && solve.mode == key.mode &&
          solve.history.size() == static_cast<size_t>(iteration)) {
        solve.history.push_back(record);
      }
    }
  }
}

}  // namespace lieslam::imu
