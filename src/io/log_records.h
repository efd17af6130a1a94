// The one reader infrastructure of the lieslam log format (docs/LOG_FORMAT.md),
// shared by every model's reader and writer: line tokenizing and comment
// skipping (RecordReader), typed value parsing with "FILE:LINE: ..." errors
// (LineParser), the version line and, from version 2, the model record
// (ReadLogHeader), the header-before-data bookkeeping (HeaderTracker), and
// the 17-digit number printing that makes written logs read back bit for bit.
// Private to src/.
#ifndef LIESLAM_SRC_IO_LOG_RECORDS_H_
#define LIESLAM_SRC_IO_LOG_RECORDS_H_

#include <fstream>
#include <initializer_list>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/input_error.h"
#include "lieslam/io/log.h"
#include "lieslam/lie/se3.h"
#include "lieslam/models/prior.h"

namespace lieslam::log_format {

class LineParser {
 public:
  LineParser(const std::string& name, int line_number,
             const std::vector<std::string>& tokens)
      : name_(name), line_(line_number), tokens_(tokens) {}

  [[noreturn]] void Fail(const std::string& message) const;

  const std::string& type() const { return tokens_[0]; }
  const std::string& token(size_t i) const { return tokens_[i]; }
  int line() const { return line_; }

  void ExpectCount(size_t values) const;
  double Double(size_t i) const;
  // Double(i), which must be > 0; `what` names it in the message.
  double Positive(size_t i, const std::string& what) const;
  int Int(size_t i) const;
  Eigen::Vector3d Vector(size_t i) const { return Doubles<3>(i); }
  // Values i..i+N-1, read in order (so the first bad one is the one named),
  // each through Double.
  template <int N>
  Eigen::Matrix<double, N, 1> Doubles(size_t i) const {
    Eigen::Matrix<double, N, 1> values;
    for (int j = 0; j < N; ++j) values(j) = Double(i + j);
    return values;
  }
  // qx qy qz qw at i..i+3, unit to 1e-6; renormalized unless unit to 1e-15
  // already (what lieslam writes), so that written data reads back bit for
  // bit.
  Eigen::Quaterniond UnitQuaternion(size_t i) const;

 private:
  const std::string& name_;
  const int line_;
  const std::vector<std::string>& tokens_;
};

// Yields the records of a log one at a time, skipping blank lines and
// lines starting with '#'.
class RecordReader {
 public:
  RecordReader(std::istream& in, const std::string& name)
      : in_(in), name_(name) {}

  // Reads the next record; false at the end of the input.
  bool Next();
  // The current record (valid until the next call of Next).
  LineParser record() const { return {name_, line_number_, tokens_}; }
  const std::string& name() const { return name_; }
  int line_number() const { return line_number_; }

 private:
  std::istream& in_;
  const std::string name_;
  int line_number_ = 0;
  std::vector<std::string> tokens_;
};

// Reads the version line and, from version 2 on, the `model` record that
// follows it. Version 1 logs are IMU logs.
LogHeader ReadLogHeader(RecordReader& reader);

// Header records come first, each at most once; then the data records. The
// first data record requires every one of `header_types` (the optional ones
// may be absent); any other record type is unknown.
class HeaderTracker {
 public:
  HeaderTracker(std::vector<std::string> header_types,
                std::vector<std::string> data_types,
                std::vector<std::string> optional_header_types = {})
      : types_(std::move(header_types)),
        num_required_(types_.size()),
        data_types_(std::move(data_types)) {
    types_.insert(types_.end(), optional_header_types.begin(),
                  optional_header_types.end());
    seen_.assign(types_.size(), false);
  }

  // True if the record is a header record (checked: not after data, not
  // twice); false for any other record.
  bool Header(const LineParser& p);
  // Call for every other record: fails for an unknown type and, at the first
  // data record, for an incomplete header.
  void Data(const LineParser& p);
  bool in_body() const { return in_body_; }

 private:
  // The required types, then the optional ones.
  std::vector<std::string> types_;
  const size_t num_required_;
  const std::vector<std::string> data_types_;
  std::vector<bool> seen_;
  bool in_body_ = false;
};

// A timed input record `TYPE t dt ...`: t (value 1) must be `*next_time` to
// 1e-9 s and dt (value 2) positive; advances *next_time by dt and returns dt.
double TimedStep(const LineParser& p, double* next_time);

// A measurement record `TYPE k j ...` at state k (value 1) of landmark j
// (value 2): k must be reached by the `input_type` records read so far
// (num_inputs), not before `previous_state`, and j < num_landmarks. `state`
// names k in the messages ("state", "pose").
void CheckMeasurement(const LineParser& p, const char* state,
                      const char* input_type, int num_inputs,
                      int previous_state, int num_landmarks);

// An indexed record `TYPE i ...` (value 1) of a sequence that must run
// 0, 1, 2, ...: i must be `expected`.
void CheckNextIndex(const LineParser& p, size_t expected);

// The 'landmarks' header record: its count sizes the estimate (3 doubles
// each) before any measurement is read, so it is limited to kMaxLandmarks to
// keep a corrupt or hostile header from allocating gigabytes (simulated and
// logged problems have tens to hundreds).
constexpr int kMaxLandmarks = 1000000;
int LandmarkCount(const LineParser& p);

// The header records every model has: `landmarks N` (LandmarkCount) and
// `start_time T`, which also starts the clock of the timed inputs
// (*next_time). True if `p` was one of them.
bool ReadSharedHeaderRecord(const LineParser& p, int* num_landmarks,
                            double* start_time, double* next_time);

// The `prior` record: the mean from value 1 by read_mean(p, 1), taking
// `mean_values` values, then Group::kDof positive sigmas.
template <class Group, class ReadMean>
void ReadPrior(const LineParser& p, size_t mean_values, ReadMean read_mean,
               Prior<Group>* prior) {
  p.ExpectCount(mean_values + Group::kDof);
  prior->mean = read_mean(p, 1);
  for (int i = 0; i < Group::kDof; ++i) {
    prior->sigma(i) = p.Positive(1 + mean_values + i, "prior sigma");
  }
}

// A timed input record `TYPE t dt a_x a_y a_z b_x b_y b_z` (TimedStep).
struct TimedInput {
  double dt = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Vector3d second = Eigen::Vector3d::Zero();
};
TimedInput ReadTimedInput(const LineParser& p, double* next_time);

// At the end of a log (line `line`): throws "RECORD records for COUNT WHAT,
// but the INPUT records give EXPECTED" unless a sequence that is present
// (count > 0) has one record per state.
void CheckSequenceLength(const std::string& name, int line, const char* record,
                         size_t count, const char* what, const char* input,
                         int expected);

// Reads the log at `path` with read(stream, path); "PATH: cannot open" when
// it cannot be opened.
template <class Read>
auto ReadLogFile(const std::string& path, Read read) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  return read(in, path);
}

// Writes a log atomically (AtomicFile) with write(stream).
template <class Write>
void WriteLogFile(const std::string& path, Write write) {
  AtomicFile file(path);
  write(file.stream());
  file.Commit();
}

// Writes the records of a state sequence in the order the readers expect:
// for each state k, write_state(k) (its truth, if any), write_measurements(k)
// (those taken at k) and, but for the last state, the timed input record
// write_input(k, t) that drives it to k + 1, with t the time of state k
// (start_time plus the steps before); write_input returns the step dt.
template <class WriteState, class WriteMeasurements, class WriteInput>
void WriteStateSequence(int num_states, double start_time,
                        WriteState write_state,
                        WriteMeasurements write_measurements,
                        WriteInput write_input) {
  double t = start_time;
  for (int k = 0; k < num_states; ++k) {
    write_state(k);
    write_measurements(k);
    if (k + 1 < num_states) t += write_input(k, t);
  }
}

// Writes " %.17g" for each value.
void WriteDoubles(std::ostream& out, std::initializer_list<double> values);
void WriteVector(std::ostream& out, const Eigen::Vector3d& v);
void WriteQuaternion(std::ostream& out, const Eigen::Quaterniond& q);
// An SE(3) pose as 7 values [qx qy qz qw x y z] (the gyro-velocity and
// se3_landmarks models), read from value i on and written with leading
// spaces.
SE3d ReadPose(const LineParser& p, size_t i);
void WritePose(std::ostream& out, const SE3d& pose);
// The version line (and, from version 2 on, the model record).
void WriteLogHeader(std::ostream& out, const LogHeader& header);

// The shared header records `landmarks N` and `start_time T`, each on its
// own line.
void WriteSharedHeader(std::ostream& out, int num_landmarks, double start_time);

// A timed input record `TYPE t dt a b` and its newline.
void WriteTimedInput(std::ostream& out, const char* type, double t, double dt,
                     const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace lieslam::log_format

#endif  // LIESLAM_SRC_IO_LOG_RECORDS_H_
