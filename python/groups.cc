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
#include <type_traits>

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

// The N x C output of a batch call: a new array, or `out` after checking it
// is a writable C-contiguous float64 array of that shape (a wrong one would
// otherwise be copied and the result lost, or overrun).
py::array_t<double> OutputRows(const py::object& out, Eigen::Index rows,
                               int columns) {
  if (out.is_none()) return py::array_t<double>({rows, Eigen::Index{columns}});
  if (!py::isinstance<py::array_t<double>>(out)) {
    throw py::type_error("out must be a float64 numpy array");
  }
  auto array = out.cast<py::array_t<double>>();
  if (array.ndim() != 2 || array.shape(0) != rows || array.shape(1) != columns ||
      !(array.flags() & py::array::c_style) || !array.writeable()) {
    throw py::value_error("out must be a writable C-contiguous array of shape (" +
                          std::to_string(rows) + ", " + std::to_string(columns) +
                          ")");
  }
  return array;
}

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

// Whether G acts on points (every group but the extended pose with biases).
template <class G, class = void>
struct HasAct : std::false_type {};
template <class G>
struct HasAct<G, std::void_t<decltype(&G::Act)>> : std::true_type {};

template <class G>
void BindGroup(py::module_& m, const char* name, const char* doc) {
  py::class_<G> group(m, name, doc);
  if constexpr (HasAct<G>::value) {
    group.def("act", &G::Act, py::arg("p"),
              "The action on a point: C p + t (rotations: C p; SE_2(3): the "
              "position r as t).");
  }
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
          [](const Eigen::Ref<const Rows<G::kDof>>& xi, py::object out) {
            py::array_t<double> storage =
                OutputRows(out, xi.rows(), G::kNumParameters);
            double* rows = storage.mutable_data();
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < xi.rows(); ++i) {
                G::Exp(xi.row(i).transpose())
                    .ToArray(rows + G::kNumParameters * i);
              }
            }
            return storage;
          },
          py::arg("xi"), py::arg("out") = py::none(),
          "Exp of every row of an N x dof array: N x storage, into `out` "
          "when given (a C-contiguous float64 array of that shape).")
      .def_static(
          "log_many",
          [](const Eigen::Ref<const Rows<G::kNumParameters>>& storage,
             py::object out) {
            py::array_t<double> logs = OutputRows(out, storage.rows(), G::kDof);
            double* rows = logs.mutable_data();
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < storage.rows(); ++i) {
                Eigen::Map<Eigen::Matrix<double, G::kDof, 1>>(rows + G::kDof * i) =
                    typename G::template ViewType<ConstMap>(storage.row(i).data())
                        .Log();
              }
            }
            return logs;
          },
          py::arg("storage"), py::arg("out") = py::none(),
          "Log of every row of an N x storage array: N x dof, into `out` "
          "when given.")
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
