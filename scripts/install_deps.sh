#!/usr/bin/env bash
# Installs lieslam's build and test dependencies from Debian 12 packages.
# The one list of packages, used by the README's set-up command and by CI.
# clang-14 and its runtimes (ASan, UBSan, libFuzzer) serve scripts/fuzz.sh
# and the sanitizer stage of .ci/run.
set -euo pipefail
packages=(
  cmake g++ make
  libceres-dev libeigen3-dev libsuitesparse-dev libgoogle-glog-dev
  libgflags-dev libgtest-dev libgmock-dev libbenchmark-dev
  # Spectra (header-only Lanczos): the certificate's minimum eigenvalue.
  libspectra-dev
  # OpenBLAS becomes liblapack.so.3 / libblas.so.3 (CHOLMOD's dense kernels):
  # docs/notebook/2026-12-13-factorization-blas.md "BLAS" for the figure.
  libopenblas0-pthread
  python3 python3-numpy python3-scipy python3-matplotlib
  # The Python package (python/, CMake option LIESLAM_PYTHON) and its tests.
  pybind11-dev python3-pytest mypy
  clang-14 libclang-rt-14-dev
)
as_root=()
if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${packages[@]}"
