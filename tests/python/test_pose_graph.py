"""optimize_g2o from Python equals `lieslam pgo` to the last digit (the same
written file), GNC's options reach the solve, and bad input raises
lieslam.InputError with the command line's message; Ctrl-C raises
KeyboardInterrupt."""
import os
import signal
import subprocess
import sys
import time

import pytest

import lieslam

BUNDLED = "data/g2o/sphere2500-cut.g2o"


def test_solve_equals_the_command_line(tmp_path):
    python_out = tmp_path / "python.g2o"
    cli_out = tmp_path / "cli.g2o"
    result = lieslam.optimize_g2o(BUNDLED, perturbation="left")
    result.write_g2o(str(python_out))
    subprocess.run([os.environ["LIESLAM_BINARY"], "pgo", BUNDLED,
                    "--perturbation=left", f"--output={cli_out}"],
                   check=True, capture_output=True)
    assert python_out.read_text() == cli_out.read_text()
    assert result.converged
    assert len(result.ids) == len(result.estimates)
    assert any(line.startswith("final cost:") for line in result.summary_lines)


def test_gnc_from_python():
    path = os.path.join(os.environ.get("LIESLAM_DATA", ""), "g2o/intel.g2o")
    if not os.path.exists(path):
        pytest.skip(f"{path} is absent")
    result = lieslam.optimize_g2o(path, robust="gnc_tls",
                                  known_inliers="odometry")
    assert all(result.edge_inlier)
    assert any(line.startswith("loop closures: kept 785, rejected 0")
               for line in result.summary_lines)


def test_bad_input_raises_with_the_message(tmp_path):
    bad = tmp_path / "bad.g2o"
    bad.write_text("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 x 0 0 1 0 0 1 0 1\n")
    with pytest.raises(lieslam.InputError, match=r"bad\.g2o:2: "):
        lieslam.optimize_g2o(str(bad))
    assert issubclass(lieslam.InputError, ValueError)
    with pytest.raises(ValueError, match="perturbation must be right | left"):
        lieslam.optimize_g2o(BUNDLED, perturbation="up")
    with pytest.raises(ValueError, match="known_inliers needs"):
        lieslam.optimize_g2o(BUNDLED, known_inliers="odometry")


INTERRUPTED_SOLVE = """
import sys
import numpy as np
import lieslam
rng = np.random.default_rng(1)
n = 3000
lines = [f"VERTEX_SE2 {i} {0.1 * i} 0 0" for i in range(n)]
lines += [f"EDGE_SE2 {i} {i + 1} 1 0 0.01 100 0 0 100 0 400"
          for i in range(n - 1)]
for _ in range(3000):
    a, b = rng.integers(0, n, 2)
    if abs(a - b) > 1:
        x, y, t = rng.normal(size=3)
        lines.append(f"EDGE_SE2 {a} {b} {5 * x} {5 * y} {t} "
                     "100 0 0 100 0 400")
open(sys.argv[1], "w").write("\\n".join(lines) + "\\n")
print("solving", flush=True)
lieslam.optimize_g2o(sys.argv[1], init="file", max_iterations=100000)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_solve_with_keyboard_interrupt(tmp_path):
    # 3000 poses with 3000 random loop closures: an iteration takes about
    # 0.2 s and the solve minutes, so SIGINT arrives mid-solve.
    script = tmp_path / "solve.py"
    script.write_text(INTERRUPTED_SOLVE)
    process = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path / "big.g2o")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "solving"
    time.sleep(2)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert "finished" not in out
    assert "KeyboardInterrupt" in err
    # Python re-raises SIGINT at exit after an uncaught KeyboardInterrupt, so
    # the status is SIGINT's; an abort in the solver would be SIGABRT's.
    assert process.returncode == -signal.SIGINT


def test_certify_from_python_equals_the_command_line(tmp_path):
    result = lieslam.optimize_g2o(BUNDLED, certify=True)
    assert result.certificate is not None
    assert result.certificate.certified and result.same_optimum
    out = subprocess.run([os.environ["LIESLAM_BINARY"], "pgo", BUNDLED,
                          "--certify"], check=True, capture_output=True,
                         text=True).stdout
    assert f"F: {result.certificate.f:.16g} (rounded poses)" in out
    assert f"F_SDP: {result.certificate.f_sdp:.16g}" in out
    with pytest.raises(ValueError, match="certify is for the plain"):
        lieslam.optimize_g2o(BUNDLED, certify=True, robust="huber")


def test_isotropic_information_from_python(tmp_path):
    # The second edge's blocks (10 I, 100) are coupled by 40: the matrix is
    # not positive definite, its blocks are.
    path = tmp_path / "coupled.g2o"
    path.write_text("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                    "EDGE_SE2 0 1 1 0 0 10 0 0 10 0 100\n"
                    "EDGE_SE2 0 1 1 0 0 10 0 40 10 0 100\n")
    with pytest.raises(lieslam.InputError, match="--information=isotropic"):
        lieslam.optimize_g2o(str(path))
    warning = "1 of 2 edges have an information matrix that is not positive"
    for certify in (False, True):
        result = lieslam.optimize_g2o(str(path), information="isotropic",
                                      certify=certify)
        assert result.converged
        assert sum(warning in line for line in result.summary_lines) == 1
