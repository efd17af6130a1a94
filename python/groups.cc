// Python bindings of the matrix Lie groups (lieslam/lie/): SO(2), SE(2),
// SO(3), SE(3), SE_2(3) and the 15-DOF extended pose with biases, each
// built from and returned as numpy arrays in the project's storage order
// (3D: [qx qy qz qw, vectors...]; 2D: [cos, sin, vectors...]) and tangent
// order (rotation first), with the same formulas as C++ (docs/THEORY.md
// section 1). The batch functions exp_many and log_many loop in C++ over
// the rows of an N x k array.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <sstream>
#include <string>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se23.h"
#include "lieslam/lie/se3.h"
#include "lieslam/lie/so2.h"
#include "lieslam/lie/so3.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

// N x C arrays, row-major as numpy's (a single column must be column-major
// for Eigen; it is the same memory).
template <int C>
using Rows = Eigen::Matrix<double, Eigen::Dynamic, C,
                           C == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

template <class G>
using StorageOf = Eigen::Matrix<double, G::kNumParameters, 1>;

template <class G>
G FromStorage(const StorageOf<G>& storage) {
  return G(typename G::template ViewType<ConstMap>(storage.data()));
}

template <class G>
StorageOf<G> Storage(const G& g) {
  StorageOf<G> storage;
  g.ToArray(storage.data());
  return storage;
}

template <class G>
void BindGroup(py::module_& m, const char* name, const char* doc) {
  py::class_<G> group(m, name, doc);
  group.def(py::init<>(), "The identity.")
      .def_readonly_static("dof", &G::kDof, "Tangent dimension.")
      .def_readonly_static("num_parameters", &G::kNumParameters,
                           "Storage size.")
      .def_static(
          "from_storage",
          [](const StorageOf<G>& s) {
            // The storage's rotation part must be a unit quaternion (3D) or
            // unit (cos, sin) (2D): tolerance 1e-9, as the g2o reader's.
            const double n = G::kRotDof == 3 ? s.template head<4>().norm()
                                             : s.template head<2>().norm();
            if (!(std::abs(n - 1) <= 1e-9)) {
              throw py::value_error("from_storage: the rotation part has norm " +
                                    std::to_string(n) + ", not 1");
            }
            return FromStorage<G>(s);
          },
          py::arg("storage"),
          "From the storage vector (rotation part of unit norm).")
      .def("storage", &Storage<G>, "The storage vector.")
      .def("matrix", &G::Matrix, "The matrix representation.")
      .def_static("exp", &G::Exp, py::arg("xi"), "Exp of a tangent vector.")
      .def("log", &G::Log, "Log: the tangent vector.")
      .def("inverse", &G::Inverse)
      .def(
          "__matmul__", [](const G& a, const G& b) { return G(a * b); },
          py::is_operator())
      .def("adjoint", &G::Adjoint, "Ad(X): Xi = Ad(X) xi for X Exp(xi) = Exp(Xi) X.")
      .def_static("hat", &G::Hat, py::arg("xi"), "The Lie algebra matrix of xi (wedge).")
      .def_static("vee", &G::Vee, py::arg("matrix"), "The inverse of hat.")
      .def_static("jl", &G::Jl, py::arg("xi"), "Left Jacobian.")
      .def_static("jl_inv", &G::JlInv, py::arg("xi"))
      .def_static("jr", &G::Jr, py::arg("xi"), "Right Jacobian, Jl(-xi).")
      .def_static("jr_inv", &G::JrInv, py::arg("xi"))
      .def_static(
          "exp_many",
          [](const Eigen::Ref<const Rows<G::kDof>>& xi) {
            Rows<G::kNumParameters> out(xi.rows(), G::kNumParameters);
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < xi.rows(); ++i) {
                G::Exp(xi.row(i).transpose()).ToArray(out.row(i).data());
              }
            }
            return out;
          },
          py::arg("xi"), "Exp of every row of an N x dof array: N x storage.")
      .def_static(
          "log_many",
          [](const Eigen::Ref<const Rows<G::kNumParameters>>& storage) {
            Rows<G::kDof> out(storage.rows(), G::kDof);
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < storage.rows(); ++i) {
                out.row(i) =
                    typename G::template ViewType<ConstMap>(storage.row(i).data())
                        .Log()
                        .transpose();
              }
            }
            return out;
          },
          py::arg("storage"), "Log of every row of an N x storage array.")
      .def("__repr__", [name](const G& g) {
        std::ostringstream text;
        text << name << "(" << Storage<G>(g).transpose() << ")";
        return text.str();
      });
}

}  // namespace

void BindGroups(py::module_& m) {
  BindGroup<SO2d>(m, "SO2", "SO(2); storage [cos, sin], tangent [phi].");
  BindGroup<SE2d>(m, "SE2",
                  "SE(2); storage [cos, sin, tx, ty], tangent [phi, rho].");
  BindGroup<SO3d>(m, "SO3", "SO(3); storage [qx, qy, qz, qw], tangent [phi].");
  BindGroup<SE3d>(m, "SE3",
                  "SE(3); storage [qx, qy, qz, qw, tx, ty, tz], tangent "
                  "[phi, rho].");
  BindGroup<SE23d>(m, "SE23",
                   "SE_2(3), the extended pose; storage [q, v, r], tangent "
                   "[phi, nu, rho].");
  BindGroup<ExtendedPoseBiasd>(
      m, "ExtendedPoseBias",
      "The 15-DOF extended pose with gyro and accelerometer biases; storage "
      "[q, v, r, b_gyro, b_accel], tangent [phi, nu, rho, beta_gyro, "
      "beta_accel].");
}

}  // namespace lieslam::python
