#include "lieslam/imu/imu_log.h"

#include <string>

#include "lieslam/io/input_error.h"
#include "src/io/log_records.h"

namespace lieslam::imu {
namespace {

using log_format::LineParser;

// 16 values [qx qy qz qw v r b_g b_a] from value i on.
ExtendedPoseBiasd State(const LineParser& p, size_t i) {
  // The quaternion first: a bad value is named in reading order.
  const Eigen::Quaterniond q = p.UnitQuaternion(i);
  return ExtendedPoseBiasd::FromUnitQuaternionAndVectors(
      q, p.Doubles<ExtendedPoseBiasd::Vectors::RowsAtCompileTime>(i + 4));
}

void WriteState(std::ostream& out, const ExtendedPoseBiasd& x) {
  log_format::WriteQuaternion(out, x.quaternion());
  for (int i = 0; i < 12; ++i) log_format::WriteDoubles(out, {x.vectors()(i)});
}

}  // namespace

Dataset ReadImuLog(std::istream& in, const std::string& name) {
  log_format::RecordReader reader(in, name);
  const LogHeader log_header = log_format::ReadLogHeader(reader);
  const LogModel model = log_header.model;
  if (model != LogModel::kImu) {
    throw InputError(name, reader.line_number(),
                     std::string("a ") + LogModelName(model) +
                         " log, not an IMU log");
  }
  Dataset data;
  log_format::HeaderTracker header(
      {"gravity", "noise", "prior", "landmarks", "start_time"},
      {"imu", "relpos", "true_state", "true_landmark"}, {"noise_density"});
  double next_time = 0.0;
  while (reader.Next()) {
    const LineParser p = reader.record();
    const std::string& type = p.type();
    if (header.Header(p)) {
      if (type == "gravity") {
        p.ExpectCount(3);
        data.gravity = p.Vector(1);
      } else if (type == "noise") {
        p.ExpectCount(6);
        data.noise = {p.Double(1), p.Double(2), p.Double(3), p.Double(4),
                      p.Double(5), p.Double(6)};
        if (!(data.noise.gyro > 0 && data.noise.accel > 0 &&
              data.noise.gyro_bias > 0 && data.noise.accel_bias > 0 &&
              data.noise.landmark > 0 && data.noise.position > 0)) {
          p.Fail("noise standard deviations must be positive");
        }
      } else if (type == "noise_density") {
        if (log_header.version < kImuLogNoiseDensityVersion) {
          p.Fail("noise_density needs 'lieslam-log " +
                 std::to_string(kImuLogNoiseDensityVersion) + "'");
        }
        p.ExpectCount(4);
        const ImuNoiseDensity density{p.Double(1), p.Double(2), p.Double(3),
                                      p.Double(4)};
        if (!(density.gyro_density > 0 && density.accel_density > 0 &&
              density.gyro_random_walk > 0 && density.accel_random_walk > 0)) {
          p.Fail("noise_density values must be positive");
        }
        data.noise_density = density;
      } else if (type == "prior") {
        log_format::ReadPrior(p, 16, State, &data.prior);
      } else {
        log_format::ReadSharedHeaderRecord(p, &data.num_landmarks,
                                           &data.start_time, &next_time);
      }
      continue;
    }
    header.Data(p);
    if (type == "imu") {
      const log_format::TimedInput input =
          log_format::ReadTimedInput(p, &next_time);
      data.inputs.push_back({input.dt, input.first, input.second});
    } else if (type == "relpos") {
      p.ExpectCount(5);
      log_format::CheckMeasurement(
          p, "state", "imu", static_cast<int>(data.inputs.size()),
          data.measurements.empty() ? 0 : data.measurements.back().state,
          data.num_landmarks);
      data.measurements.push_back({p.Int(1), p.Int(2), p.Vector(3)});
    } else if (type == "true_state") {
      p.ExpectCount(17);
      log_format::CheckNextIndex(p, data.true_states.size());
      data.true_states.push_back(State(p, 2));
    } else {
      p.ExpectCount(4);
      if (p.Int(1) != static_cast<int>(data.true_landmarks.size()) ||
          p.Int(1) >= data.num_landmarks) {
        p.Fail("true_landmark " + p.token(1) + " out of order or range");
      }
      data.true_landmarks.push_back(p.Vector(2));
    }
  }
  const int line_number = reader.line_number();
  if (!header.in_body()) throw InputError(name, line_number, "no data records");
  log_format::CheckSequenceLength(name, line_number, "true_state",
                                  data.true_states.size(), "states", "imu",
                                  data.num_states());
  if (!data.true_landmarks.empty() &&
      static_cast<int>(data.true_landmarks.size()) != data.num_landmarks) {
    throw InputError(name, line_number, "true_landmark count differs from 'landmarks'");
  }
  return data;
}

Dataset ReadImuLog(const std::string& path) {
  return log_format::ReadLogFile(
      path, [](std::istream& in, const std::string& name) {
        return ReadImuLog(in, name);
      });
}

void WriteImuLog(const Dataset& data, std::ostream& out) {
  log_format::WriteLogHeader(
      out, {data.noise_density ? kImuLogNoiseDensityVersion : kImuLogWriteVersion,
            LogModel::kImu});
  out << "gravity";
  log_format::WriteVector(out, data.gravity);
  out << "\nnoise";
  log_format::WriteDoubles(out, {data.noise.gyro, data.noise.accel, data.noise.gyro_bias,
                     data.noise.accel_bias, data.noise.landmark,
                     data.noise.position});
  if (data.noise_density) {
    const ImuNoiseDensity& density = *data.noise_density;
    out << "\nnoise_density";
    log_format::WriteDoubles(out, {density.gyro_density, density.accel_density,
                                   density.gyro_random_walk,
                                   density.accel_random_walk});
  }
  out << "\nprior";
  WriteState(out, data.prior.mean);
  for (int i = 0; i < epb::kDof; ++i) log_format::WriteDoubles(out, {data.prior.sigma(i)});
  out << "\n";
  log_format::WriteSharedHeader(out, data.num_landmarks, data.start_time);
  size_t next_measurement = 0;
  log_format::WriteStateSequence(
      data.num_states(), data.start_time,
      [&](int k) {
        if (data.true_states.empty()) return;
        out << "true_state " << k;
        WriteState(out, data.true_states[k]);
        out << "\n";
      },
      [&](int k) {
        for (; next_measurement < data.measurements.size() &&
               data.measurements[next_measurement].state == k;
             ++next_measurement) {
          const LandmarkMeasurement& m = data.measurements[next_measurement];
          out << "relpos " << m.state << " " << m.landmark;
          log_format::WriteVector(out, m.position);
          out << "\n";
        }
      },
      [&](int k, double t) {
        const ImuInput& u = data.inputs[k];
        log_format::WriteTimedInput(out, "imu", t, u.dt, u.gyro, u.accel);
        return u.dt;
      });
  for (size_t j = 0; j < data.true_landmarks.size(); ++j) {
    out << "true_landmark " << j;
    log_format::WriteVector(out, data.true_landmarks[j]);
    out << "\n";
  }
}

void WriteImuLog(const Dataset& data, const std::string& path) {
  log_format::WriteLogFile(path,
                           [&](std::ostream& out) { WriteImuLog(data, out); });
}

}  // namespace lieslam::imu
