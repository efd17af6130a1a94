// The readers of recorded data (lieslam/imu/asl_folder.h, lieslam/imu/
// fix_file.h) and the recording as a problem (lieslam/imu/recording.h):
// every refused input gives its FILE:LINE message; fix files read back bit for
// bit; a fix between two samples splits that sample with the held input; the
// start recovers the attitude, heading and gyro bias of a synthetic recording
// drawn from a known motion; the evaluation interpolates the truth.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"
#include "lieslam/imu/recording.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/rotation_math.h"
#include "testing/command_line.h"
#include "testing/data_folder.h"
#include "testing/recorded_readers.h"

namespace lieslam::imu {
namespace {

std::string MessageOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char kYaml[] =
    "# comment\n"
    "sensor_type: imu\n"
    "T_BS:\n"
    "  cols: 4\n"
    "  rows: 4\n"
    "  data: [1.0, 0.0, 0.0, 0.0,\n"
    "         0.0, 1.0, 0.0, 0.0,\n"
    "         0.0, 0.0, 1.0, 0.0,\n"
    "         0.0, 0.0, 0.0, 1.0]\n"
    "rate_hz: 200\n"
    "gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]\n"
    "gyroscope_random_walk: 1.9393e-05\n"
    "accelerometer_noise_density: 2.0000e-3\n"
    "accelerometer_random_walk: 3.0000e-3\n";

TEST(SensorYaml, ReadsKalibrsNoiseModel) {
  std::istringstream in(kYaml);
  const SensorYaml s = ReadSensorYaml(in, "s.yaml");
  EXPECT_EQ(s.noise.gyro_density, 1.6968e-04);
  EXPECT_EQ(s.noise.gyro_random_walk, 1.9393e-05);
  EXPECT_EQ(s.noise.accel_density, 2.0e-3);
  EXPECT_EQ(s.noise.accel_random_walk, 3.0e-3);
  EXPECT_EQ(s.rate_hz, 200.0);
  EXPECT_LT((s.body_from_sensor.vector(0)).norm(), 1e-15);
}

TEST(SensorYaml, RefusesMissingOrNonPositiveNoise) {
  std::string text = kYaml;
  const auto without = [](std::string t, const std::string& line) {
    const size_t at = t.find(line);
    return t.erase(at, t.find('\n', at) - at + 1);
  };
  std::istringstream missing(without(text, "gyroscope_random_walk"));
  EXPECT_EQ(MessageOf([&] { ReadSensorYaml(missing, "s.yaml"); }),
            "s.yaml: missing key 'gyroscope_random_walk'");
  std::string negative = text;
  negative.replace(negative.find("3.0000e-3"), 9, "-3e-3");
  std::istringstream in(negative);
  EXPECT_EQ(MessageOf([&] { ReadSensorYaml(in, "s.yaml"); }),
            "s.yaml:14: accelerometer_random_walk must be positive, got -3e-3");
  std::istringstream bad_number("gyroscope_noise_density: x\n");
  EXPECT_EQ(MessageOf([&] { ReadSensorYaml(bad_number, "s.yaml"); }),
            "s.yaml:1: gyroscope_noise_density: 'x' is not a finite number");
}

const char kImuHeader[] =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad "
    "s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

std::string ImuRows(int count, std::int64_t first, std::int64_t period) {
  std::string rows = kImuHeader;
  for (int k = 0; k < count; ++k) {
    rows += std::to_string(first + k * period) + ",0.01,0.02,0.03,0.1,0.2,9.8\n";
  }
  return rows;
}

TEST(ImuCsv, RefusesBadRows) {
  const auto message = [](const std::string& text) {
    std::istringstream in(text);
    return MessageOf([&] { ReadImuCsv(in, "imu.csv"); });
  };
  // Rows at 1000 + k 5e6 ns.
  std::string repeated = ImuRows(3, 1000, 5000000);
  repeated += "10001000,0,0,0,0,0,9.8\n";
  EXPECT_EQ(message(repeated), "imu.csv:5: timestamp 10001000 repeats the previous one");
  std::string back = ImuRows(3, 1000, 5000000);
  back += "5,0,0,0,0,0,9.8\n";
  EXPECT_EQ(message(back), "imu.csv:5: timestamp 5 is before the previous one");
  std::string nan = ImuRows(2, 1000, 5000000) + "10001000,nan,0,0,0,0,9.8\n";
  EXPECT_EQ(message(nan), "imu.csv:4: column 'w_RS_S_x': 'nan' is not finite");
  std::string short_row = ImuRows(2, 1000, 5000000) + "10001000,0,0,0,0,9.8\n";
  EXPECT_EQ(message(short_row), "imu.csv:4: expected 7 fields, got 6");
  std::string gap = ImuRows(10, 1000, 5000000) + "95001000,0,0,0,0,0,9.8\n";
  EXPECT_NE(message(gap).find("imu.csv:12: IMU gap of 0.05"), std::string::npos)
      << message(gap);
  EXPECT_EQ(message(""), "imu.csv: no header line (the file is empty)");
}

TEST(FixFile, ReadsBackBitForBit) {
  FixFile file;
  file.kind = FixKind::kPosition;
  file.lever_arm = true;
  StampedFix fix;
  fix.stamp = 1403638128940097024;
  fix.position.position = {4.6693293647675791, -1.7502279991350833, 1.0 / 3.0};
  fix.position.covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
  fix.position.lever_arm = {0.1, -0.2, 0.3};
  file.fixes.push_back(fix);
  const std::string dir = testing::MakeTestDirectory();
  WriteFixFile(file, dir + "/fixes.csv");
  const FixFile back = ReadFixFile(dir + "/fixes.csv");
  ASSERT_EQ(back.fixes.size(), 1u);
  EXPECT_EQ(back.fixes[0].stamp, fix.stamp);
  EXPECT_EQ(back.fixes[0].position.position, fix.position.position);
  EXPECT_EQ(back.fixes[0].position.lever_arm, fix.position.lever_arm);
  EXPECT_DOUBLE_EQ(back.fixes[0].position.covariance(1, 1), 0.02 * 0.02);
}

TEST(FixFile, RefusesBadRows) {
  const auto message = [](const std::string& text) {
    std::istringstream in(text);
    return MessageOf([&] { ReadFixFile(in, "f.csv"); });
  };
  EXPECT_EQ(message("t_ns,x,y,z,sigma\n10,0,0,0,0.02\n10,0,0,0,0.02\n"),
            "f.csv:3: time stamp 10 repeats the previous row's");
  EXPECT_EQ(message("t_ns,x,y,z,sigma\n10,0,0,0,0\n"),
            "f.csv:2: column 'sigma' must be positive, got 0");
  EXPECT_EQ(message("t_ns,x,z,sigma\n10,0,0,0\n"), "f.csv:1: missing column 'y'");
  EXPECT_EQ(message("t_ns,x,y,z\n10,0,0,0\n"), "f.csv:1: missing column 'cov_xx'");
  EXPECT_EQ(message("t_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position\n"
                    "10,0,0,0,0.9,0,0,0,0.01,0.02\n"),
            "f.csv:2: quaternion has norm 0.900000, not 1 (to 1e-6)");
  EXPECT_EQ(message("t0_ns,t1_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position\n"
                    "20,10,0,0,0,1,0,0,0,0.01,0.02\n"),
            "f.csv:2: t0_ns must be before t1_ns");
}

// A recording of a known motion: yaw rate and accelerations chosen so that
// the heading is observable, the first second at rest.
Recording SyntheticRecording(double yaw0, const Eigen::Vector3d& gyro_bias) {
  Recording r;
  r.folder = "synthetic";
  r.sensor.noise = {1e-4, 1e-3, 1e-5, 1e-4};
  r.median_period = 0.005;
  r.truth.kind = GroundTruthKind::kState;
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  Eigen::Quaterniond q(Eigen::AngleAxisd(yaw0, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), p(1.0, 2.0, 0.5);
  const double dt = 0.005;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * dt;
    const bool moving = t > 1.0;
    const Eigen::Vector3d w = moving ? Eigen::Vector3d(0.0, 0.0, 0.3 * std::sin(0.5 * t))
                                     : Eigen::Vector3d::Zero();
    const Eigen::Vector3d a_world =
        moving ? Eigen::Vector3d(std::sin(1.3 * t), std::cos(0.7 * t), 0.0)
               : Eigen::Vector3d::Zero();
    GroundTruthSample s;
    s.stamp = 1000000000LL + static_cast<std::int64_t>(k) * 5000000LL;
    s.attitude = q;
    s.position = p;
    s.velocity = v;
    s.gyro_bias = gyro_bias;
    r.truth.samples.push_back(s);
    RecordedSample u;
    u.stamp = s.stamp;
    u.gyro = w + gyro_bias;
    u.accel = q.conjugate() * (a_world - g);
    r.samples.push_back(u);
    p += v * dt + 0.5 * a_world * dt * dt;
    v += a_world * dt;
    q = (q * rotation::ExpQuaternion<double>(w * dt)).normalized();
  }
  return r;
}

TEST(Recording, FixBetweenSamplesSplitsThatSample) {
  const Recording r = SyntheticRecording(0.0, Eigen::Vector3d::Zero());
  FixFile fixes;
  fixes.name = "f.csv";
  for (std::int64_t stamp : {r.samples[10].stamp, r.samples[20].stamp + 2500000,
                             r.samples[40].stamp}) {
    StampedFix f;
    f.stamp = stamp;
    fixes.fixes.push_back(f);
  }
  const Dataset data = DatasetFromRecording(r, {fixes});
  // Samples 10..40 (31 stamps) and the split one.
  ASSERT_EQ(data.num_states(), 32);
  EXPECT_EQ(data.stamps.front(), r.samples[10].stamp);
  EXPECT_EQ(data.stamps[11], r.samples[20].stamp + 2500000);
  EXPECT_EQ(data.position_fixes[1].state, 11);
  EXPECT_DOUBLE_EQ(data.inputs[10].dt, 0.0025);
  EXPECT_DOUBLE_EQ(data.inputs[11].dt, 0.0025);
  EXPECT_EQ(data.inputs[11].gyro, r.samples[20].gyro);
  EXPECT_EQ(data.inputs[10].gyro, r.samples[20].gyro);
}

TEST(ImuNoiseScale, TakesOneFactorOrFourAndRefusesTheRest) {
  const ImuNoiseScale all = ParseImuNoiseScale("10");
  EXPECT_EQ(all.gyro, 10.0);
  EXPECT_EQ(all.accel, 10.0);
  EXPECT_EQ(all.gyro_walk, 10.0);
  EXPECT_EQ(all.accel_walk, 10.0);
  const ImuNoiseScale each = ParseImuNoiseScale("18.66,1.871,1,0.5");
  EXPECT_EQ(each.gyro, 18.66);
  EXPECT_EQ(each.accel, 1.871);
  EXPECT_EQ(each.gyro_walk, 1.0);
  EXPECT_EQ(each.accel_walk, 0.5);
  for (const char* bad : {"", "0", "-1", "nan", "inf", "1,2", "1,2,3",
                          "1,2,3,4,5", "1,,3,4", "2x", "1,2,3,0"}) {
    std::string message = "(no error)";
    try {
      ParseImuNoiseScale(bad);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    EXPECT_EQ(message,
              std::string("--imu_noise_scale must be S or G,A,GW,AW (positive "
                          "factors on the gyro and accelerometer noise "
                          "densities and their random walks), got '") +
                  bad + "'")
        << bad;
  }
}

// Each factor scales its own density of the sensor's model.
TEST(Recording, ScalesEachNoiseDensityByItsOwnFactor) {
  const Recording r = SyntheticRecording(0.0, Eigen::Vector3d::Zero());
  FixFile fixes;
  fixes.name = "f.csv";
  StampedFix f;
  f.stamp = r.samples[10].stamp;
  fixes.fixes.push_back(f);
  f.stamp = r.samples[40].stamp;
  fixes.fixes.push_back(f);
  RecordingOptions options;
  options.noise_scale = ParseImuNoiseScale("2,3,5,7");
  const Dataset data = DatasetFromRecording(r, {fixes}, options);
  const ImuNoiseDensity& sensor = r.sensor.noise;
  EXPECT_DOUBLE_EQ(data.noise_density->gyro_density, 2 * sensor.gyro_density);
  EXPECT_DOUBLE_EQ(data.noise_density->accel_density, 3 * sensor.accel_density);
  EXPECT_DOUBLE_EQ(data.noise_density->gyro_random_walk,
                   5 * sensor.gyro_random_walk);
  EXPECT_DOUBLE_EQ(data.noise_density->accel_random_walk,
                   7 * sensor.accel_random_walk);
}

TEST(Recording, RefusesAFixOutsideTheImuSpan) {
  const Recording r = SyntheticRecording(0.0, Eigen::Vector3d::Zero());
  FixFile fixes;
  fixes.name = "f.csv";
  StampedFix f;
  f.stamp = r.samples.back().stamp + 1;
  f.line = 7;
  fixes.fixes.push_back(f);
  EXPECT_NE(MessageOf([&] { DatasetFromRecording(r, {fixes}); })
                .find("f.csv:7: fix at "),
            std::string::npos);
}

TEST(Recording, StartRecoversAttitudeHeadingAndGyroBias) {
  const Eigen::Vector3d bias(0.002, -0.02, 0.07);
  for (double yaw : {0.3, 2.5, -2.0}) {
    const Recording r = SyntheticRecording(yaw, bias);
    DrawFixOptions draw;
    draw.rate_hz = 10.0;
    draw.sigma = 0.02;
    const FixFile fixes = DrawFixes(r.truth, draw);
    const Dataset data = DatasetFromRecording(r, {fixes});
    const RecordedStart start = StartFromData(data);
    // The rest ends where the fixes' one-second velocity leaves its noise,
    // up to half a second before the motion does.
    EXPECT_GT(start.rest_seconds, 0.4);
    EXPECT_LE(start.rest_seconds, 1.0);
    EXPECT_EQ(start.heading_source, "motion");
    // The heading from 2 cm fixes over one-second steps: a degree or so.
    const Eigen::Quaterniond truth = r.truth.samples.front().attitude;
    const double angle =
        Eigen::AngleAxisd(truth.conjugate() * start.state.quaternion()).angle();
    EXPECT_LT(angle, 2.0 * M_PI / 180.0) << "yaw " << yaw;
    // The recording's sample is true + bias; lieslam's bias is added to it.
    EXPECT_LT((start.state.bias(epb::kGyro) + bias).norm(), 1e-9);
  }
}

TEST(Recording, SmootherReachesTheTruthOfACleanRecording) {
  const Recording r = SyntheticRecording(1.0, Eigen::Vector3d(0.0, 0.01, 0.02));
  DrawFixOptions draw;
  draw.sigma = 0.01;
  Dataset data = DatasetFromRecording(r, {DrawFixes(r.truth, draw)});
  const RecordedSolution solution = SolveRecording(data, r, {});
  const RecordedEvaluation& e = solution.smoother_evaluation;
  EXPECT_EQ(e.evaluated, static_cast<int>(solution.smoother.keyframes.size()));
  // Noise-free IMU, 1 cm fixes: the smoother averages them.
  EXPECT_LT(e.position_rmse, 0.01);
  EXPECT_LT(e.attitude_rmse_deg, 0.5);
  EXPECT_GT(solution.dead_reckoning_evaluation.position_rmse, e.position_rmse);
  EXPECT_GT(e.within_3_sigma[2], 0.9);
}

// Rows jitter by a few hundred ns about their nominal 5 ms grid: a fix every
// 0.05 s, not a row now and then one 5 ms later.
TEST(FixFile, DrawsAtTheRateDespiteJitteredRows) {
  Recording r = SyntheticRecording(0.0, Eigen::Vector3d::Zero());
  for (size_t k = 0; k < r.truth.samples.size(); ++k) {
    r.truth.samples[k].stamp += (k % 3 == 0 ? -256 : k % 3 == 1 ? 128 : 0);
  }
  DrawFixOptions draw;
  draw.rate_hz = 20.0;
  const FixFile fixes = DrawFixes(r.truth, draw);
  ASSERT_EQ(fixes.fixes.size(), 401u);
  for (size_t i = 1; i < fixes.fixes.size(); ++i) {
    EXPECT_NEAR(1e-9 * (fixes.fixes[i].stamp - fixes.fixes[i - 1].stamp), 0.05, 1e-6);
  }
}

// The shared fixes are every 20th ground-truth row from the first: drawing at
// 10 Hz picks the same rows.
TEST(FixFile, DrawsTheSharedFixesRows) {
  LIESLAM_SKIP_WITHOUT_DATA("euroc/V1_02_medium/fixes/position_10hz_sigma0.02.csv");
  const Recording r = ReadAslFolder(testing::DataFile("euroc/V1_02_medium"));
  const FixFile shared =
      ReadFixFile(testing::DataFile("euroc/V1_02_medium/fixes/position_10hz_sigma0.02.csv"));
  const FixFile drawn = DrawFixes(r.truth, {});
  ASSERT_EQ(drawn.fixes.size(), shared.fixes.size());
  for (size_t i = 0; i < drawn.fixes.size(); ++i) {
    ASSERT_EQ(drawn.fixes[i].stamp, shared.fixes[i].stamp) << i;
  }
}

std::vector<std::string> FilesIn(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".expected") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The fuzzer's seeds read; each hostile input of the corpus gives the
// message of its .expected file.
TEST(RecordedReaders, SeedsReadAndTheCorpusGivesItsMessages) {
  for (const std::string& file : FilesIn("data/recorded")) {
    SCOPED_TRACE(file);
    EXPECT_NO_THROW(testing::ReadSelectedRecording(testing::ReadText(file)));
  }
  const std::vector<std::string> corpus = FilesIn("tests/corpus/recorded");
  ASSERT_FALSE(corpus.empty());
  for (const std::string& file : corpus) {
    SCOPED_TRACE(file);
    EXPECT_EQ(MessageOf([&] { testing::ReadSelectedRecording(testing::ReadText(file)); }),
              testing::ReadText(file + ".expected"));
  }
}

// A pose ground truth (TUM-VI's mocap0) and a position one (EuRoC's
// leica0): the fields they give are evaluated, the others are NaN.
TEST(Recording, EvaluatesWhatAPoseOrPositionTruthGives) {
  const Recording full = SyntheticRecording(0.5, Eigen::Vector3d(0.0, 0.01, 0.02));
  const FixFile fixes = DrawFixes(full.truth, {});
  for (GroundTruthKind kind : {GroundTruthKind::kPose, GroundTruthKind::kPosition}) {
    Recording r = full;
    r.truth.kind = kind;
    Dataset data = DatasetFromRecording(r, {fixes});
    const RecordedEvaluation e = SolveRecording(data, r, {}).smoother_evaluation;
    EXPECT_GT(e.evaluated, 0);
    EXPECT_LT(e.position_rmse, 0.02);
    EXPECT_TRUE(std::isnan(e.velocity_rmse));
    EXPECT_TRUE(std::isnan(e.nees_pose));
    EXPECT_EQ(std::isnan(e.attitude_rmse_deg), kind == GroundTruthKind::kPosition)
        << GroundTruthKindName(kind);
  }
}

TEST(Recording, ReadsTheSharedEurocSequence) {
  LIESLAM_SKIP_WITHOUT_DATA("euroc/V2_01_easy/mav0/imu0/data.csv");
  const Recording r = ReadAslFolder(testing::DataFile("euroc/V2_01_easy"));
  EXPECT_EQ(r.samples.size(), 22800u);
  EXPECT_EQ(r.truth.kind, GroundTruthKind::kState);
  EXPECT_NEAR(r.median_period, 0.005, 1e-6);
  EXPECT_EQ(r.sensor.noise.accel_random_walk, 3.0e-3);
}

}  // namespace
}  // namespace lieslam::imu
