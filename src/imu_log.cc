#include "lieslam/imu/imu_log.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/input_error.h"

namespace lieslam::imu {
namespace {

constexpr const char* kMagic = "lieslam-log";
// Consecutive imu records must satisfy t_{k+1} = t_k + dt_k to this absolute
// tolerance (s): 17-digit text is exact to ~1e-16 relative, so any real gap
// or overlap in logged time stamps is far above it.
constexpr double kTimeTolerance = 1e-9;
// The 'landmarks' header sizes the estimate (3 doubles each) before any
// measurement is read; a limit keeps a corrupt or hostile header from
// allocating gigabytes. Simulated and logged problems have hundreds.
constexpr int kMaxLandmarks = 1000000;

class LineParser {
 public:
  LineParser(const std::string& name, int line_number,
             const std::vector<std::string>& tokens)
      : name_(name), line_(line_number), tokens_(tokens) {}

  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(name_, line_, message);
  }

  void ExpectCount(size_t values) const {
    if (tokens_.size() != values + 1) {
      Fail("'" + PrintableField(tokens_[0]) + "' needs " + std::to_string(values) +
           " values, got " + std::to_string(tokens_.size() - 1));
    }
  }

  double Double(size_t i) const {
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

  int Int(size_t i) const {
    const std::string& token = tokens_[i];
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(token.c_str(), &end, 10);
    if (end == token.c_str() || *end != '\0' || errno == ERANGE || value < 0 ||
        value > 1000000000L) {
      Fail("value " + std::to_string(i) + " of '" + tokens_[0] +
           "' is not a non-negative integer: '" + PrintableField(token) +
           "'");
    }
    return static_cast<int>(value);
  }

  Eigen::Vector3d Vector(size_t i) const {
    return {Double(i), Double(i + 1), Double(i + 2)};
  }

  // 16 values [qx qy qz qw v r b_g b_a]; the quaternion must be unit to
  // 1e-6. It is renormalized unless it is unit to 1e-15 already (what
  // lieslam writes), so that written data reads back bit for bit.
  ExtendedPoseBiasd State(size_t i) const {
    const Eigen::Quaterniond q(Double(i + 3), Double(i), Double(i + 1),
                               Double(i + 2));
    const double norm_error = std::abs(q.norm() - 1.0);
    if (norm_error > 1e-6) Fail("quaternion is not unit");
    ExtendedPoseBiasd::Vectors vectors;
    vectors << Vector(i + 4), Vector(i + 7), Vector(i + 10), Vector(i + 13);
    return ExtendedPoseBiasd::FromUnitQuaternionAndVectors(
        norm_error > 1e-15 ? q.normalized() : q, vectors);
  }

 private:
  const std::string& name_;
  const int line_;
  const std::vector<std::string>& tokens_;
};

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

void WriteState(std::ostream& out, const ExtendedPoseBiasd& x) {
  const Eigen::Vector4d q = x.quaternion().coeffs();
  WriteDoubles(out, {q(0), q(1), q(2), q(3)});
  for (int i = 0; i < 12; ++i) WriteDoubles(out, {x.vectors()(i)});
}

}  // namespace

ImuDataset ReadImuLog(std::istream& in, const std::string& name) {
  ImuDataset data;
  bool has_gravity = false, has_noise = false, has_prior = false,
       has_landmarks = false, has_start = false, in_body = false;
  double next_time = 0.0;
  std::string line;
  int line_number = 0;
  bool has_version = false;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream stream(line);
    std::vector<std::string> tokens;
    for (std::string token; stream >> token;) tokens.push_back(token);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const LineParser p(name, line_number, tokens);
    const std::string& type = tokens[0];
    if (!has_version) {
      if (type != kMagic) p.Fail("first record must be 'lieslam-log 1'");
      p.ExpectCount(1);
      if (p.Int(1) != kLogVersion) {
        p.Fail("unsupported log version " + PrintableField(tokens[1]) +
               " (this reader: 1)");
      }
      has_version = true;
      continue;
    }
    const bool header = type == "gravity" || type == "noise" ||
                        type == "prior" || type == "landmarks" ||
                        type == "start_time";
    if (header && in_body) p.Fail("header record '" + type + "' after data");
    auto once = [&](bool& seen) {
      if (seen) p.Fail("duplicate '" + type + "' record");
      seen = true;
    };
    if (type == "gravity") {
      once(has_gravity);
      p.ExpectCount(3);
      data.gravity = p.Vector(1);
    } else if (type == "noise") {
      once(has_noise);
      p.ExpectCount(6);
      data.noise = {p.Double(1), p.Double(2), p.Double(3), p.Double(4),
                    p.Double(5), p.Double(6)};
      if (!(data.noise.gyro > 0 && data.noise.accel > 0 &&
            data.noise.gyro_bias > 0 && data.noise.accel_bias > 0 &&
            data.noise.landmark > 0 && data.noise.position > 0)) {
        p.Fail("noise standard deviations must be positive");
      }
    } else if (type == "prior") {
      once(has_prior);
      p.ExpectCount(31);
      data.prior.mean = p.State(1);
      for (int i = 0; i < epb::kDof; ++i) {
        data.prior.sigma(i) = p.Double(17 + i);
        if (!(data.prior.sigma(i) > 0)) p.Fail("prior sigma must be positive");
      }
    } else if (type == "landmarks") {
      once(has_landmarks);
      p.ExpectCount(1);
      data.num_landmarks = p.Int(1);
      if (data.num_landmarks > kMaxLandmarks) {
        p.Fail("landmarks " + tokens[1] + " exceeds the limit of " +
               std::to_string(kMaxLandmarks));
      }
    } else if (type == "start_time") {
      once(has_start);
      p.ExpectCount(1);
      data.start_time = p.Double(1);
      next_time = data.start_time;
    } else if (type == "imu" || type == "relpos" || type == "true_state" ||
               type == "true_landmark") {
      if (!in_body) {
        if (!(has_gravity && has_noise && has_prior && has_landmarks &&
              has_start)) {
          p.Fail("data record before the header (gravity, noise, prior, "
                 "landmarks, start_time) is complete");
        }
        in_body = true;
      }
      if (type == "imu") {
        p.ExpectCount(8);
        const double t = p.Double(1);
        ImuInput input;
        input.dt = p.Double(2);
        input.gyro = p.Vector(3);
        input.accel = p.Vector(6);
        if (std::abs(t - next_time) > kTimeTolerance) {
          p.Fail("imu time " + tokens[1] + " out of order: expected " +
                 std::to_string(next_time));
        }
        if (!(input.dt > 0)) p.Fail("imu dt must be positive");
        next_time = t + input.dt;
        data.inputs.push_back(input);
      } else if (type == "relpos") {
        p.ExpectCount(5);
        LandmarkMeasurement m{p.Int(1), p.Int(2), p.Vector(3)};
        if (m.state > static_cast<int>(data.inputs.size())) {
          p.Fail("relpos at state " + tokens[1] +
                 " before the imu record that reaches it");
        }
        if (!data.measurements.empty() &&
            m.state < data.measurements.back().state) {
          p.Fail("relpos state " + tokens[1] + " out of order");
        }
        if (m.landmark >= data.num_landmarks) {
          p.Fail("landmark " + tokens[2] + " out of range (landmarks " +
                 std::to_string(data.num_landmarks) + ")");
        }
        data.measurements.push_back(m);
      } else if (type == "true_state") {
        p.ExpectCount(17);
        if (p.Int(1) != static_cast<int>(data.true_states.size())) {
          p.Fail("true_state " + tokens[1] + " out of order: expected " +
                 std::to_string(data.true_states.size()));
        }
        data.true_states.push_back(p.State(2));
      } else {
        p.ExpectCount(4);
        if (p.Int(1) != static_cast<int>(data.true_landmarks.size()) ||
            p.Int(1) >= data.num_landmarks) {
          p.Fail("true_landmark " + tokens[1] + " out of order or range");
        }
        data.true_landmarks.push_back(p.Vector(2));
      }
    } else {
      p.Fail("unknown record '" + PrintableField(type) + "'");
    }
  }
  if (!has_version) throw InputError(name, 0, "empty file (no 'lieslam-log 1')");
  if (!in_body) throw InputError(name, line_number, "no data records");
  if (!data.true_states.empty() &&
      static_cast<int>(data.true_states.size()) != data.num_states()) {
    throw InputError(name, line_number,
                     "true_state records for " +
                         std::to_string(data.true_states.size()) +
                         " states, but the imu records give " +
                         std::to_string(data.num_states()));
  }
  if (!data.true_landmarks.empty() &&
      static_cast<int>(data.true_landmarks.size()) != data.num_landmarks) {
    throw InputError(name, line_number, "true_landmark count differs from 'landmarks'");
  }
  return data;
}

ImuDataset ReadImuLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  return ReadImuLog(in, path);
}

void WriteImuLog(const ImuDataset& data, std::ostream& out) {
  out << kMagic << " " << kLogVersion << "\n";
  out << "gravity";
  WriteVector(out, data.gravity);
  out << "\nnoise";
  WriteDoubles(out, {data.noise.gyro, data.noise.accel, data.noise.gyro_bias,
                     data.noise.accel_bias, data.noise.landmark,
                     data.noise.position});
  out << "\nprior";
  WriteState(out, data.prior.mean);
  for (int i = 0; i < epb::kDof; ++i) WriteDoubles(out, {data.prior.sigma(i)});
  out << "\nlandmarks " << data.num_landmarks << "\nstart_time";
  WriteDoubles(out, {data.start_time});
  out << "\n";
  double t = data.start_time;
  size_t next_measurement = 0;
  for (int k = 0; k < data.num_states(); ++k) {
    if (!data.true_states.empty()) {
      out << "true_state " << k;
      WriteState(out, data.true_states[k]);
      out << "\n";
    }
    for (; next_measurement < data.measurements.size() &&
           data.measurements[next_measurement].state == k;
         ++next_measurement) {
      const LandmarkMeasurement& m = data.measurements[next_measurement];
      out << "relpos " << m.state << " " << m.landmark;
      WriteVector(out, m.position);
      out << "\n";
    }
    if (k + 1 < data.num_states()) {
      const ImuInput& u = data.inputs[k];
      out << "imu";
      WriteDoubles(out, {t, u.dt});
      WriteVector(out, u.gyro);
      WriteVector(out, u.accel);
      out << "\n";
      t += u.dt;
    }
  }
  for (size_t j = 0; j < data.true_landmarks.size(); ++j) {
    out << "true_landmark " << j;
    WriteVector(out, data.true_landmarks[j]);
    out << "\n";
  }
}

void WriteImuLog(const ImuDataset& data, const std::string& path) {
  AtomicFile file(path);
  WriteImuLog(data, file.stream());
  file.Commit();
}

}  // namespace lieslam::imu
