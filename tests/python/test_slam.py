"""Batch SLAM, the simulators and the Monte Carlo runs from Python equal the
command line's (the same written estimates, byte for byte); options of the other
model and bad logs raise with the command line's message; Ctrl-C stops a long
solve and a Monte Carlo run with KeyboardInterrupt."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import lieslam

BINARY = os.environ.get("LIESLAM_BINARY", "")


def cli(*args):
    return subprocess.run([BINARY, *args], check=True, capture_output=True,
                          text=True).stdout


def test_simulators_equal_the_command_line(tmp_path):
    lieslam.simulate(duration=2, num_landmarks=6, seed=4).write(
        str(tmp_path / "python.log"))
    cli("simulate", "--duration=2", "--num_landmarks=6", "--seed=4",
        f"--out={tmp_path / 'cli.log'}")
    assert ((tmp_path / "python.log").read_text() ==
            (tmp_path / "cli.log").read_text())
    lieslam.simulate_gyro_velocity(duration=3, seed=5).write(
        str(tmp_path / "python_gv.log"))
    cli("simulate", "--model=gyro_velocity", "--duration=3", "--seed=5",
        f"--out={tmp_path / 'cli_gv.log'}")
    assert ((tmp_path / "python_gv.log").read_text() ==
            (tmp_path / "cli_gv.log").read_text())


@pytest.mark.parametrize("approach,init", [(1, "dead_reckoning"),
                                           (4, "incremental"),
                                           (2, "filter"),
                                           (6, "compare")])
def test_imu_solve_equals_the_command_line(tmp_path, approach, init):
    log = tmp_path / "imu.log"
    lieslam.simulate(duration=3, seed=2).write(str(log))
    result = lieslam.slam(str(log), approach=approach, init=init)
    assert isinstance(result, lieslam.ImuSlamResult)
    result.write(str(tmp_path / "python.csv"))
    out = cli("slam", f"--data={log}", f"--approach={approach}",
              f"--init={init}", f"--output={tmp_path / 'cli.csv'}")
    assert ((tmp_path / "python.csv").read_text() ==
            (tmp_path / "cli.csv").read_text())
    assert f"final cost {result.final_cost:.12g} " in out
    assert result.converged and result.accuracy is not None
    assert result.states.shape == (301, 16)
    assert result.state_errors is not None
    assert result.state_errors.shape == (301, 5)
    # The per-state attitude errors give the printed attitude RMSE.
    rmse = np.sqrt(np.mean(result.state_errors[:, 0] ** 2))
    assert rmse == pytest.approx(result.accuracy.attitude_rmse_deg, rel=1e-12)
    assert len(result.starts) == (3 if init == "compare" else 1)


@pytest.mark.parametrize("landmarks,measurement", [("known", "stereo"),
                                                   ("estimated", "relative")])
def test_gyro_velocity_solve_equals_the_command_line(tmp_path, landmarks,
                                                     measurement):
    log = tmp_path / "gv.log"
    lieslam.simulate_gyro_velocity(duration=4, seed=6).write(str(log))
    data = lieslam.read_log(str(log))
    assert isinstance(data, lieslam.GyroVelocityDataset)
    result = lieslam.slam(data, landmarks=landmarks, measurement=measurement,
                          perturbation="left", window=(5, 40))
    result.write_tum(str(tmp_path / "python.tum"))
    result.write_sigmas(str(tmp_path / "python_sigma.csv"))
    out = cli("slam", f"--data={log}", f"--landmarks={landmarks}",
              f"--measurement={measurement}", "--perturbation=left",
              "--window=5:40", f"--output={tmp_path / 'cli.tum'}",
              f"--sigma_output={tmp_path / 'cli_sigma.csv'}")
    assert ((tmp_path / "python.tum").read_text() ==
            (tmp_path / "cli.tum").read_text())
    # The marginals come from CHOLMOD's supernodal factor and the dense BLAS
    # kernels, whose last bits here differ between the interpreter and the
    # command's process (measured up to 2e-15 relative) though the estimate
    # above is identical: 1e-12 leaves a thousandfold margin.
    python_sigmas = np.loadtxt(tmp_path / "python_sigma.csv", delimiter=",",
                               skiprows=2)
    cli_sigmas = np.loadtxt(tmp_path / "cli_sigma.csv", delimiter=",",
                            skiprows=2)
    np.testing.assert_allclose(python_sigmas, cli_sigmas, rtol=1e-12, atol=0)
    assert f"-> {result.final_cost:.12g} after" in out
    assert result.states.shape == (36, 7) and result.sigmas.shape == (36, 6)
    assert result.accuracy is not None
    assert (f"estimate:        attitude RMSE "
            f"{result.accuracy.attitude_rmse_deg:8.4f} deg") in out
    assert len(result.times) == 36


def test_options_of_the_other_model_and_bad_input_raise(tmp_path):
    imu = lieslam.simulate(duration=1)
    with pytest.raises(ValueError, match="landmarks is for gyro-velocity"):
        lieslam.slam(imu, landmarks="known")
    gyro_velocity = lieslam.simulate_gyro_velocity(duration=1)
    with pytest.raises(ValueError, match="approach is for IMU data"):
        lieslam.slam(gyro_velocity, approach=2)
    with pytest.raises(ValueError, match="approach must be 1..6"):
        lieslam.slam(imu, approach=7)
    with pytest.raises(ValueError, match="--solver must be"):
        lieslam.slam(imu, solver="newton")
    with pytest.raises(TypeError, match="log path, an ImuDataset"):
        lieslam.slam(3)
    log = tmp_path / "imu.log"
    imu.write(str(log))
    lines = log.read_text().splitlines()
    line = next(i for i, text in enumerate(lines) if text.startswith("imu "))
    lines[line] = "imu 0.01 x 0 0 0 0 0"
    log.write_text("\n".join(lines) + "\n")
    with pytest.raises(lieslam.InputError, match=rf"imu\.log:{line + 1}: "):
        lieslam.read_log(str(log))
    with pytest.raises(lieslam.InputError, match=rf"imu\.log:{line + 1}: "):
        lieslam.slam(str(log))
    message = subprocess.run([BINARY, "slam", f"--data={log}"],
                             capture_output=True, text=True).stderr
    with pytest.raises(lieslam.InputError) as raised:
        lieslam.read_log(str(log))
    assert str(raised.value) in message


def strip_times(records):
    return [tuple(row)[:-1] for row in records]  # time_s is the last column


def test_montecarlo_equals_the_command_line_and_merges(tmp_path):
    options = dict(sweep="gyro", levels="0.1:0.1:0.2", trials=2,
                   approaches="1,4", jacobians="exact", duration=2)
    whole = lieslam.montecarlo(str(tmp_path / "whole"), **options)
    assert whole.run.finished and whole.summary is not None
    assert len(whole.trials) == 2 * 2 * 2
    assert set(whole.trials.approach) == {1, 4}
    cli("montecarlo", "--sweep=gyro", "--levels=0.1:0.1:0.2", "--trials=2",
        "--approaches=1,4", "--jacobians=exact", "--duration=2",
        f"--out={tmp_path / 'cli'}")
    cli_trials = lieslam.read_csv_records(str(tmp_path / "cli/trials.csv"))
    assert strip_times(whole.trials) == strip_times(cli_trials)
    shards = [str(tmp_path / f"shard{i}") for i in range(2)]
    for i, shard in enumerate(shards):
        lieslam.run_montecarlo(shard, shard=(i, 2), **options)
    lieslam.montecarlo_merge(str(tmp_path / "merged"), shards)
    merged = lieslam.read_csv_records(str(tmp_path / "merged/trials.csv"))
    assert strip_times(merged) == strip_times(whole.trials)
    with pytest.raises(ValueError, match="shard must be"):
        lieslam.run_montecarlo(str(tmp_path / "bad"), shard=(2, 2))


INTERRUPTED = """
import sys
import lieslam
if sys.argv[1] == "slam":
    data = lieslam.simulate(duration=400, noise_scale=3, seed=1)
    print("solving", flush=True)
    lieslam.slam(data, max_iterations=100000)
else:
    print("solving", flush=True)
    lieslam.run_montecarlo(sys.argv[2], sweep="gyro", trials=100000,
                           duration=2)
print("finished", flush=True)
"""


@pytest.mark.parametrize("what", ["slam", "montecarlo"])
def test_ctrl_c_interrupts_with_keyboard_interrupt(tmp_path, what):
    # slam: 40,001 states, an iteration takes about a second; montecarlo:
    # 100,000 trials of 0.2 s. SIGINT arrives mid-run either way.
    script = tmp_path / "run.py"
    script.write_text(INTERRUPTED)
    out_dir = tmp_path / "mc"
    process = subprocess.Popen(
        [sys.executable, str(script), what, str(out_dir)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "solving"
    time.sleep(3)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert "finished" not in out
    assert "KeyboardInterrupt" in err
    # Python re-raises SIGINT at exit after an uncaught KeyboardInterrupt;
    # an abort would be SIGABRT's status.
    assert process.returncode == -signal.SIGINT
    if what == "montecarlo":
        # The trials finished before the stop are on disk, whole.
        rows = (out_dir / "trials.csv").read_text().splitlines()
        assert len(rows) > 1 and all(row.count(",") == rows[0].count(",")
                                     for row in rows)
