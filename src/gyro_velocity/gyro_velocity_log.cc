#include "lieslam/gyro_velocity/gyro_velocity_log.h"

#include "lieslam/io/input_error.h"
#include "src/io/log_records.h"

namespace lieslam::gyro_velocity {

using log_format::LineParser;

std::vector<double> Dataset::PoseTimes() const {
  std::vector<double> times{start_time};
  for (const Input& input : inputs) times.push_back(times.back() + input.dt);
  return times;
}

Dataset ReadGyroVelocityLog(std::istream& in, const std::string& name) {
  log_format::RecordReader reader(in, name);
  const LogModel model = log_format::ReadLogHeader(reader).model;
  if (model != LogModel::kGyroVelocity) {
    throw InputError(name, reader.line_number(),
                     (model == LogModel::kImu
                          ? std::string("an IMU")
                          : std::string("a ") + LogModelName(model)) +
                         " log, not a gyro_velocity log");
  }
  Dataset data;
  log_format::HeaderTracker header(
      {"camera", "camera_in_vehicle", "noise", "prior", "landmarks",
       "start_time"},
      {"gyrovel", "stereo", "landmark", "true_pose"});
  double next_time = 0.0;
  while (reader.Next()) {
    const LineParser p = reader.record();
    const std::string& type = p.type();
    if (header.Header(p)) {
      if (type == "camera") {
        p.ExpectCount(5);
        data.camera.fu = p.Positive(1, "fu");
        data.camera.fv = p.Positive(2, "fv");
        data.camera.cu = p.Double(3);
        data.camera.cv = p.Double(4);
        data.camera.baseline = p.Positive(5, "baseline");
      } else if (type == "camera_in_vehicle") {
        p.ExpectCount(7);
        data.camera.camera_in_vehicle = log_format::ReadPose(p, 1);
      } else if (type == "noise") {
        p.ExpectCount(10);
        for (int i = 0; i < 6; ++i) {
          data.input_variances(i) = p.Positive(1 + i, "noise variances");
        }
        for (int i = 0; i < 4; ++i) {
          data.pixel_variances(i) = p.Positive(7 + i, "noise variances");
        }
      } else if (type == "prior") {
        log_format::ReadPrior(p, 7, log_format::ReadPose, &data.prior);
      } else {
        log_format::ReadSharedHeaderRecord(p, &data.num_landmarks,
                                           &data.start_time, &next_time);
      }
      continue;
    }
    header.Data(p);
    if (type == "gyrovel") {
      const log_format::TimedInput input =
          log_format::ReadTimedInput(p, &next_time);
      data.inputs.push_back({input.dt, input.first, input.second});
    } else if (type == "stereo") {
      p.ExpectCount(6);
      log_format::CheckMeasurement(
          p, "pose", "gyrovel", static_cast<int>(data.inputs.size()),
          data.measurements.empty() ? 0 : data.measurements.back().pose,
          data.num_landmarks);
      StereoMeasurement m;
      m.pose = p.Int(1);
      m.landmark = p.Int(2);
      m.pixels = p.Doubles<4>(3);
      data.measurements.push_back(m);
    } else if (type == "landmark") {
      p.ExpectCount(4);
      log_format::CheckNextIndex(p, data.known_landmarks.size());
      if (p.Int(1) >= data.num_landmarks) {
        p.Fail("landmark " + p.token(1) + " out of range (landmarks " +
               std::to_string(data.num_landmarks) + ")");
      }
      data.known_landmarks.push_back(p.Vector(2));
    } else {
      p.ExpectCount(8);
      log_format::CheckNextIndex(p, data.true_poses.size());
      data.true_poses.push_back(log_format::ReadPose(p, 2));
    }
  }
  const int line_number = reader.line_number();
  if (!header.in_body()) throw InputError(name, line_number, "no data records");
  log_format::CheckSequenceLength(name, line_number, "true_pose",
                                  data.true_poses.size(), "poses", "gyrovel",
                                  data.num_poses());
  if (!data.known_landmarks.empty() &&
      static_cast<int>(data.known_landmarks.size()) != data.num_landmarks) {
    throw InputError(name, line_number,
                     "landmark records for " +
                         std::to_string(data.known_landmarks.size()) +
                         " landmarks, but 'landmarks' says " +
                         std::to_string(data.num_landmarks));
  }
  return data;
}

Dataset ReadGyroVelocityLog(const std::string& path) {
  return log_format::ReadLogFile(
      path, [](std::istream& in, const std::string& name) {
        return ReadGyroVelocityLog(in, name);
      });
}

void WriteGyroVelocityLog(const Dataset& data, std::ostream& out) {
  using log_format::WriteDoubles;
  log_format::WriteLogHeader(out, {2, LogModel::kGyroVelocity});
  const StereoCamera& c = data.camera;
  out << "camera";
  WriteDoubles(out, {c.fu, c.fv, c.cu, c.cv, c.baseline});
  out << "\ncamera_in_vehicle";
  log_format::WritePose(out, c.camera_in_vehicle);
  out << "\nnoise";
  for (int i = 0; i < 6; ++i) WriteDoubles(out, {data.input_variances(i)});
  for (int i = 0; i < 4; ++i) WriteDoubles(out, {data.pixel_variances(i)});
  out << "\nprior";
  log_format::WritePose(out, data.prior.mean);
  for (int i = 0; i < 6; ++i) WriteDoubles(out, {data.prior.sigma(i)});
  out << "\n";
  log_format::WriteSharedHeader(out, data.num_landmarks, data.start_time);
  for (size_t j = 0; j < data.known_landmarks.size(); ++j) {
    out << "landmark " << j;
    log_format::WriteVector(out, data.known_landmarks[j]);
    out << "\n";
  }
  size_t next_measurement = 0;
  log_format::WriteStateSequence(
      data.num_poses(), data.start_time,
      [&](int k) {
        if (!data.has_truth()) return;
        out << "true_pose " << k;
        log_format::WritePose(out, data.true_poses[k]);
        out << "\n";
      },
      [&](int k) {
        for (; next_measurement < data.measurements.size() &&
               data.measurements[next_measurement].pose == k;
             ++next_measurement) {
          const StereoMeasurement& m = data.measurements[next_measurement];
          out << "stereo " << m.pose << " " << m.landmark;
          WriteDoubles(out,
                       {m.pixels(0), m.pixels(1), m.pixels(2), m.pixels(3)});
          out << "\n";
        }
      },
      [&](int k, double t) {
        const Input& u = data.inputs[k];
        log_format::WriteTimedInput(out, "gyrovel", t, u.dt, u.gyro,
                                    u.velocity);
        return u.dt;
      });
}

void WriteGyroVelocityLog(const Dataset& data, const std::string& path) {
  log_format::WriteLogFile(
      path, [&](std::ostream& out) { WriteGyroVelocityLog(data, out); });
}

}  // namespace lieslam::gyro_velocity
