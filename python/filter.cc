// Python bindings of the SE(3) filters (lieslam/filter/se3_filter.h,
// se3_bias_filter.h) and of `lieslam filter`'s pass over a se3_landmarks log
// (lieslam/filter/filter_log.h): the filter objects step by step with numpy
// arrays, and filter_log() returning the estimate, the sigmas and the
// accuracy as arrays; stereo_filter_log() runs a Section 4.2 filter over a
// gyro_velocity log (lieslam/filter/stereo_filter.h) as `lieslam filter`.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "lieslam/filter/filter_log.h"
#include "lieslam/filter/se3_bias_filter.h"
#include "lieslam/filter/se3_filter.h"
#include "lieslam/filter/stereo_filter.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/io/tum.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

using filter::FilterKind;


FilterKind KindOf(const std::string& name) {
  return Choose<FilterKind>("kind", name,
                            {{"liekf", FilterKind::kLeftInvariant},
                             {"riekf", FilterKind::kRightInvariant},
                             {"mekf", FilterKind::kMultiplicative}});
}

std::vector<Eigen::Vector3d> PointsOf(const Eigen::Ref<const Rows<3>>& rows) {
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) points.push_back(rows.row(i).transpose());
  return points;
}

struct FilterLogResult {
  filter::LogFilterRun run;
  bool has_truth = false;
};

struct StereoFilterResult {
  filter::StereoFilterRun run;
  std::vector<double> times;
  std::optional<Accuracy> accuracy;
  std::optional<filter::PseudoMeasurementNoise> pseudo_noise;
};

}  // namespace

void BindFilters(py::module_& m) {
  py::class_<StereoCamera>(
      m, "StereoCamera",
      "The rectified stereo camera of thesis (4.14): intrinsics fu, fv, cu, cv "
      "(px), baseline (m) and camera_in_vehicle T_v_c (docs/CONVENTIONS.md).")
      .def(py::init([](double fu, double fv, double cu, double cv, double baseline,
                       const SE3d& camera_in_vehicle) {
             if (!(fu > 0) || !(fv > 0) || !(baseline > 0)) {
               throw std::invalid_argument("StereoCamera: fu, fv and baseline must be > 0");
             }
             return StereoCamera{fu, fv, cu, cv, baseline, camera_in_vehicle};
           }),
           py::arg("fu"), py::arg("fv"), py::arg("cu"), py::arg("cv"), py::arg("baseline"),
           py::arg("camera_in_vehicle") = SE3d::Identity())
      .def_readonly("fu", &StereoCamera::fu)
      .def_readonly("fv", &StereoCamera::fv)
      .def_readonly("cu", &StereoCamera::cu)
      .def_readonly("cv", &StereoCamera::cv)
      .def_readonly("baseline", &StereoCamera::baseline)
      .def_readonly("camera_in_vehicle", &StereoCamera::camera_in_vehicle)
      .def(
          "project",
          [](const StereoCamera& c, const Eigen::Vector3d& point_in_camera) {
            return Vector4d(c.Project<double>(point_in_camera));
          },
          py::arg("point_in_camera"), "Pixels [u_l v_l u_r v_r] of a point in the camera frame.")
      .def(
          "pseudo_measurement",
          [](const StereoCamera& c, const Vector4d& pixels) -> std::optional<Eigen::Vector3d> {
            Eigen::Vector3d point;
            if (!PseudoMeasurement(c, pixels, &point)) return std::nullopt;
            return point;
          },
          py::arg("pixels"),
          "h(y): the landmark in the vehicle frame seen at the pixels (None for a "
          "non-positive disparity).");

  py::class_<filter::Se3Filter>(
      m, "Se3Filter",
      "An SE(3) Kalman filter of thesis Section 4.1: kind 'liekf' (position "
      "measurements), 'riekf' (relative landmarks) or 'mekf' (either); "
      "docs/THEORY.md section 10.")
      .def(py::init([](const std::string& kind, const SE3d& initial,
                       const filter::Matrix6& covariance) {
             return filter::Se3Filter(KindOf(kind), initial, covariance);
           }),
           py::arg("kind"), py::arg("initial"), py::arg("covariance"))
      .def("predict", &filter::Se3Filter::Predict, py::arg("u"), py::arg("dt"),
           py::arg("input_variances"),
           "One input sample u = [gyro; body velocity] held over dt, with "
           "per-sample variances of its 6 entries.")
      .def(
          "update_position",
          [](filter::Se3Filter& f, const Eigen::Vector3d& y, const Eigen::Matrix3d& r) {
            f.UpdatePosition(y, r);
          },
          py::arg("y"), py::arg("r"), "A position measurement y = r + v, v ~ N(0, r).")
      .def(
          "update_landmarks",
          [](filter::Se3Filter& f, const Eigen::Ref<const Rows<3>>& landmarks,
             const Eigen::Ref<const Rows<3>>& measurements, const Eigen::Matrix3d& r) {
            if (landmarks.rows() != measurements.rows()) {
              throw std::invalid_argument("landmarks and measurements need as many rows");
            }
            const std::vector<Eigen::Vector3d> p = PointsOf(landmarks);
            const std::vector<Eigen::Vector3d> y = PointsOf(measurements);
            f.UpdateLandmarks(p.data(), y.data(), static_cast<int>(p.size()), r);
          },
          py::arg("landmarks"), py::arg("measurements"), py::arg("r"),
          "Landmarks p_i (N x 3) measured as y_i = C^T (p_i - r) + v at one time.")
      .def(
          "update_stereo",
          [](filter::Se3Filter& f, const StereoCamera& camera,
             const Eigen::Ref<const Rows<3>>& landmarks, const Eigen::Ref<const Rows<4>>& pixels,
             const Vector4d& pixel_variances) {
            if (landmarks.rows() != pixels.rows()) {
              throw std::invalid_argument("landmarks and pixels need as many rows");
            }
            if (!(pixel_variances.array() > 0.0).all()) {
              throw std::invalid_argument("pixel_variances must be > 0");
            }
            const std::vector<Eigen::Vector3d> p = PointsOf(landmarks);
            std::vector<Vector4d> y;
            for (Eigen::Index i = 0; i < pixels.rows(); ++i) y.push_back(pixels.row(i).transpose());
            filter::StereoRejections rejected;
            f.UpdateStereo(camera, p.data(), y.data(), static_cast<int>(p.size()),
                           pixel_variances, &rejected);
            return std::make_pair(rejected.behind_camera, rejected.non_positive_disparity);
          },
          py::arg("camera"), py::arg("landmarks"), py::arg("pixels"), py::arg("pixel_variances"),
          "Stereo pixels (N x 4) of landmarks p_i (N x 3) at one time, through the camera "
          "model (4.14) (the RIEKF-C and MEKF-C). Returns the skipped measurements "
          "(behind the camera, non-positive disparity).")
      .def_property_readonly("estimate", &filter::Se3Filter::estimate)
      .def_property_readonly("covariance", &filter::Se3Filter::covariance,
                             "In the filter's own error [phi; rho].")
      .def("__repr__", [](const filter::Se3Filter& f) {
        return std::string("Se3Filter(") + filter::FilterKindName(f.kind()) + ")";
      });

  py::class_<FilterLogResult>(m, "FilterLogResult",
                              "The outcome of filter_log().")
      .def_property_readonly("times", [](const FilterLogResult& r) { return r.run.times; })
      .def_property_readonly(
          "states", [](const FilterLogResult& r) { return StorageRows(r.run.estimates); },
          "Estimated poses, N x 7 in SE3 storage.")
      .def_property_readonly(
          "sigmas", [](const FilterLogResult& r) { return VectorRows<6>(r.run.sigmas); },
          "Per pose, N x 6 in the pose axes (attitude about the body axes, "
          "position along the world axes).")
      .def_property_readonly("attitude_rmse",
                             [](const FilterLogResult& r) { return r.run.attitude_rmse; })
      .def_property_readonly("position_rmse",
                             [](const FilterLogResult& r) { return r.run.position_rmse; })
      .def_property_readonly("nees", [](const FilterLogResult& r) { return r.run.nees; },
                             "Per pose (empty without truth).")
      .def_property_readonly("nees_inside",
                             [](const FilterLogResult& r) { return r.run.nees_inside; },
                             "Share of corrections inside the 99% chi-squared band.")
      .def_property_readonly("updates", [](const FilterLogResult& r) { return r.run.updates; })
      .def(
          "write_tum",
          [](const FilterLogResult& r, const std::string& path) {
            WriteTum(path, r.run.times, r.run.estimates);
          },
          py::arg("path"), "Writes the poses as `lieslam filter --output` (TUM).")
      .def("__repr__", [](const FilterLogResult& r) {
        return "FilterLogResult(poses=" + std::to_string(r.run.estimates.size()) +
               ", updates=" + std::to_string(r.run.updates) + ")";
      });
  m.def(
      "filter_log",
      [](const std::string& path, const std::string& filter_name, bool bias) {
        const filter::LogFilter which = filter::ParseLogFilter(filter_name);
        const filter::FilterDataset data = filter::ReadFilterLog(path);
        FilterLogResult result;
        {
          py::gil_scoped_release release;
          result.run = filter::RunFilterOnLog(data, which, bias);
        }
        result.has_truth = data.has_truth();
        return result;
      },
      py::arg("path"), py::kw_only(), py::arg("filter") = "riekf", py::arg("bias") = false,
      "One filter pass over an se3_landmarks log, as `lieslam filter` "
      "(filter: liekf | riekf | mekf-l | mekf-r; bias: the bias filters). "
      "Raises lieslam.InputError for a bad log.");

  py::class_<filter::PseudoMeasurementNoise>(
      m, "PseudoMeasurementNoise",
      "The pseudo-measurement noise nu = h(y) - C^T (p - r) against the truth "
      "(Section 4.2.3): sample mean, covariance R, count.")
      .def_readonly("mean", &filter::PseudoMeasurementNoise::mean)
      .def_readonly("covariance", &filter::PseudoMeasurementNoise::covariance)
      .def_readonly("count", &filter::PseudoMeasurementNoise::count);
  py::class_<StereoFilterResult>(m, "StereoFilterResult",
                                 "The outcome of stereo_filter_log().")
      .def_readonly("times", &StereoFilterResult::times)
      .def_property_readonly(
          "states", [](const StereoFilterResult& r) { return StorageRows(r.run.estimates); },
          "Estimated poses of the window, N x 7 in SE3 storage.")
      .def_property_readonly(
          "sigmas", [](const StereoFilterResult& r) { return VectorRows<6>(r.run.sigmas); },
          "Per pose, N x 6 in the pose axes, as `lieslam filter --sigma_output`.")
      .def_readonly("accuracy", &StereoFilterResult::accuracy,
                    "Against the truth (None without it), as the estimate line.")
      .def_readonly("pseudo_noise", &StereoFilterResult::pseudo_noise,
                    "The RL filters with pseudo_noise='estimated' (else None).")
      .def_property_readonly("measurements",
                             [](const StereoFilterResult& r) { return r.run.measurements; })
      .def_property_readonly("behind_camera", [](const StereoFilterResult& r) {
        return r.run.rejected.behind_camera;
      })
      .def_property_readonly("non_positive_disparity", [](const StereoFilterResult& r) {
        return r.run.rejected.non_positive_disparity;
      })
      .def(
          "write_tum",
          [](const StereoFilterResult& r, const std::string& path) {
            WriteTum(path, r.times, r.run.estimates);
          },
          py::arg("path"), "Writes the poses as `lieslam filter --output` (TUM).")
      .def("__repr__", [](const StereoFilterResult& r) {
        return "StereoFilterResult(poses=" + std::to_string(r.run.estimates.size()) +
               ", measurements=" + std::to_string(r.run.measurements) + ")";
      });
  m.def(
      "stereo_filter_log",
      [](const std::string& path, const std::string& filter_name,
         const std::optional<std::pair<int, int>>& window,
         const std::string& pseudo_noise) {
        const filter::StereoFilter which = filter::ParseStereoFilter(filter_name);
        const filter::PseudoNoise noise = filter::ParsePseudoNoise(pseudo_noise);
        if (window && (window->first < 0 || window->second < window->first)) {
          throw std::invalid_argument("window must be (K1, K2) with 0 <= K1 <= K2");
        }
        const gyro_velocity::Dataset data = gyro_velocity::ReadGyroVelocityLog(path);
        gyro_velocity::ProblemOptions problem;
        if (window) problem.window = {window->first, window->second};
        problem.window = gyro_velocity::ResolveWindow(data, problem);
        return WithoutGil([&] {
          StereoFilterResult result;
          const filter::StereoFilterOptions options =
              filter::GaugeStart(data, problem.window, which, noise);
          result.run = filter::RunStereoFilter(data, options);
          const std::vector<double> stamps = data.PoseTimes();
          result.times.assign(stamps.begin() + problem.window.first,
                              stamps.begin() + problem.window.last + 1);
          if (data.has_truth()) {
            result.accuracy = gyro_velocity::EvaluateAgainstTruth(
                data, problem, result.run.estimates, result.run.sigmas);
          }
          if (filter::UsesPseudoMeasurements(which) &&
              noise == filter::PseudoNoise::kEstimated) {
            result.pseudo_noise = filter::EstimatePseudoMeasurementNoise(data);
          }
          return result;
        });
      },
      py::arg("path"), py::kw_only(), py::arg("filter") = "riekf-c",
      py::arg("window") = py::none(), py::arg("pseudo_noise") = "estimated",
      "One pass of a Section 4.2 stereo filter over a gyro_velocity log, as "
      "`lieslam filter` (filter: mekf-c | riekf-c | mekf-rl | riekf-rl; window "
      "(K1, K2); pseudo_noise: estimated | first_order). Raises "
      "lieslam.InputError for a bad log, ValueError for a bad option.");
}

}  // namespace lieslam::python
