"""optimize_g2o from Python equals `lieslam pgo` to the last digit (the same
written file), GNC's options reach the solve, and bad input raises
lieslam.InputError with the command line's message."""
import os
import subprocess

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
