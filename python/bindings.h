// The parts of the Python module `lieslam` (python/module.cc), each bound in
// its own file.
#ifndef LIESLAM_PYTHON_BINDINGS_H_
#define LIESLAM_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

namespace lieslam::python {

void BindGroups(pybind11::module_& m);
void BindPoseGraph(pybind11::module_& m);

}  // namespace lieslam::python

#endif  // LIESLAM_PYTHON_BINDINGS_H_
