"""The SE(3) filters from Python: filter_log equals `lieslam filter` (the same
TUM file), a step-by-step Se3Filter over the same simulated log reproduces its
estimate, and bad logs and options raise with the command line's message."""
import os
import subprocess

import numpy as np
import pytest

import lieslam

BINARY = os.environ.get("LIESLAM_BINARY", "")


def simulated_log(tmp_path):
    log = tmp_path / "f.log"
    subprocess.run([BINARY, "simulate", "--model=se3_landmarks",
                    "--duration=2", f"--out={log}"], check=True,
                   capture_output=True)
    return log


@pytest.mark.parametrize("name", ["liekf", "riekf", "mekf-l", "mekf-r"])
def test_filter_log_equals_the_command_line(tmp_path, name):
    log = simulated_log(tmp_path)
    result = lieslam.filter_log(str(log), filter=name)
    result.write_tum(str(tmp_path / "python.tum"))
    out = subprocess.run([BINARY, "filter", f"--data={log}", f"--filter={name}",
                          f"--output={tmp_path / 'cli.tum'}"], check=True,
                         capture_output=True, text=True).stdout
    assert ((tmp_path / "python.tum").read_text() ==
            (tmp_path / "cli.tum").read_text())
    assert f"attitude {result.attitude_rmse:.4g} rad" in out
    assert result.states.shape == (201, 7) and result.sigmas.shape == (201, 6)
    assert result.updates == 20


def test_a_step_by_step_filter_reproduces_the_log_pass(tmp_path):
    log = simulated_log(tmp_path)
    lines = [line.split() for line in log.read_text().splitlines()]
    noise = np.array([float(v) for v in next(l for l in lines if l[0] == "noise")[1:]])
    prior = [float(v) for v in next(l for l in lines if l[0] == "prior")[1:]]
    landmarks = np.array([[float(v) for v in l[2:]] for l in lines if l[0] == "landmark"])
    start = lieslam.SE3.from_storage(np.array(prior[:7]))
    f = lieslam.Se3Filter("riekf", start, np.diag(np.array(prior[7:]) ** 2))
    r = np.diag(noise[9:12])
    pending = []
    for line in lines:
        if line[0] == "gyrovel":
            if pending:
                f.update_landmarks(landmarks[[p[0] for p in pending]],
                                   np.array([p[1] for p in pending]), r)
                pending = []
            f.predict(np.array([float(v) for v in line[3:9]]), float(line[2]),
                      noise[:6])
        elif line[0] == "relpos":
            pending.append((int(line[2]), [float(v) for v in line[3:6]]))
    if pending:
        f.update_landmarks(landmarks[[p[0] for p in pending]],
                           np.array([p[1] for p in pending]), r)
    expected = lieslam.filter_log(str(log), filter="riekf").states[-1]
    np.testing.assert_array_equal(f.estimate.storage(), expected)


def test_bad_logs_and_options_raise(tmp_path):
    log = simulated_log(tmp_path)
    text = log.read_text().replace("relpos 10 3 ", "relpos 10 99 ", 1)
    bad = tmp_path / "bad.log"
    bad.write_text(text)
    with pytest.raises(lieslam.InputError, match=r"bad\.log:\d+: landmark 99 out of range"):
        lieslam.filter_log(str(bad))
    with pytest.raises(ValueError, match="--filter must be"):
        lieslam.filter_log(str(log), filter="ukf")
    with pytest.raises(ValueError, match="kind must be"):
        lieslam.Se3Filter("ukf", lieslam.SE3(), np.eye(6))


@pytest.mark.parametrize("name", ["mekf-c", "riekf-c", "mekf-rl", "riekf-rl"])
def test_stereo_filter_log_equals_the_command_line(tmp_path, name):
    log = tmp_path / "gv.log"
    subprocess.run([BINARY, "simulate", "--model=gyro_velocity", "--duration=3",
                    f"--out={log}"], check=True, capture_output=True)
    result = lieslam.stereo_filter_log(str(log), filter=name, window=(4, 30))
    result.write_tum(str(tmp_path / "python.tum"))
    out = subprocess.run([BINARY, "filter", f"--data={log}", f"--filter={name}",
                          "--window=4:30", f"--output={tmp_path / 'cli.tum'}"],
                         check=True, capture_output=True, text=True).stdout
    assert ((tmp_path / "python.tum").read_text() ==
            (tmp_path / "cli.tum").read_text())
    assert f"position RMSE {result.accuracy.position_rmse:8.5f} m" in out
    assert result.states.shape == (27, 7) and result.sigmas.shape == (27, 6)
    assert result.behind_camera == 0 and result.non_positive_disparity == 0
    assert (result.pseudo_noise is not None) == name.endswith("-rl")


def test_stereo_filter_log_refuses_bad_options(tmp_path):
    log = tmp_path / "gv.log"
    subprocess.run([BINARY, "simulate", "--model=gyro_velocity", "--duration=1",
                    f"--out={log}"], check=True, capture_output=True)
    with pytest.raises(ValueError, match="--filter must be mekf-c"):
        lieslam.stereo_filter_log(str(log), filter="riekf")
    with pytest.raises(ValueError, match="--pseudo_noise must be"):
        lieslam.stereo_filter_log(str(log), filter="riekf-rl", pseudo_noise="x")
    with pytest.raises(ValueError, match="is not inside the log's poses"):
        lieslam.stereo_filter_log(str(log), window=(0, 10000))
    bad = tmp_path / "bad.log"
    bad.write_text(log.read_text().replace("camera ", "camera x", 1))
    with pytest.raises(lieslam.InputError, match=f"{bad}:"):
        lieslam.stereo_filter_log(str(bad))


def test_update_stereo_steps_the_camera_filters(tmp_path):
    log = tmp_path / "gv.log"
    subprocess.run([BINARY, "simulate", "--model=gyro_velocity", "--duration=2",
                    f"--out={log}"], check=True, capture_output=True)
    data = lieslam.read_log(str(log))
    camera = data.camera
    truth = data.true_poses[0]
    pose = lieslam.SE3.from_storage(truth)
    # Two surveyed landmarks seen from the true first pose, one behind the
    # camera and one with a negative disparity.
    to_camera = (pose @ camera.camera_in_vehicle).inverse()
    landmarks = np.array(data.known_landmarks[:2])
    pixels = np.array([camera.project(to_camera.act(p)) for p in landmarks])
    behind = (pose @ camera.camera_in_vehicle).act(np.array([0.1, 0.0, -2.0]))
    bad = pixels[0].copy()
    bad[2] = bad[0] + 5.0
    f = lieslam.Se3Filter("riekf", pose, 0.01 * np.eye(6))
    skipped = f.update_stereo(camera, np.vstack([landmarks, behind, landmarks[0]]),
                              np.vstack([pixels, pixels[0], bad]), data.pixel_variances)
    assert skipped == (1, 1)
    assert np.allclose(f.estimate.log(), pose.log(), atol=1e-12)
    point = camera.pseudo_measurement(pixels[0])
    assert np.allclose(point, pose.inverse().act(landmarks[0]), atol=1e-9)
    assert camera.pseudo_measurement(bad) is None
    with pytest.raises(ValueError, match="as many rows"):
        f.update_stereo(camera, landmarks, pixels[:1], data.pixel_variances)
    with pytest.raises(ValueError, match="fu, fv and baseline"):
        lieslam.StereoCamera(0.0, 1.0, 0.0, 0.0, 0.2)
