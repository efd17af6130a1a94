#include "src/io/log_records.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lieslam/io/input_error.h"

namespace lieslam {

const char* LogModelName(LogModel model) {
  switch (model) {
    case LogModel::kImu:
      return "imu";
    case LogModel::kGyroVelocity:
      return "gyro_velocity";
    case LogModel::kSe3Landmarks:
      return "se3_landmarks";
  }
  return "";
}

LogHeader ReadLogHeader(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  log_format::RecordReader reader(in, path);
  return log_format::ReadLogHeader(reader);
}

namespace log_format {
namespace {
constexpr const char* kMagic = "lieslam-log";
// Consecutive input records must satisfy t_{k+1} = t_k + dt_k to this
// absolute tolerance (s): 17-digit text is exact to ~1e-16 relative, so any
// real gap or overlap in logged time stamps is far above it.
constexpr double kTimeTolerance = 1e-9;
}  // namespace

void LineParser::Fail(const std::string& message) const {
  throw InputError(name_, line_, message);
}

void LineParser::ExpectCount(size_t values) const {
  if (tokens_.size() != values + 1) {
    Fail("'" + tokens_[0] + "' needs " + std::to_string(values) +
         " values, got " + std::to_string(tokens_.size() - 1));
  }
}

double LineParser::Double(size_t i) const {
  const std::string& token = tokens_[i];
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE ||
      !std::isfinite(value)) {
    Fail("value " + std::to_string(i) + " of '" + tokens_[0] +
         "' is not a finite number: '" + PrintableField(token) + "'");
  }
  return value;
}

double LineParser::Positive(size_t i, const std::string& what) const {
  const double value = Double(i);
  if (!(value > 0)) Fail(what + " must be positive");
  return value;
}

int LineParser::Int(size_t i) const {
  const std::string& token = tokens_[i];
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(token.c_str(), &end, 10);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE || value < 0 ||
      value > 1000000000L) {
    Fail("value " + std::to_string(i) + " of '" + tokens_[0] +
         "' is not a non-negative integer: '" + PrintableField(token) + "'");
  }
  return static_cast<int>(value);
}

Eigen::Quaterniond LineParser::UnitQuaternion(size_t i) const {
  const Eigen::Vector4d xyzw = Doubles<4>(i);
  const Eigen::Quaterniond q(xyzw(3), xyzw(0), xyzw(1), xyzw(2));
  const double norm_error = std::abs(q.norm() - 1.0);
  if (norm_error > 1e-6) Fail("quaternion is not unit");
  return norm_error > 1e-15 ? q.normalized() : q;
}

bool RecordReader::Next() {
  for (std::string line; std::getline(in_, line);) {
    ++line_number_;
    std::istringstream stream(line);
    tokens_.clear();
    for (std::string token; stream >> token;) tokens_.push_back(token);
    if (!tokens_.empty() && tokens_[0][0] != '#') return true;
  }
  return false;
}

LogHeader ReadLogHeader(RecordReader& reader) {
  if (!reader.Next()) {
    throw InputError(reader.name(), 0, "empty file (no 'lieslam-log' version)");
  }
  const LineParser version = reader.record();
  if (version.type() != kMagic) {
    version.Fail("first record must be 'lieslam-log VERSION'");
  }
  version.ExpectCount(1);
  LogHeader header;
  header.version = version.Int(1);
  if (header.version < 1 || header.version > kLatestLogVersion) {
    version.Fail("unsupported log version " + PrintableField(version.token(1)) +
                 " (this reader: 1 to " + std::to_string(kLatestLogVersion) +
                 ")");
  }
  if (header.version == 1) {
    header.model = LogModel::kImu;
    return header;
  }
  const std::string kModelMessage =
      "the record after 'lieslam-log " + std::to_string(header.version) +
      "' must be " +
      (header.version >= 3
           ? "'model imu', 'model gyro_velocity' or 'model se3_landmarks'"
           : "'model imu' or 'model gyro_velocity'");
  if (!reader.Next()) {
    throw InputError(reader.name(), reader.line_number(), kModelMessage);
  }
  const LineParser model = reader.record();
  if (model.type() != "model") model.Fail(kModelMessage);
  model.ExpectCount(1);
  if (model.token(1) == "imu") {
    header.model = LogModel::kImu;
  } else if (model.token(1) == "gyro_velocity") {
    header.model = LogModel::kGyroVelocity;
  } else if (model.token(1) == "se3_landmarks" && header.version >= 3) {
    header.model = LogModel::kSe3Landmarks;
  } else if (model.token(1) == "se3_landmarks") {
    model.Fail("model se3_landmarks needs 'lieslam-log 3'");
  } else {
    model.Fail("unknown model '" + PrintableField(model.token(1)) +
               "' (imu, gyro_velocity or se3_landmarks)");
  }
  return header;
}

bool HeaderTracker::Header(const LineParser& p) {
  for (size_t i = 0; i < types_.size(); ++i) {
    if (p.type() != types_[i]) continue;
    if (in_body_) p.Fail("header record '" + p.type() + "' after data");
    if (seen_[i]) p.Fail("duplicate '" + p.type() + "' record");
    seen_[i] = true;
    return true;
  }
  return false;
}

void HeaderTracker::Data(const LineParser& p) {
  if (std::find(data_types_.begin(), data_types_.end(), p.type()) ==
      data_types_.end()) {
    p.Fail("unknown record '" + PrintableField(p.type()) + "'");
  }
  if (in_body_) return;
  for (size_t i = 0; i < num_required_; ++i) {
    if (seen_[i]) continue;
    std::string names;
    for (size_t j = 0; j < num_required_; ++j) {
      names += (names.empty() ? "" : ", ") + types_[j];
    }
    p.Fail("data record before the header (" + names + ") is complete");
  }
  in_body_ = true;
}

double TimedStep(const LineParser& p, double* next_time) {
  const double t = p.Double(1);
  const double dt = p.Double(2);
  if (std::abs(t - *next_time) > kTimeTolerance) {
    p.Fail(p.type() + " time " + p.token(1) + " out of order: expected " +
           std::to_string(*next_time));
  }
  if (!(dt > 0)) p.Fail(p.type() + " dt must be positive");
  *next_time = t + dt;
  return dt;
}

void CheckMeasurement(const LineParser& p, const char* state,
                      const char* input_type, int num_inputs,
                      int previous_state, int num_landmarks) {
  const int k = p.Int(1);
  if (k > num_inputs) {
    p.Fail(p.type() + " at " + state + " " + p.token(1) + " before the " +
           input_type + " record that reaches it");
  }
  if (k < previous_state) {
    p.Fail(p.type() + " " + state + " " + p.token(1) + " out of order");
  }
  if (p.Int(2) >= num_landmarks) {
    p.Fail("landmark " + p.token(2) + " out of range (landmarks " +
           std::to_string(num_landmarks) + ")");
  }
}

void CheckNextIndex(const LineParser& p, size_t expected) {
  if (p.Int(1) != static_cast<int>(expected)) {
    p.Fail(p.type() + " " + p.token(1) + " out of order: expected " +
           std::to_string(expected));
  }
}

void WriteDoubles(std::ostream& out, std::initializer_list<double> values) {
  char buffer[32];
  for (double v : values) {
    std::snprintf(buffer, sizeof(buffer), " %.17g", v);
    out << buffer;
  }
}

void WriteVector(std::ostream& out, const Eigen::Vector3d& v) {
  WriteDoubles(out, {v.x(), v.y(), v.z()});
}

void WriteQuaternion(std::ostream& out, const Eigen::Quaterniond& q) {
  WriteDoubles(out, {q.x(), q.y(), q.z(), q.w()});
}

SE3d ReadPose(const LineParser& p, size_t i) {
  return SE3d::FromUnitQuaternionAndVectors(p.UnitQuaternion(i), p.Vector(i + 4));
}

void WritePose(std::ostream& out, const SE3d& pose) {
  WriteQuaternion(out, pose.quaternion());
  WriteVector(out, pose.vector(0));
}

void WriteLogHeader(std::ostream& out, const LogHeader& header) {
  out << kMagic << " " << header.version << "\n";
  if (header.version >= 2) out << "model " << LogModelName(header.model) << "\n";
}

int LandmarkCount(const LineParser& p) {
  p.ExpectCount(1);
  const int count = p.Int(1);
  if (count > kMaxLandmarks) {
    p.Fail("landmarks " + p.token(1) + " exceeds the limit of " +
           std::to_string(kMaxLandmarks));
  }
  return count;
}

bool ReadSharedHeaderRecord(const LineParser& p, int* num_landmarks,
                            double* start_time, double* next_time) {
  if (p.type() == "landmarks") {
    *num_landmarks = LandmarkCount(p);
    return true;
  }
  if (p.type() == "start_time") {
    p.ExpectCount(1);
    *start_time = p.Double(1);
    *next_time = *start_time;
    return true;
  }
  return false;
}

TimedInput ReadTimedInput(const LineParser& p, double* next_time) {
  p.ExpectCount(8);
  TimedInput input;
  input.dt = TimedStep(p, next_time);
  input.first = p.Vector(3);
  input.second = p.Vector(6);
  return input;
}

void CheckSequenceLength(const std::string& name, int line, const char* record,
                         size_t count, const char* what, const char* input,
                         int expected) {
  if (count == 0 || static_cast<int>(count) == expected) return;
  throw InputError(name, line,
                   std::string(record) + " records for " +
                       std::to_string(count) + " " + what + ", but the " +
                       input + " records give " + std::to_string(expected));
}

void WriteSharedHeader(std::ostream& out, int num_landmarks, double start_time) {
  out << "landmarks " << num_landmarks << "\nstart_time";
  WriteDoubles(out, {start_time});
  out << "\n";
}

void WriteTimedInput(std::ostream& out, const char* type, double t, double dt,
                     const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  out << type;
  WriteDoubles(out, {t, dt});
  WriteVector(out, a);
  WriteVector(out, b);
  out << "\n";
}

}  // namespace log_format
}  // namespace lieslam
