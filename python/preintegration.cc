// Python bindings of IMU preintegration between keyframes
// (lieslam/imu/preintegration.h, docs/THEORY.md section 11): the datasheet
// noise densities (ImuNoiseDensity), the invariant preintegration on SE_2(3)
// (ImuPreintegration) and Forster's (ForsterPreintegration), each fed one
// sample at a time or a whole array of samples in one C++ loop without the
// GIL, with their covariance, bias Jacobian, re-integration and prediction.
// States are ExtendedPoseBias objects or their 16 storage values
// [qx qy qz qw, v, r, b_g, b_a], as the slam results return them. Bad values
// raise ValueError with the library's message and change nothing.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "lieslam/imu/preintegration.h"
#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se23.h"
#include "lieslam/models/imu_noise_density.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

using Storage16 = Eigen::Matrix<double, ExtendedPoseBiasd::kNumParameters, 1>;

const Eigen::Vector3d kDefaultGravity(0.0, 0.0, -9.81);

imu::ImuInput SampleOf(double dt, const Eigen::Vector3d& gyro,
                       const Eigen::Vector3d& accel) {
  imu::ImuInput sample;
  sample.dt = dt;
  sample.gyro = gyro;
  sample.accel = accel;
  return sample;
}

// The rows of integrate_many's arrays as samples, every one checked before
// any is integrated (so that a bad row leaves the preintegration as it was).
std::vector<imu::ImuInput> SamplesOf(const Eigen::Ref<const Eigen::VectorXd>& dt,
                                     const Eigen::Ref<const Rows<3>>& gyro,
                                     const Eigen::Ref<const Rows<3>>& accel) {
  if (gyro.rows() != dt.size() || accel.rows() != dt.size()) {
    throw std::invalid_argument(
        "integrate_many: dt must have shape (n,) and gyro and accel (n, 3) "
        "with the same n, got " +
        std::to_string(dt.size()) + ", " + std::to_string(gyro.rows()) +
        " and " + std::to_string(accel.rows()) + " rows");
  }
  std::vector<imu::ImuInput> samples(dt.size());
  for (Eigen::Index k = 0; k < dt.size(); ++k) {
    samples[k] = SampleOf(dt(k), gyro.row(k).transpose(), accel.row(k).transpose());
    try {
      imu::ValidateSample(samples[k]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("integrate_many: row " + std::to_string(k) +
                                  ": " + e.what());
    }
  }
  return samples;
}

ExtendedPoseBiasd StateOf(const Storage16& storage) {
  const double norm = storage.head<4>().norm();
  if (!(std::abs(norm - 1) <= 1e-9)) {
    throw std::invalid_argument("state: the quaternion part has norm " +
                                std::to_string(norm) + ", not 1");
  }
  if (!storage.allFinite()) {
    throw std::invalid_argument("state: the storage values must be finite");
  }
  return ExtendedPoseBiasd(
      ExtendedPoseBiasd::ViewType<ConstMap>(storage.data()));
}

Storage16 StorageOf(const ExtendedPoseBiasd& x) {
  Storage16 storage;
  x.ToArray(storage.data());
  return storage;
}

std::string NoiseRepr(const imu::ImuNoiseDensity& n) {
  char text[200];
  std::snprintf(text, sizeof(text),
                "ImuNoiseDensity(gyro_density=%.6g, accel_density=%.6g, "
                "gyro_random_walk=%.6g, accel_random_walk=%.6g)",
                n.gyro_density, n.accel_density, n.gyro_random_walk,
                n.accel_random_walk);
  return text;
}

void BindNoiseDensity(py::module_& m) {
  py::class_<imu::ImuNoiseDensity>(
      m, "ImuNoiseDensity",
      "IMU noise in datasheet units (Kalibr, EuRoC, TUM-VI): white-noise "
      "densities gyro_density (rad/s/sqrt(Hz)) and accel_density "
      "(m/s^2/sqrt(Hz)), bias random walks gyro_random_walk "
      "(rad/s^2/sqrt(Hz)) and accel_random_walk (m/s^3/sqrt(Hz)). A sample "
      "of dt seconds has white noise of variance density^2 / dt and a bias "
      "step of variance walk^2 dt (docs/THEORY.md 11.3).")
      .def(py::init([](double gyro_density, double accel_density,
                       double gyro_random_walk, double accel_random_walk) {
             const imu::ImuNoiseDensity noise{gyro_density, accel_density,
                                              gyro_random_walk,
                                              accel_random_walk};
             imu::ValidateNoiseDensity(noise);
             return noise;
           }),
           py::arg("gyro_density"), py::arg("accel_density"),
           py::arg("gyro_random_walk"), py::arg("accel_random_walk"),
           "Every value positive and finite (ValueError otherwise).")
      .def_static(
          "from_per_sample",
          [](double gyro, double accel, double gyro_bias, double accel_bias,
             double dt) {
            if (!(dt > 0) || !std::isfinite(dt)) {
              throw std::invalid_argument(
                  "from_per_sample: dt must be positive and finite");
            }
            imu::ImuNoise per_sample;
            per_sample.gyro = gyro;
            per_sample.accel = accel;
            per_sample.gyro_bias = gyro_bias;
            per_sample.accel_bias = accel_bias;
            const imu::ImuNoiseDensity noise =
                imu::ImuNoiseDensity::FromPerSample(per_sample, dt);
            imu::ValidateNoiseDensity(noise);
            return noise;
          },
          py::arg("gyro"), py::arg("accel"), py::arg("gyro_bias"),
          py::arg("accel_bias"), py::arg("dt"),
          "The thesis's per-sample standard deviations (sigma_gyro, "
          "sigma_accel, sigma_gyro_bias, sigma_accel_bias of simulate) at the "
          "sample period dt as densities: s sqrt(dt).")
      .def_readonly("gyro_density", &imu::ImuNoiseDensity::gyro_density)
      .def_readonly("accel_density", &imu::ImuNoiseDensity::accel_density)
      .def_readonly("gyro_random_walk", &imu::ImuNoiseDensity::gyro_random_walk)
      .def_readonly("accel_random_walk",
                    &imu::ImuNoiseDensity::accel_random_walk)
      .def("gyro_sample_variance", &imu::ImuNoiseDensity::GyroSampleVariance,
           py::arg("dt"), "gyro_density^2 / dt, per axis.")
      .def("accel_sample_variance", &imu::ImuNoiseDensity::AccelSampleVariance,
           py::arg("dt"))
      .def("gyro_bias_step_variance",
           &imu::ImuNoiseDensity::GyroBiasStepVariance, py::arg("dt"),
           "gyro_random_walk^2 dt, per axis.")
      .def("accel_bias_step_variance",
           &imu::ImuNoiseDensity::AccelBiasStepVariance, py::arg("dt"))
      .def("__eq__",
           [](const imu::ImuNoiseDensity& a, const imu::ImuNoiseDensity& b) {
             return a.gyro_density == b.gyro_density &&
                    a.accel_density == b.accel_density &&
                    a.gyro_random_walk == b.gyro_random_walk &&
                    a.accel_random_walk == b.accel_random_walk;
           },
           py::is_operator())
      .def("__repr__", &NoiseRepr);
}

// What both preintegrations share.
template <class P>
void DefCommon(py::class_<P>& c) {
  c.def(py::init<const Eigen::Vector3d&, const Eigen::Vector3d&,
                 const imu::ImuNoiseDensity&>(),
        py::arg("gyro_bias"), py::arg("accel_bias"), py::arg("noise"),
        "Empty, at the linearization biases (b_g, b_a).")
      .def(
          "integrate",
          [](P& p, double dt, const Eigen::Vector3d& gyro,
             const Eigen::Vector3d& accel) {
            p.Integrate(SampleOf(dt, gyro, accel));
          },
          py::arg("dt"), py::arg("gyro"), py::arg("accel"),
          "Adds one sample: dt (s, > 0), the gyro input u1 (rad/s) and the "
          "accelerometer input u2 (m/s^2), held constant over dt; input plus "
          "bias is the true rate and specific force. ValueError for a bad "
          "sample (nothing added).")
      .def(
          "integrate_many",
          [](P& p, const Eigen::Ref<const Eigen::VectorXd>& dt,
             const Eigen::Ref<const Rows<3>>& gyro,
             const Eigen::Ref<const Rows<3>>& accel) {
            // Holding the GIL: the object is Python's, and another thread
            // must not see it half integrated (0.3 us a sample).
            const std::vector<imu::ImuInput> samples = SamplesOf(dt, gyro, accel);
            for (const imu::ImuInput& sample : samples) p.Integrate(sample);
          },
          py::arg("dt"), py::arg("gyro"), py::arg("accel"),
          "Adds the samples of dt (n,), gyro (n, 3) and accel (n, 3) in "
          "order, as integrate() on each row (the same result), in one C++ "
          "loop. Every row is checked first: ValueError "
          "naming the first bad row, nothing added.")
      .def("reintegrate", &P::Reintegrate, py::arg("gyro_bias"),
           py::arg("accel_bias"),
           "Recomputes everything from the stored samples at new "
           "linearization biases.")
      .def_property_readonly("elapsed", &P::elapsed, "Sum of the samples' dt (s).")
      .def_property_readonly("num_samples", &P::num_samples)
      .def_property_readonly(
          "gyro_bias", [](const P& p) -> Eigen::Vector3d { return p.gyro_bias(); },
          "The linearization gyro bias (a copy, as every array property).")
      .def_property_readonly(
          "accel_bias",
          [](const P& p) -> Eigen::Vector3d { return p.accel_bias(); })
      .def_property_readonly(
          "covariance", [](const P& p) -> imu::Matrix15 { return p.covariance(); })
      .def_property_readonly(
          "bias_jacobian",
          [](const P& p) -> imu::Matrix96 { return p.bias_jacobian(); })
      .def("needs_reintegration", &P::NeedsReintegration, py::arg("gyro_bias"),
           py::arg("accel_bias"), py::arg("fraction") = 0.1,
           "Whether the first-order bias correction to (gyro_bias, "
           "accel_bias) neglects more than `fraction` of a preintegrated "
           "sigma (docs/THEORY.md 11.4).")
      .def(
          "predict",
          [](const P& p, const ExtendedPoseBiasd& x_i,
             const Eigen::Vector3d& gravity) { return p.Predict(x_i, gravity); },
          py::arg("state"), py::arg("gravity") = kDefaultGravity,
          "X_j from X_i (an ExtendedPoseBias): Gamma Phi_T(X_i) applied to "
          "the motion corrected to first order to X_i's biases (for the "
          "invariant form corrected_delta), which X_j keeps.")
      .def(
          "predict",
          [](const P& p, const Storage16& x_i, const Eigen::Vector3d& gravity) {
            return StorageOf(p.Predict(StateOf(x_i), gravity));
          },
          py::arg("state"), py::arg("gravity") = kDefaultGravity,
          "The same on the 16 storage values [qx qy qz qw, v, r, b_g, b_a] "
          "(a row of ImuSlamResult.states); returns 16 values.")
      .def("__copy__", [](const P& p) { return P(p); })
      .def("__deepcopy__", [](const P& p, const py::dict&) { return P(p); },
           py::arg("memo"));
}

void BindPreintegrations(py::module_& m) {
  py::class_<imu::ImuPreintegration> invariant(
      m, "ImuPreintegration",
      "The invariant preintegration on SE_2(3): X_j = Gamma Phi_T(X_i) "
      "Upsilon, Upsilon = (dR, dv, dp) from the samples and the biases, exact "
      "for inputs constant over each sample, its error propagated exactly "
      "(docs/THEORY.md 11.1, 11.2). covariance: 15 x 15 of [xi; b_j - b_i], "
      "xi in Upsilon's right tangent (Upsilon_true = Upsilon Exp(xi)), "
      "tangent order [phi, nu, rho, beta_g, beta_a]; bias_jacobian: 9 x 6, "
      "Upsilon(b + d) ~ Upsilon Exp(J d), columns [b_g, b_a].");
  DefCommon(invariant);
  invariant
      .def_property_readonly(
          "delta",
          [](const imu::ImuPreintegration& p) -> SE23d { return p.delta(); },
          "Upsilon at the linearization biases, an SE23 (a copy).")
      .def("corrected_delta", &imu::ImuPreintegration::CorrectedDelta,
           py::arg("gyro_bias"), py::arg("accel_bias"),
           "Upsilon at other biases through the first-order correction "
           "Upsilon Exp(J (b - b_bar)).")
      .def("left_tangent_covariance",
           &imu::ImuPreintegration::LeftTangentCovariance,
           "The covariance with xi in the left tangent (Upsilon_true = "
           "Exp(xi_L) Upsilon): Ad(Upsilon) applied to xi's rows and columns.")
      .def("__repr__", [](const imu::ImuPreintegration& p) {
        return "ImuPreintegration(samples=" + std::to_string(p.num_samples()) +
               ", elapsed=" + std::to_string(p.elapsed()) + ")";
      });

  py::class_<imu::ForsterPreintegration> forster(
      m, "ForsterPreintegration",
      "Forster's preintegration (T-RO 2017, GTSAM's combined measurements): "
      "the deltas dR, dv, dp summed with each sample's rotation held at its "
      "start. covariance: 15 x 15 of [dphi; ddv; ddp; b_j - b_i] (dR_true = "
      "dR Exp(dphi), dv_true = dv + ddv, dp_true = dp + ddp); bias_jacobian: "
      "9 x 6, rows [phi; v; p], columns [b_g, b_a].");
  DefCommon(forster);
  forster
      .def_property_readonly(
          "delta_rotation",
          [](const imu::ForsterPreintegration& p) -> Eigen::Matrix3d {
            return p.delta_rotation();
          },
          "dR, 3 x 3.")
      .def_property_readonly(
          "delta_velocity",
          [](const imu::ForsterPreintegration& p) -> Eigen::Vector3d {
            return p.delta_velocity();
          })
      .def_property_readonly(
          "delta_position",
          [](const imu::ForsterPreintegration& p) -> Eigen::Vector3d {
            return p.delta_position();
          })
      .def("__repr__", [](const imu::ForsterPreintegration& p) {
        return "ForsterPreintegration(samples=" +
               std::to_string(p.num_samples()) +
               ", elapsed=" + std::to_string(p.elapsed()) + ")";
      });
}

}  // namespace

void BindPreintegration(py::module_& m) {
  BindNoiseDensity(m);
  BindPreintegrations(m);
}

}  // namespace lieslam::python
