"""Recorded IMU folders from Python: read_recording, draw_fixes and
solve_recording give the command line's numbers as arrays, and bad input
raises lieslam.InputError with the command line's message."""
import os
import subprocess

import numpy as np
import pytest

import lieslam


def sequence(name):
    folder = os.path.join(os.environ.get("LIESLAM_DATA", ""), "euroc", name)
    if not os.path.exists(os.path.join(folder, "mav0", "imu0", "data.csv")):
        pytest.skip(f"{folder} is absent")
    return folder


def still_folder(root):
    """A still IMU at 200 Hz for 4 s with its ground truth."""
    mav0 = root / "seq" / "mav0"
    (mav0 / "imu0").mkdir(parents=True)
    (mav0 / "state_groundtruth_estimate0").mkdir()
    (mav0 / "imu0" / "sensor.yaml").write_text(
        "gyroscope_noise_density: 1.7e-04\ngyroscope_random_walk: 2.0e-05\n"
        "accelerometer_noise_density: 2.0e-3\naccelerometer_random_walk: 3.0e-3\n")
    imu = ["#timestamp [ns],wx,wy,wz,ax,ay,az"]
    truth = ["#timestamp,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz"]
    for k in range(801):
        t = 1000000000000 + 5000000 * k
        imu.append(f"{t},0.001,-0.002,0.003,0,0,9.81")
        truth.append(f"{t},1,2,3,1,0,0,0,0,0,0,0.001,-0.002,0.003,0,0,0")
    (mav0 / "imu0" / "data.csv").write_text("\n".join(imu) + "\n")
    (mav0 / "state_groundtruth_estimate0" / "data.csv").write_text(
        "\n".join(truth) + "\n")
    return str(root / "seq")


def test_read_draw_and_solve_a_small_folder(tmp_path):
    folder = still_folder(tmp_path)
    recording = lieslam.read_recording(folder)
    assert recording["t_ns"].dtype == np.int64
    assert recording["gyro"].shape == (801, 3)
    assert recording["truth"]["kind"] == "state"
    fixes = str(tmp_path / "fixes.csv")
    assert lieslam.draw_fixes(folder, fixes, rate_hz=10, seed=3) == 41
    result = lieslam.solve_recording(folder, [fixes])
    assert result["converged"]
    assert result["states"].shape == (41, 16)
    assert result["sigmas"].shape == (41, 15)
    assert result["start"]["heading_source"] == "none"
    assert result["smoother"]["evaluated"] == 41
    # Gyro bias of a still IMU: minus its mean rate (lieslam's convention).
    assert np.allclose(result["start"]["state"][0, 10:13], [-0.001, 0.002, -0.003])


def test_solve_matches_the_command_line(tmp_path):
    folder = sequence("V2_01_easy")
    fixes = os.path.join(folder, "fixes", "position_10hz_sigma0.02.csv")
    result = lieslam.solve_recording(folder, [fixes], solver="gauss_newton",
                                     imu_noise_scale=10, baselines=False)
    out = subprocess.run(
        [os.environ["LIESLAM_BINARY"], "slam", f"--data={folder}",
         f"--fixes={fixes}", "--solver=gauss_newton", "--imu_noise_scale=10",
         "--baselines=false"], check=True, capture_output=True, text=True).stdout
    row = next(line for line in out.splitlines() if line.startswith("smoother"))
    position = float(row.split()[3].split("/")[0])
    assert result["smoother"]["position_rmse"] == pytest.approx(position, abs=1e-4)
    assert result["smoother"]["position_rmse"] < 0.02


def test_noise_scale_takes_one_factor_or_four(tmp_path):
    folder = still_folder(tmp_path)
    fixes = str(tmp_path / "fixes.csv")
    lieslam.draw_fixes(folder, fixes)
    one = lieslam.solve_recording(folder, [fixes], imu_noise_scale=10,
                                  baselines=False)
    four = lieslam.solve_recording(folder, [fixes],
                                   imu_noise_scale=(10, 10, 10, 10),
                                   baselines=False)
    assert one["final_cost"] == four["final_cost"]
    for bad in ((1, 2), (1, 2, 3, 0), -1.0):
        with pytest.raises(ValueError, match="--imu_noise_scale must be S or"):
            lieslam.solve_recording(folder, [fixes], imu_noise_scale=bad)


def test_every_start_reaches_one_minimum(tmp_path):
    folder = still_folder(tmp_path)
    fixes = str(tmp_path / "fixes.csv")
    lieslam.draw_fixes(folder, fixes)
    costs = [lieslam.solve_recording(folder, [fixes], init=init,
                                     baselines=False)["final_cost"]
             for init in ("dead_reckoning", "filter", "incremental")]
    # Each converges (function tolerance 1e-12) on one well-posed problem.
    assert costs[1] == pytest.approx(costs[0], rel=1e-9)
    assert costs[2] == pytest.approx(costs[0], rel=1e-9)
    with pytest.raises(ValueError,
                       match="--init must be dead_reckoning, incremental or filter"):
        lieslam.solve_recording(folder, [fixes], init="truth")


def test_bad_input_raises_with_the_message(tmp_path):
    folder = still_folder(tmp_path)
    yaml = tmp_path / "seq" / "mav0" / "imu0" / "sensor.yaml"
    yaml.write_text(yaml.read_text().replace("3.0e-3", "0"))
    with pytest.raises(lieslam.InputError,
                       match="sensor.yaml:4: accelerometer_random_walk must be positive"):
        lieslam.read_recording(folder)
    with pytest.raises(ValueError, match="kind"):
        lieslam.draw_fixes(folder, str(tmp_path / "f.csv"), kind="velocity")
