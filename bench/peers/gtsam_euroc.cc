// GTSAM peer for lieslam's EuRoC keyframe benchmark.
//
// One Levenberg-Marquardt batch over 10 Hz keyframes at the fix times of a
// synthetic position-fix file (fixes drawn from the ground truth, see
// shared/data/README.md, "euroc/*/fixes/"), with a CombinedImuFactor between
// consecutive keyframes and a GPSFactor at every keyframe that has a fix. The
// start uses no ground truth: roll, pitch and gyro bias from the static first
// 0.5 s of IMU data, gyro-propagated attitudes, positions and velocities from
// the fixes, yaw by a grid search on the initial cost. The ground truth is
// read only to score the solution at the keyframes.
//
// Built on its own against an installed GTSAM (bench/peers/CMakeLists.txt),
// never as part of lieslam's build, so that lieslam does not depend on GTSAM.
//
// Usage:
//   gtsam_euroc SEQ_DIR FIXES_CSV [--gap=START,END] [--gap_keyframes=fill|none]
//               [--yaw_step_deg=10] [--bias_prior=SIGMA_ACC,SIGMA_GYRO]
//               [--no_marginals] [--label=NAME] [--verbose]
//               [--noise_scales=G,A,GW,AW] [--bias_int=COV]
//               [--integration_cov=COV] [--gravity=G] [--static_seconds=S]
//               [--states_csv=OUT] [--init_csv=IN]
// SEQ_DIR holds mav0/imu0/{data.csv,sensor.yaml} and
// mav0/state_groundtruth_estimate0/data.csv. Prints one line of key=value
// fields: errors at the keyframes against the ground truth interpolated to
// their times (attitude RMSE and max, the tilt part of it, position RMSE and
// max, velocity RMSE, final bias error norms), the 3-sigma shares (the share
// of per-axis errors inside three marginal standard deviations: attitude
// about the body axes, position and velocity along the world axes), LM
// iterations and times. --gap=START,END (seconds after the first
// ground-truth time) reports the largest position error inside a fix
// outage; by default 10 Hz keyframes without fixes fill an outage
// (--gap_keyframes=fill), with --gap_keyframes=none one IMU factor spans it
// and the positions inside are predicted from the keyframe before it.
//
// For comparing noise models: --noise_scales multiplies sensor.yaml's gyro
// and accelerometer white-noise densities and random walks; --bias_int is
// GTSAM's biasAccOmegaInt (default 1e-5), which CombinedImuFactor adds as
// white noise of that spectral density to the rotation and velocity
// increments, so that the default runs gyro white noise about 18.7 times and
// accelerometer white noise about 1.9 times the datasheet's on EuRoC;
// --states_csv writes the keyframe estimates (t_ns, position, quaternion
// w x y z, velocity, gyro and accelerometer bias) and --init_csv starts the
// solve from such a file.

#include <gtsam/inference/Symbol.h>
#include <gtsam/navigation/CombinedImuFactor.h>
#include <gtsam/navigation/GPSFactor.h>
#include <gtsam/navigation/ImuBias.h>
#include <gtsam/navigation/NavState.h>
#include <gtsam/nonlinear/LevenbergMarquardtOptimizer.h>
#include <gtsam/nonlinear/Marginals.h>
#include <gtsam/nonlinear/NonlinearFactorGraph.h>
#include <gtsam/nonlinear/PriorFactor.h>
#include <gtsam/nonlinear/Values.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using gtsam::symbol_shorthand::B;  // bias (accelerometer, gyroscope)
using gtsam::symbol_shorthand::V;  // velocity in the world frame
using gtsam::symbol_shorthand::X;  // pose, body (IMU) to world

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
// EuRoC's world frame is gravity aligned with z up; 9.81 is also the default
// magnitude of GTSAM's MakeSharedU, so both agree on (0, 0, -9.81).
constexpr double kGravity = 9.81;
// The vehicle sits still for at least this long after the IMU starts.
constexpr double kStaticSeconds = 0.5;
// Covariances of the brief: continuous-time integration noise and the
// uncertainty of the bias used to preintegrate (GTSAM's biasAccOmegaInt).
constexpr double kIntegrationCovariance = 1e-8;
constexpr double kBiasIntegrationCovariance = 1e-5;

struct ImuSample {
  int64_t t_ns;
  gtsam::Vector3 gyro;   // rad/s, body frame
  gtsam::Vector3 accel;  // m/s^2, specific force, body frame
};

struct TruthRow {
  int64_t t_ns;
  gtsam::Vector3 p;
  gtsam::Rot3 R;  // body to world
  gtsam::Vector3 v;
  gtsam::Vector3 bg, ba;
};

struct Fix {
  int64_t t_ns;
  gtsam::Point3 p;
  double sigma;
};

struct Densities {
  double gyro_noise = 0, gyro_walk = 0, accel_noise = 0, accel_walk = 0;
};

// Splits a CSV line into numbers; the first field is kept as an integer so
// that nanosecond timestamps survive exactly.
bool ParseRow(const std::string& line, int64_t* t, std::vector<double>* rest) {
  if (line.empty() || line[0] == '#' ||
      !(std::isdigit(line[0]) || line[0] == '-')) {
    return false;
  }
  const char* s = line.c_str();
  char* end = nullptr;
  *t = std::strtoll(s, &end, 10);
  if (end == s) return false;
  rest->clear();
  s = end;
  while (*s) {
    while (*s == ',' || *s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (!*s) break;
    const double value = std::strtod(s, &end);
    if (end == s) throw std::runtime_error("bad number in: " + line);
    rest->push_back(value);
    s = end;
  }
  return true;
}

template <typename F>
void ReadCsv(const std::string& path, size_t min_columns, F&& row) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  int64_t t;
  std::vector<double> rest;
  while (std::getline(in, line)) {
    if (!ParseRow(line, &t, &rest)) continue;
    if (rest.size() < min_columns) {
      throw std::runtime_error("short row in " + path + ": " + line);
    }
    row(t, rest);
  }
}

std::vector<ImuSample> ReadImu(const std::string& path) {
  std::vector<ImuSample> out;
  ReadCsv(path, 6, [&](int64_t t, const std::vector<double>& r) {
    out.push_back({t, {r[0], r[1], r[2]}, {r[3], r[4], r[5]}});
  });
  if (out.size() < 2) throw std::runtime_error("too few IMU rows in " + path);
  return out;
}

std::vector<TruthRow> ReadTruth(const std::string& path) {
  std::vector<TruthRow> out;
  ReadCsv(path, 16, [&](int64_t t, const std::vector<double>& r) {
    out.push_back({t,
                   {r[0], r[1], r[2]},
                   gtsam::Rot3::Quaternion(r[3], r[4], r[5], r[6]),
                   {r[7], r[8], r[9]},
                   {r[10], r[11], r[12]},
                   {r[13], r[14], r[15]}});
  });
  if (out.size() < 2) throw std::runtime_error("too few truth rows in " + path);
  return out;
}

std::vector<Fix> ReadFixes(const std::string& path) {
  std::vector<Fix> out;
  ReadCsv(path, 4, [&](int64_t t, const std::vector<double>& r) {
    out.push_back({t, {r[0], r[1], r[2]}, r[3]});
  });
  if (out.size() < 3) throw std::runtime_error("too few fixes in " + path);
  return out;
}

// The four Kalibr densities of the dataset's sensor.yaml ("key: value").
Densities ReadDensities(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Densities d;
  std::string line;
  auto value_of = [&](const char* key, double* value) {
    const size_t at = line.find(key);
    if (at != 0) return;
    const size_t colon = line.find(':', at);
    if (colon != std::string::npos) *value = std::stod(line.substr(colon + 1));
  };
  while (std::getline(in, line)) {
    value_of("gyroscope_noise_density", &d.gyro_noise);
    value_of("gyroscope_random_walk", &d.gyro_walk);
    value_of("accelerometer_noise_density", &d.accel_noise);
    value_of("accelerometer_random_walk", &d.accel_walk);
  }
  if (!(d.gyro_noise > 0 && d.gyro_walk > 0 && d.accel_noise > 0 &&
        d.accel_walk > 0)) {
    throw std::runtime_error("missing noise densities in " + path);
  }
  return d;
}

// Ground truth at time t, linear in position, velocity and biases and
// geodesic in attitude between the two rows around t.
TruthRow TruthAt(const std::vector<TruthRow>& truth, int64_t t) {
  auto it = std::lower_bound(
      truth.begin(), truth.end(), t,
      [](const TruthRow& row, int64_t time) { return row.t_ns < time; });
  if (it == truth.end() || (it == truth.begin() && it->t_ns != t)) {
    throw std::runtime_error("keyframe time outside the ground truth");
  }
  if (it->t_ns == t) return *it;
  const TruthRow& b = *it;
  const TruthRow& a = *(it - 1);
  const double s =
      static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  TruthRow out;
  out.t_ns = t;
  out.p = a.p + s * (b.p - a.p);
  out.v = a.v + s * (b.v - a.v);
  out.bg = a.bg + s * (b.bg - a.bg);
  out.ba = a.ba + s * (b.ba - a.ba);
  out.R = a.R.slerp(s, b.R);
  return out;
}

// Calls f(sample, dt) for each piece of the IMU record inside [t0, t1], each
// sample held until the next one (zero-order hold), cut at t0 and t1.
template <typename F>
void ForEachImuPiece(const std::vector<ImuSample>& imu, int64_t t0, int64_t t1,
                     F&& f) {
  auto it = std::upper_bound(
      imu.begin(), imu.end(), t0,
      [](int64_t time, const ImuSample& s) { return time < s.t_ns; });
  if (it == imu.begin()) throw std::runtime_error("keyframe before the IMU");
  for (auto s = it - 1; s + 1 != imu.end() && s->t_ns < t1; ++s) {
    const int64_t a = std::max(s->t_ns, t0);
    const int64_t b = std::min((s + 1)->t_ns, t1);
    if (b > a) f(*s, 1e-9 * static_cast<double>(b - a));
  }
  if (imu.back().t_ns < t1) throw std::runtime_error("keyframe after the IMU");
}

struct Options {
  std::string seq_dir, fixes_path, label;
  std::optional<std::pair<double, double>> gap;  // s after the first truth
  bool fill_gaps = true;
  double yaw_step_deg = 10.0;
  std::optional<std::pair<double, double>> bias_prior;  // acc, gyro sigmas
  bool marginals = true;
  bool verbose = false;
  std::string states_csv;   // write keyframe estimates here
  std::string init_csv;     // start from these states (t_ns,p,q wxyz,v,bg,ba)
  double bias_int = kBiasIntegrationCovariance;
  double integration_cov = kIntegrationCovariance;
  double gravity = kGravity;
  double static_seconds = kStaticSeconds;
  double scale[4] = {1, 1, 1, 1};  // gyro, accel, gyro walk, accel walk
};

std::pair<double, double> ParsePair(const std::string& text) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) {
    throw std::invalid_argument("expected A,B: " + text);
  }
  return {std::stod(text.substr(0, comma)), std::stod(text.substr(comma + 1))};
}

Options ParseOptions(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* key) -> std::optional<std::string> {
      const std::string prefix = std::string(key) + "=";
      if (arg.rfind(prefix, 0) == 0) return arg.substr(prefix.size());
      return std::nullopt;
    };
    if (auto v = value("--gap")) {
      o.gap = ParsePair(*v);
    } else if (auto v = value("--gap_keyframes")) {
      if (*v != "fill" && *v != "none") {
        throw std::invalid_argument("--gap_keyframes is fill or none");
      }
      o.fill_gaps = *v == "fill";
    } else if (auto v = value("--yaw_step_deg")) {
      o.yaw_step_deg = std::stod(*v);
    } else if (auto v = value("--bias_prior")) {
      o.bias_prior = ParsePair(*v);
    } else if (auto v = value("--states_csv")) {
      o.states_csv = *v;
    } else if (auto v = value("--init_csv")) {
      o.init_csv = *v;
    } else if (auto v = value("--bias_int")) {
      o.bias_int = std::stod(*v);
    } else if (auto v = value("--integration_cov")) {
      o.integration_cov = std::stod(*v);
    } else if (auto v = value("--gravity")) {
      o.gravity = std::stod(*v);
    } else if (auto v = value("--noise_scales")) {
      if (std::sscanf(v->c_str(), "%lf,%lf,%lf,%lf", &o.scale[0], &o.scale[1],
                      &o.scale[2], &o.scale[3]) != 4) {
        throw std::invalid_argument("--noise_scales=G,A,GW,AW");
      }
    } else if (auto v = value("--static_seconds")) {
      o.static_seconds = std::stod(*v);
    } else if (auto v = value("--label")) {
      o.label = *v;
    } else if (arg == "--no_marginals") {
      o.marginals = false;
    } else if (arg == "--verbose") {
      o.verbose = true;
    } else if (arg.rfind("--", 0) == 0) {
      throw std::invalid_argument("unknown flag " + arg);
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    throw std::invalid_argument(
        "usage: gtsam_euroc SEQ_DIR FIXES_CSV [--gap=START,END] "
        "[--gap_keyframes=fill|none] [--yaw_step_deg=10] "
        "[--bias_prior=SIGMA_ACC,SIGMA_GYRO] [--no_marginals] [--label=NAME] "
        "[--verbose]");
  }
  o.seq_dir = positional[0];
  o.fixes_path = positional[1];
  if (o.label.empty()) {
    std::string dir = o.seq_dir;
    while (!dir.empty() && dir.back() == '/') dir.pop_back();
    o.label = dir.substr(dir.find_last_of('/') + 1);
  }
  return o;
}

struct Keyframe {
  int64_t t_ns;
  std::optional<Fix> fix;
};

// Keyframes at the fix times. Where fixes are missing for longer than one
// and a half of their median spacing (an outage), keyframes at that spacing
// fill the hole unless fill is false, so the solution is still sampled at
// 10 Hz inside it.
std::vector<Keyframe> MakeKeyframes(const std::vector<Fix>& fixes, bool fill,
                                    int64_t* spacing_ns) {
  std::vector<int64_t> steps;
  for (size_t i = 1; i < fixes.size(); ++i) {
    steps.push_back(fixes[i].t_ns - fixes[i - 1].t_ns);
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2,
                   steps.end());
  const int64_t step = steps[steps.size() / 2];
  *spacing_ns = step;
  std::vector<Keyframe> out;
  for (size_t i = 0; i < fixes.size(); ++i) {
    if (i > 0 && fill) {
      const int64_t gap = fixes[i].t_ns - fixes[i - 1].t_ns;
      if (2 * gap > 3 * step) {
        const int64_t n = (gap + step / 2) / step;  // intervals in the hole
        for (int64_t j = 1; j < n; ++j) {
          out.push_back({fixes[i - 1].t_ns + j * gap / n, std::nullopt});
        }
      }
    }
    out.push_back({fixes[i].t_ns, fixes[i]});
  }
  return out;
}

// Position at each keyframe from the fixes: the fix itself, or inside an
// outage the straight line between the fixes on either side.
std::vector<gtsam::Point3> FixPositions(const std::vector<Keyframe>& kf) {
  std::vector<gtsam::Point3> p(kf.size());
  size_t last = 0;  // index of the last keyframe with a fix
  for (size_t k = 0; k < kf.size(); ++k) {
    if (!kf[k].fix) continue;
    p[k] = kf[k].fix->p;
    for (size_t j = last + 1; j < k; ++j) {
      const double s = static_cast<double>(kf[j].t_ns - kf[last].t_ns) /
                       static_cast<double>(kf[k].t_ns - kf[last].t_ns);
      p[j] = p[last] + s * (p[k] - p[last]);
    }
    last = k;
  }
  return p;
}

// Velocities by differences of those positions: central inside, one-sided
// at the two ends.
std::vector<gtsam::Vector3> FixVelocities(const std::vector<Keyframe>& kf,
                                          const std::vector<gtsam::Point3>& p) {
  const size_t n = kf.size();
  std::vector<gtsam::Vector3> v(n);
  auto diff = [&](size_t a, size_t b) -> gtsam::Vector3 {
    return (p[b] - p[a]) /
           (1e-9 * static_cast<double>(kf[b].t_ns - kf[a].t_ns));
  };
  for (size_t k = 0; k < n; ++k) {
    v[k] = diff(k == 0 ? 0 : k - 1, k + 1 == n ? n - 1 : k + 1);
  }
  return v;
}

double Rms(const std::vector<double>& x) {
  double s = 0;
  for (double e : x) s += e * e;
  return x.empty() ? 0.0 : std::sqrt(s / static_cast<double>(x.size()));
}

double Max(const std::vector<double>& x) {
  return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end());
}

int Run(const Options& o) {
  const Clock::time_point program_start = Clock::now();
  const std::string mav = o.seq_dir + "/mav0/";
  const std::vector<ImuSample> imu = ReadImu(mav + "imu0/data.csv");
  Densities noise = ReadDensities(mav + "imu0/sensor.yaml");
  noise.gyro_noise *= o.scale[0];
  noise.accel_noise *= o.scale[1];
  noise.gyro_walk *= o.scale[2];
  noise.accel_walk *= o.scale[3];
  const std::vector<TruthRow> truth =
      ReadTruth(mav + "state_groundtruth_estimate0/data.csv");
  const std::vector<Fix> fixes = ReadFixes(o.fixes_path);
  int64_t spacing_ns = 0;
  const std::vector<Keyframe> kf =
      MakeKeyframes(fixes, o.fill_gaps, &spacing_ns);
  const size_t n = kf.size();
  const double read_time = SecondsSince(program_start);

  // Static start: the mean gyro is the gyro bias, the mean specific force
  // points up in the body frame (f = R^T (0, 0, g)) and fixes roll and pitch.
  gtsam::Vector3 gyro_mean = gtsam::Vector3::Zero();
  gtsam::Vector3 accel_mean = gtsam::Vector3::Zero();
  int static_count = 0;
  const int64_t static_end =
      imu.front().t_ns + static_cast<int64_t>(o.static_seconds * 1e9);
  for (const ImuSample& s : imu) {
    if (s.t_ns >= static_end) break;
    gyro_mean += s.gyro;
    accel_mean += s.accel;
    ++static_count;
  }
  gyro_mean /= static_count;
  accel_mean /= static_count;
  const double roll = std::atan2(accel_mean.y(), accel_mean.z());
  const double pitch =
      std::atan2(-accel_mean.x(), std::hypot(accel_mean.y(), accel_mean.z()));
  const gtsam::imuBias::ConstantBias bias0(gtsam::Vector3::Zero(), gyro_mean);

  // Attitude at each keyframe relative to the start, by the bias-corrected
  // gyro from the first IMU sample (the vehicle is static there, so that is
  // where roll and pitch hold).
  std::vector<gtsam::Rot3> delta_R(n);
  {
    gtsam::Rot3 R;
    int64_t t = imu.front().t_ns;
    for (size_t k = 0; k < n; ++k) {
      ForEachImuPiece(imu, t, kf[k].t_ns, [&](const ImuSample& s, double dt) {
        R = R * gtsam::Rot3::Expmap((s.gyro - gyro_mean) * dt);
      });
      delta_R[k] = R;
      t = kf[k].t_ns;
    }
  }
  const gtsam::Rot3 R_level = gtsam::Rot3::Ypr(0.0, pitch, roll);
  const std::vector<gtsam::Point3> p0 = FixPositions(kf);
  const std::vector<gtsam::Vector3> v0 = FixVelocities(kf, p0);

  // The graph.
  const Clock::time_point build_start = Clock::now();
  auto params = gtsam::PreintegrationCombinedParams::MakeSharedU(o.gravity);
  params->setGyroscopeCovariance(std::pow(noise.gyro_noise, 2) * gtsam::I_3x3);
  params->setAccelerometerCovariance(std::pow(noise.accel_noise, 2) *
                                     gtsam::I_3x3);
  params->setBiasOmegaCovariance(std::pow(noise.gyro_walk, 2) * gtsam::I_3x3);
  params->setBiasAccCovariance(std::pow(noise.accel_walk, 2) * gtsam::I_3x3);
  params->setIntegrationCovariance(o.integration_cov * gtsam::I_3x3);
  params->setBiasAccOmegaInit(o.bias_int * gtsam::I_6x6);

  gtsam::NonlinearFactorGraph graph;
  for (size_t k = 0; k + 1 < n; ++k) {
    gtsam::PreintegratedCombinedMeasurements pim(params, bias0);
    ForEachImuPiece(imu, kf[k].t_ns, kf[k + 1].t_ns,
                    [&](const ImuSample& s, double dt) {
                      pim.integrateMeasurement(s.accel, s.gyro, dt);
                    });
    graph.emplace_shared<gtsam::CombinedImuFactor>(
        X(k), V(k), X(k + 1), V(k + 1), B(k), B(k + 1), pim);
  }
  for (size_t k = 0; k < n; ++k) {
    if (!kf[k].fix) continue;
    graph.emplace_shared<gtsam::GPSFactor>(
        X(k), kf[k].fix->p,
        gtsam::noiseModel::Isotropic::Sigma(3, kf[k].fix->sigma));
  }
  if (o.bias_prior) {
    gtsam::Vector6 sigmas;
    sigmas << gtsam::Vector3::Constant(o.bias_prior->first),
        gtsam::Vector3::Constant(o.bias_prior->second);
    graph.emplace_shared<gtsam::PriorFactor<gtsam::imuBias::ConstantBias>>(
        B(0), bias0, gtsam::noiseModel::Diagonal::Sigmas(sigmas));
  }

  const double build_time = SecondsSince(build_start);

  // Yaw: the grid value of least initial cost.
  const Clock::time_point yaw_start = Clock::now();
  auto initial_values = [&](double yaw) {
    gtsam::Values values;
    const gtsam::Rot3 R0 = gtsam::Rot3::Yaw(yaw) * R_level;
    for (size_t k = 0; k < n; ++k) {
      values.insert(X(k), gtsam::Pose3(R0 * delta_R[k], p0[k]));
      values.insert(V(k), v0[k]);
      values.insert(B(k), bias0);
    }
    return values;
  };
  double best_yaw = 0.0;
  double best_cost = std::numeric_limits<double>::infinity();
  const int yaw_steps =
      std::max(1, static_cast<int>(std::lround(360.0 / o.yaw_step_deg)));
  for (int i = 0; i < yaw_steps; ++i) {
    const double yaw = (i * o.yaw_step_deg - 180.0) / kDeg;
    const double cost = graph.error(initial_values(yaw));
    if (o.verbose) {
      std::fprintf(stderr, "yaw %7.1f deg: initial cost %.6g\n", yaw * kDeg,
                   cost);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_yaw = yaw;
    }
  }
  gtsam::Values initial = initial_values(best_yaw);
  if (!o.init_csv.empty()) {
    // Rows t_ns,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bgx,bgy,bgz,bax,bay,baz in
    // GTSAM's conventions, at the keyframe times (matched by nearest time).
    std::vector<std::pair<int64_t, std::vector<double>>> rows;
    ReadCsv(o.init_csv, 16, [&](int64_t t, const std::vector<double>& r) {
      rows.push_back({t, r});
    });
    size_t matched = 0;
    for (size_t k = 0; k < n; ++k) {
      const std::vector<double>* best = nullptr;
      int64_t best_d = std::numeric_limits<int64_t>::max();
      for (const auto& row : rows) {
        const int64_t d = std::llabs(row.first - kf[k].t_ns);
        if (d < best_d) { best_d = d; best = &row.second; }
      }
      if (!best || best_d > 1000000) continue;
      const auto& r = *best;
      initial.update(X(k), gtsam::Pose3(gtsam::Rot3::Quaternion(r[3], r[4], r[5], r[6]),
                                        gtsam::Point3(r[0], r[1], r[2])));
      initial.update(V(k), gtsam::Vector3(r[7], r[8], r[9]));
      initial.update(B(k), gtsam::imuBias::ConstantBias(
                               gtsam::Vector3(r[13], r[14], r[15]),
                               gtsam::Vector3(r[10], r[11], r[12])));
      ++matched;
    }
    best_cost = graph.error(initial);
    std::fprintf(stderr, "init_csv: matched %zu of %zu keyframes, cost %.6g\n",
                 matched, n, best_cost);
  }
  const double yaw_time = SecondsSince(yaw_start);

  const Clock::time_point optimize_start = Clock::now();
  gtsam::LevenbergMarquardtParams lm;  // GTSAM's defaults
  gtsam::LevenbergMarquardtOptimizer optimizer(graph, initial, lm);
  const gtsam::Values result = optimizer.optimize();
  const double optimize_time = SecondsSince(optimize_start);
  const double final_cost = graph.error(result);
  if (!o.states_csv.empty()) {
    std::FILE* f = std::fopen(o.states_csv.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + o.states_csv);
    std::fprintf(f, "#t_ns,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bgx,bgy,bgz,bax,bay,baz\n");
    for (size_t k = 0; k < n; ++k) {
      const gtsam::Pose3 pose = result.at<gtsam::Pose3>(X(k));
      const gtsam::Vector3 v = result.at<gtsam::Vector3>(V(k));
      const auto b = result.at<gtsam::imuBias::ConstantBias>(B(k));
      const gtsam::Quaternion q = pose.rotation().toQuaternion();
      std::fprintf(f,
                   "%lld,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f,%.9f,%.9f,%.9f,"
                   "%.9e,%.9e,%.9e,%.9e,%.9e,%.9e\n",
                   static_cast<long long>(kf[k].t_ns), pose.x(), pose.y(),
                   pose.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(),
                   b.gyroscope().x(), b.gyroscope().y(), b.gyroscope().z(),
                   b.accelerometer().x(), b.accelerometer().y(),
                   b.accelerometer().z());
    }
    std::fclose(f);
  }

  // Scores at the keyframes against the ground truth.
  const int64_t truth_start = truth.front().t_ns;
  std::vector<double> att, tilt, pos, vel, gap_pos;
  long inside_pos = 0, inside_att = 0, inside_vel = 0;
  std::optional<gtsam::Marginals> marginals;
  double marginals_time = 0.0;
  if (o.marginals) {
    const Clock::time_point start = Clock::now();
    marginals.emplace(graph, result);
    marginals_time = SecondsSince(start);
  }
  for (size_t k = 0; k < n; ++k) {
    const TruthRow gt = TruthAt(truth, kf[k].t_ns);
    const gtsam::Pose3 pose = result.at<gtsam::Pose3>(X(k));
    const gtsam::Vector3 v = result.at<gtsam::Vector3>(V(k));
    // Attitude error in the body frame, as Pose3's tangent holds it.
    const gtsam::Vector3 d_theta =
        gtsam::Rot3::Logmap(pose.rotation().between(gt.R));
    const gtsam::Vector3 d_p = pose.translation() - gt.p;
    const gtsam::Vector3 d_v = v - gt.v;
    att.push_back(d_theta.norm() * kDeg);
    const gtsam::Vector3 up_est =
        pose.rotation().unrotate(gtsam::Vector3::UnitZ());
    const gtsam::Vector3 up_gt = gt.R.unrotate(gtsam::Vector3::UnitZ());
    tilt.push_back(std::atan2(up_est.cross(up_gt).norm(), up_est.dot(up_gt)) *
                   kDeg);
    pos.push_back(d_p.norm());
    vel.push_back(d_v.norm());
    const double t_rel = 1e-9 * static_cast<double>(kf[k].t_ns - truth_start);
    if (o.gap && t_rel >= o.gap->first && t_rel <= o.gap->second) {
      gap_pos.push_back(d_p.norm());
    }
    // Without keyframes in an outage, the solution there is what the IMU
    // predicts from the keyframe before it with that keyframe's bias, at
    // the fixes' spacing.
    if (o.gap && !o.fill_gaps && k + 1 < n &&
        2 * (kf[k + 1].t_ns - kf[k].t_ns) > 3 * spacing_ns) {
      const auto bias = result.at<gtsam::imuBias::ConstantBias>(B(k));
      const gtsam::NavState start(pose, v);
      for (int64_t t = kf[k].t_ns + spacing_ns; t < kf[k + 1].t_ns;
           t += spacing_ns) {
        const double t_in = 1e-9 * static_cast<double>(t - truth_start);
        if (t_in < o.gap->first || t_in > o.gap->second) continue;
        gtsam::PreintegratedCombinedMeasurements pim(params, bias);
        ForEachImuPiece(imu, kf[k].t_ns, t, [&](const ImuSample& s, double dt) {
          pim.integrateMeasurement(s.accel, s.gyro, dt);
        });
        const gtsam::NavState predicted = pim.predict(start, bias);
        gap_pos.push_back((predicted.position() - TruthAt(truth, t).p).norm());
      }
    }
    if (marginals) {
      // Pose3's tangent is (rotation, translation) in the body frame; the
      // position axes are the world's, so the translation block is rotated.
      const gtsam::Matrix6 P = marginals->marginalCovariance(X(k));
      const gtsam::Matrix3 Rm = pose.rotation().matrix();
      const gtsam::Matrix3 P_pos = Rm * P.block<3, 3>(3, 3) * Rm.transpose();
      const gtsam::Matrix3 P_vel = marginals->marginalCovariance(V(k));
      for (int i = 0; i < 3; ++i) {
        inside_att += std::abs(d_theta(i)) <= 3.0 * std::sqrt(P(i, i));
        inside_pos += std::abs(d_p(i)) <= 3.0 * std::sqrt(P_pos(i, i));
        inside_vel += std::abs(d_v(i)) <= 3.0 * std::sqrt(P_vel(i, i));
      }
    }
  }
  const TruthRow gt_last = TruthAt(truth, kf.back().t_ns);
  const auto bias_last = result.at<gtsam::imuBias::ConstantBias>(B(n - 1));
  const double gyro_bias_error = (bias_last.gyroscope() - gt_last.bg).norm();
  const double accel_bias_error =
      (bias_last.accelerometer() - gt_last.ba).norm();
  const double whole_time = SecondsSince(program_start);

  size_t with_fix = 0;
  for (const Keyframe& k : kf) with_fix += k.fix.has_value();
  std::printf(
      "%s fixes=%s keyframes=%zu with_fix=%zu yaw0_deg=%.0f "
      "att_rmse_deg=%.3f att_max_deg=%.2f tilt_rmse_deg=%.3f "
      "pos_rmse_m=%.4f pos_max_m=%.3f vel_rmse_mps=%.4f "
      "gyro_bias_err=%.2e accel_bias_err=%.3f",
      o.label.c_str(),
      o.fixes_path.substr(o.fixes_path.find_last_of('/') + 1).c_str(), n,
      with_fix, best_yaw * kDeg, Rms(att), Max(att), Rms(tilt), Rms(pos),
      Max(pos), Rms(vel), gyro_bias_error, accel_bias_error);
  if (marginals) {
    const double m = 3.0 * static_cast<double>(n);
    std::printf(" share3s_pos=%.2f share3s_att=%.2f share3s_vel=%.2f",
                inside_pos / m, inside_att / m, inside_vel / m);
  }
  if (o.gap) {
    std::printf(" gap_points=%zu gap_pos_max_m=%.3f", gap_pos.size(),
                Max(gap_pos));
  }
  std::printf(
      " lm_iterations=%zu initial_cost=%.6g final_cost=%.6g read_s=%.3f "
      "build_s=%.3f yaw_search_s=%.3f optimize_s=%.3f marginals_s=%.3f "
      "whole_s=%.3f\n",
      optimizer.iterations(), best_cost, final_cost, read_time, build_time,
      yaw_time, optimize_time, marginals_time, whole_time);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(ParseOptions(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gtsam_euroc: %s\n", e.what());
    return 2;
  }
}
