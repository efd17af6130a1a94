"""The filter scripts end to end on small simulated runs: filter_vs_batch.py
prints its table (four filters and the two batch rows), a stereo study's
figure and shares come out of plot_stereo_filter_study.py, and
plot_trajectory.py --also draws a filter beside the batch."""
import os
import subprocess
import sys

BINARY = os.environ.get("LIESLAM_BINARY", "")
SCRIPTS = os.path.join(os.path.dirname(__file__), "..", "..", "scripts")


def run(*command):
    return subprocess.run(list(command), check=True, capture_output=True, text=True).stdout


def gyro_velocity_log(tmp_path):
    log = tmp_path / "gv.log"
    run(BINARY, "simulate", "--model=gyro_velocity", "--duration=4", f"--out={log}")
    return log


def test_filter_vs_batch_prints_every_row(tmp_path):
    out = run(sys.executable, os.path.join(SCRIPTS, "filter_vs_batch.py"),
              str(gyro_velocity_log(tmp_path)), "--window", "5:50", "--lieslam", BINARY)
    rows = [line for line in out.splitlines() if line.startswith("| ")]
    assert rows[0].startswith("| estimator (5:50) |")
    names = [row.split("|")[1].strip() for row in rows[1:]]
    assert names == ["MEKF-C", "RIEKF-C", "MEKF-RL", "RIEKF-RL",
                     "batch, known landmarks", "batch, estimated landmarks"]


def test_a_stereo_study_plots(tmp_path):
    folder = tmp_path / "study"
    run(BINARY, "filter-study", "--sweep=stereo-attitude", "--levels=10:10:20",
        "--trials=2", f"--out={folder}")
    run(sys.executable, os.path.join(SCRIPTS, "plot_stereo_filter_study.py"),
        str(folder), str(tmp_path / "figure.png"), "title")
    assert (tmp_path / "figure.png").stat().st_size > 0
    shares = (folder / "shares.md").read_text()
    assert "| RIEKF-C | MEKF-C |" in shares


def test_plot_trajectory_draws_a_filter_beside_the_batch(tmp_path):
    log = gyro_velocity_log(tmp_path)
    run(BINARY, "slam", f"--data={log}", f"--output={tmp_path / 'b.tum'}",
        f"--truth_output={tmp_path / 't.tum'}", f"--sigma_output={tmp_path / 's.csv'}")
    run(BINARY, "filter", f"--data={log}", f"--output={tmp_path / 'f.tum'}")
    run(sys.executable, os.path.join(SCRIPTS, "plot_trajectory.py"), str(tmp_path / "b.tum"),
        str(tmp_path / "t.tum"), "--sigmas", str(tmp_path / "s.csv"), "--label", "batch",
        "--also", f"RIEKF-C={tmp_path / 'f.tum'}", "-o", str(tmp_path / "p.png"))
    assert (tmp_path / "p.png").stat().st_size > 0
    bad = subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_trajectory.py"),
                          str(tmp_path / "b.tum"), str(tmp_path / "t.tum"),
                          "--also", "no-equals-sign", "-o", str(tmp_path / "q.png")],
                         capture_output=True, text=True)
    assert bad.returncode != 0 and "expected NAME=FILE.tum" in bad.stderr
    assert not (tmp_path / "q.png").exists()
