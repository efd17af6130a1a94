"""IMU preintegration from Python (docs/THEORY.md section 11): the array loop
equals the per-sample one, the covariance, the bias Jacobian, the left-tangent
covariance and the prediction against their definitions in numpy; bad samples
raise and change nothing; the continuous simulator is deterministic and equals
the command line's; slam on keyframes converges to the per-sample solve's
accuracy with every preintegrated error, equals `lieslam slam --keyframes`
and stops at Ctrl-C."""
import copy
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import lieslam

BINARY = os.environ.get("LIESLAM_BINARY", "")
NOISE = lieslam.ImuNoiseDensity(0.005, 0.005, 0.0005, 0.0005)
GRAVITY = np.array([0.0, 0.0, -9.81])
KINDS = [lieslam.ImuPreintegration, lieslam.ForsterPreintegration]


def cli(*args):
    return subprocess.run([BINARY, *args], check=True, capture_output=True,
                          text=True).stdout


def samples(n=100, seed=3):
    """n samples near 100 Hz with 40% jitter of dt, rates of about 1 rad/s
    per axis and specific forces of about 2 m/s^2 around 1 g."""
    rng = np.random.default_rng(seed)
    dt = 0.01 * (1 + 0.4 * (rng.random(n) - 0.5))
    gyro = rng.normal(0.0, 1.0, (n, 3))
    accel = rng.normal(0.0, 2.0, (n, 3)) + [0.0, 0.0, 9.81]
    return dt, gyro, accel


BG = np.array([0.01, -0.02, 0.03])
BA = np.array([0.1, -0.05, 0.02])


def integrated(kind, dt, gyro, accel, bg=BG, ba=BA):
    p = kind(bg, ba, NOISE)
    p.integrate_many(dt, gyro, accel)
    return p


def outputs(p):
    """Everything a preintegration computes, as arrays."""
    if isinstance(p, lieslam.ImuPreintegration):
        deltas = [p.delta.storage(), p.left_tangent_covariance()]
    else:
        deltas = [p.delta_rotation, p.delta_velocity, p.delta_position]
    return deltas + [p.covariance, p.bias_jacobian, np.array([p.elapsed])]


@pytest.mark.parametrize("kind", KINDS)
def test_integrate_many_equals_integrate(kind):
    dt, gyro, accel = samples()
    one = kind(BG, BA, NOISE)
    for k in range(len(dt)):
        one.integrate(dt[k], gyro[k], accel[k])
    # Column-major and strided arrays are read as numpy reads them.
    many = kind(BG, BA, NOISE)
    many.integrate_many(list(dt[:40]), np.asfortranarray(gyro[:40]),
                        accel[:40].tolist())
    many.integrate_many(dt[40:], gyro[40:], np.hstack([accel, accel])[40:, :3])
    assert one.num_samples == many.num_samples == len(dt)
    for a, b in zip(outputs(one), outputs(many)):
        np.testing.assert_array_equal(a, b)  # the same C++ steps, bit for bit
    assert one.elapsed == pytest.approx(dt.sum(), rel=1e-14)
    np.testing.assert_array_equal(one.gyro_bias, BG)
    np.testing.assert_array_equal(one.accel_bias, BA)


@pytest.mark.parametrize("kind", KINDS)
def test_covariance_is_symmetric_positive_definite(kind):
    for n in (2, 10, 100):
        p = integrated(kind, *samples(n))
        covariance = p.covariance
        assert covariance.shape == (15, 15) and p.bias_jacobian.shape == (9, 6)
        # Built from lower triangles mirrored: symmetric exactly.
        np.testing.assert_array_equal(covariance, covariance.T)
        np.linalg.cholesky(covariance)  # raises unless positive definite
        assert np.linalg.eigvalsh(covariance).min() > 0


def so3_log(rotation):
    angle = np.arccos(np.clip((np.trace(rotation) - 1) / 2, -1.0, 1.0))
    axis = np.array([rotation[2, 1] - rotation[1, 2],
                     rotation[0, 2] - rotation[2, 0],
                     rotation[1, 0] - rotation[0, 1]]) / 2
    return axis if angle < 1e-12 else axis * angle / np.sin(angle)


def error_between(p, q):
    """The error of q in p's convention: Log(Upsilon_p^-1 Upsilon_q) (right
    tangent) or Forster's [Log(dR_p^T dR_q); dv_q - dv_p; dp_q - dp_p]."""
    if isinstance(p, lieslam.ImuPreintegration):
        return (p.delta.inverse() @ q.delta).log()
    return np.concatenate([so3_log(p.delta_rotation.T @ q.delta_rotation),
                           q.delta_velocity - p.delta_velocity,
                           q.delta_position - p.delta_position])


@pytest.mark.parametrize("kind", KINDS)
def test_bias_jacobian_equals_central_differences_of_reintegration(kind):
    p = integrated(kind, *samples())
    h = 1e-4
    numeric = np.zeros((9, 6))
    for i in range(6):
        step = np.zeros(6)
        step[i] = h
        ends = []
        for sign in (1, -1):
            q = copy.copy(p)
            q.reintegrate(BG + sign * step[:3], BA + sign * step[3:])
            ends.append(error_between(p, q))
        numeric[:, i] = (ends[0] - ends[1]) / (2 * h)
    # Central differences: truncation O(h^2) times the third bias derivative
    # (measured 1.4e-10 invariant and 4.2e-9 Forster at h = 1e-4, shrinking
    # 100x per 10x smaller h) plus rounding O(eps |error| / h) ~ 1e-11; the
    # Jacobian's entries reach 5 over this 1 s, 6 rad/s interval. 1e-7 leaves
    # a 25x margin over the larger, while a missing term would be of order
    # 1e-3 or more.
    np.testing.assert_allclose(numeric, p.bias_jacobian, rtol=0, atol=1e-7)
    # Re-integration moves the linearization point and back.
    q = copy.copy(p)
    q.reintegrate(BG + 0.01, BA - 0.02)
    np.testing.assert_array_equal(q.gyro_bias, BG + 0.01)
    assert not np.array_equal(q.covariance, p.covariance)
    q.reintegrate(BG, BA)
    for a, b in zip(outputs(p), outputs(q)):
        np.testing.assert_array_equal(a, b)
    assert q.num_samples == p.num_samples


def test_corrected_delta_is_the_first_order_correction():
    p = integrated(lieslam.ImuPreintegration, *samples())
    d = np.array([1e-3, -2e-3, 1e-3, 1e-2, 2e-2, -1e-2])
    corrected = p.corrected_delta(BG + d[:3], BA + d[3:])
    expected = p.delta @ lieslam.SE23.exp(p.bias_jacobian @ d)
    np.testing.assert_allclose(corrected.storage(), expected.storage(),
                               rtol=0, atol=1e-14)
    # predict applies the same correction to X_i's biases:
    # X_j = (C, v + g T, r + T v + g T^2 / 2) corrected_delta(b_i).
    x_i = np.concatenate([lieslam.SO3.exp(np.array([0.1, 0.2, -0.3])).storage(),
                          [1.0, 2.0, 3.0], [1.0, -2.0, 0.5],
                          BG + d[:3], BA + d[3:]])
    t = p.elapsed
    start = np.concatenate([x_i[:4], x_i[4:7] + GRAVITY * t,
                            x_i[7:10] + t * x_i[4:7] + GRAVITY * t**2 / 2])
    expected = lieslam.SE23.from_storage(start) @ corrected
    np.testing.assert_allclose(p.predict(x_i, GRAVITY)[:10], expected.storage(),
                               rtol=0, atol=1e-13)
    # A small change needs no re-integration, a large one does
    # (THEORY.md 11.4: |c|^2 / 2 against 10% of the smallest sigma).
    assert not p.needs_reintegration(BG + 1e-6, BA + 1e-6)
    assert p.needs_reintegration(BG + 0.5, BA + 0.5)
    assert not p.needs_reintegration(BG + 0.5, BA + 0.5, fraction=1e9)


def test_left_tangent_covariance_is_the_adjoint_congruence():
    p = integrated(lieslam.ImuPreintegration, *samples())
    adjoint = np.eye(15)
    adjoint[:9, :9] = p.delta.adjoint()
    expected = adjoint @ p.covariance @ adjoint.T
    left = p.left_tangent_covariance()
    # The same products summed in another order: relative 1e-12 of the
    # largest entry is a thousand times their rounding.
    np.testing.assert_allclose(left, expected, rtol=0,
                               atol=1e-12 * np.abs(expected).max())
    np.testing.assert_array_equal(left[9:, 9:], p.covariance[9:, 9:])


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def rk4(state, dt, gyro, accel, substeps=50):
    """The model C' = C (u1 + b_g)^, v' = C (u2 + b_a) + g, r' = v with each
    sample's input held constant over its dt, by classical Runge-Kutta."""
    rotation = lieslam.SO3.from_storage(state[:4]).matrix()
    v, r = state[4:7].copy(), state[7:10].copy()
    for k in range(len(dt)):
        w, a, h = gyro[k] + state[10:13], accel[k] + state[13:16], dt[k] / substeps

        def f(c, v):
            return c @ hat(w), c @ a + GRAVITY, v

        for _ in range(substeps):
            k1 = f(rotation, v)
            k2 = f(rotation + h / 2 * k1[0], v + h / 2 * k1[1])
            k3 = f(rotation + h / 2 * k2[0], v + h / 2 * k2[1])
            k4 = f(rotation + h * k3[0], v + h * k3[1])
            rotation = rotation + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            v, r = (v + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]),
                    r + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]))
    return rotation, v, r


def test_predict_on_noise_free_samples():
    dt, gyro, accel = samples()
    x_i = lieslam.ExtendedPoseBias.exp(np.concatenate(
        [[0.3, -0.2, 0.5], [1.0, 2.0, -0.5], [3.0, -1.0, 2.0], BG, BA]))
    state = x_i.storage()
    rotation, v, r = rk4(state, dt, gyro, accel)
    errors = {}
    for kind in KINDS:
        # X_i's biases are the linearization biases: no bias correction.
        p = integrated(kind, dt, gyro, accel)
        y = p.predict(state, GRAVITY)
        assert y.shape == (16,)
        np.testing.assert_array_equal(p.predict(x_i, GRAVITY).storage(), y)
        np.testing.assert_array_equal(p.predict(state), y)  # default g
        np.testing.assert_array_equal(y[10:], state[10:])  # biases carried
        rotation_error = np.linalg.norm(
            lieslam.SO3.from_storage(y[:4]).matrix() - rotation)
        assert rotation_error < 1e-12  # both integrate the rotation exactly
        errors[kind] = max(np.linalg.norm(y[4:7] - v), np.linalg.norm(y[7:10] - r))
    # RK4 on 0.2 ms steps is exact to ~1e-14 here; the invariant form is
    # exact for inputs constant over each sample (THEORY.md 11.1).
    assert errors[lieslam.ImuPreintegration] < 1e-11
    # Forster's sums hold each sample's rotation at its start: first order
    # in the sample length, so splitting every sample in two halves the error.
    assert 1e-4 < errors[lieslam.ForsterPreintegration] < 1e-2
    half = integrated(lieslam.ForsterPreintegration, np.repeat(dt / 2, 2),
                      np.repeat(gyro, 2, axis=0), np.repeat(accel, 2, axis=0))
    y = half.predict(state, GRAVITY)
    half_error = max(np.linalg.norm(y[4:7] - v), np.linalg.norm(y[7:10] - r))
    assert half_error / errors[lieslam.ForsterPreintegration] == pytest.approx(
        0.5, abs=0.05)


def test_predict_follows_the_noise_free_continuous_simulation():
    data = lieslam.simulate_continuous(duration=1, imu_rate=1000,
                                       measurement_rate=10, noise_scale=0)
    dt, gyro, accel = data.inputs
    truth = data.true_states
    assert dt.shape == (1000,) and gyro.shape == accel.shape == (1000, 3)
    # Noise-free: constant biases, which predict carries over.
    np.testing.assert_array_equal(truth[0, 10:], truth[-1, 10:])
    p = lieslam.ImuPreintegration(truth[0, 10:13], truth[0, 13:16],
                                  data.noise_density)
    p.integrate_many(dt, gyro, accel)
    y = p.predict(truth[0], GRAVITY)
    # The samples are interval means of a continuous truth, which the model
    # holds constant: over 1 s at 1 kHz the predicted state is within
    # millimetres and milliradians of the truth.
    rotation = lieslam.SO3.from_storage(y[:4])
    true_rotation = lieslam.SO3.from_storage(truth[-1, :4])
    assert np.linalg.norm((rotation.inverse() @ true_rotation).log()) < 1e-3
    assert np.linalg.norm(y[4:7] - truth[-1, 4:7]) < 1e-2
    assert np.linalg.norm(y[7:10] - truth[-1, 7:10]) < 1e-2


@pytest.mark.parametrize("kind", KINDS)
def test_bad_samples_raise_and_change_nothing(kind):
    p = integrated(kind, *samples(20))
    before = outputs(p)
    bad = [(0.0, [0, 0, 0], [0, 0, 9.81], "sample dt must be positive"),
           (-0.01, [0, 0, 0], [0, 0, 9.81], "sample dt must be positive"),
           (float("nan"), [0, 0, 0], [0, 0, 9.81], "sample dt must be positive"),
           (float("inf"), [0, 0, 0], [0, 0, 9.81], "sample dt must be positive"),
           (0.01, [0, float("nan"), 0], [0, 0, 9.81], "sample values must be finite"),
           (0.01, [0, 0, 0], [0, 0, float("inf")], "sample values must be finite")]
    for dt, gyro, accel, message in bad:
        with pytest.raises(ValueError, match=message):
            p.integrate(dt, gyro, accel)
        assert p.num_samples == 20
    dt, gyro, accel = samples(5)
    gyro[3, 1] = np.nan
    with pytest.raises(ValueError, match="row 3: sample values must be finite"):
        p.integrate_many(dt, gyro, accel)
    dt[1] = 0
    with pytest.raises(ValueError, match="row 1: sample dt must be positive"):
        p.integrate_many(dt, gyro, accel)
    with pytest.raises(ValueError, match="the same n"):
        p.integrate_many(dt[:4], gyro, accel)
    assert p.num_samples == 20
    for a, b in zip(before, outputs(p)):
        np.testing.assert_array_equal(a, b)


def densities(noise):
    assert noise is not None
    return (noise.gyro_density, noise.accel_density, noise.gyro_random_walk,
            noise.accel_random_walk)


def test_noise_density_checks_its_values():
    assert densities(NOISE) == (0.005, 0.005, 0.0005, 0.0005)
    assert NOISE.gyro_sample_variance(0.01) == pytest.approx(0.005**2 / 0.01)
    assert NOISE.accel_bias_step_variance(0.01) == pytest.approx(0.0005**2 * 0.01)
    with pytest.raises(ValueError, match="gyroscope noise density must be "
                       "positive and finite, got 0"):
        lieslam.ImuNoiseDensity(0, 0.005, 0.0005, 0.0005)
    with pytest.raises(ValueError, match="accelerometer random walk must be "
                       "positive and finite"):
        lieslam.ImuNoiseDensity(0.005, 0.005, 0.0005, float("nan"))
    # The thesis's per-sample noise at 100 Hz (s sqrt(dt)) is the continuous
    # simulator's default density, up to the rounding of 0.05 * 0.1.
    thesis = lieslam.ImuNoiseDensity.from_per_sample(0.05, 0.05, 0.005, 0.005,
                                                     0.01)
    assert densities(thesis) == pytest.approx(densities(
        lieslam.simulate_continuous(duration=1).noise_density), rel=1e-15)
    assert lieslam.noise_density_of(lieslam.simulate(duration=1)) == thesis
    assert lieslam.noise_density_of(lieslam.simulate_continuous(
        duration=1, noise_density=NOISE)) == NOISE


def test_simulate_continuous_is_deterministic(tmp_path):
    options = dict(duration=2, imu_rate=200, num_landmarks=6, seed=4,
                   time_jitter=0.2, drop_probability=0.05,
                   noise_density=lieslam.ImuNoiseDensity(0.004, 0.006,
                                                         0.0004, 0.0006))
    a = lieslam.simulate_continuous(**options)
    b = lieslam.simulate_continuous(**options)
    a.write(str(tmp_path / "a.log"))
    b.write(str(tmp_path / "b.log"))
    assert (tmp_path / "a.log").read_text() == (tmp_path / "b.log").read_text()
    for x, y in zip(a.inputs, b.inputs):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(a.true_states, b.true_states)
    assert a.noise_density == options["noise_density"]
    assert a.num_states < 401  # samples were dropped
    assert len(a.times) == a.num_states
    assert a.times[-1] == pytest.approx(2.0, abs=1e-12)
    other = lieslam.simulate_continuous(**{**options, "seed": 5})
    assert not np.array_equal(other.true_states, a.true_states)
    # The log keeps the densities; the thesis simulator states none.
    assert lieslam.read_log(str(tmp_path / "a.log")).noise_density == \
        options["noise_density"]
    assert lieslam.simulate(duration=1).noise_density is None
    with pytest.raises(ValueError, match="substeps"):
        lieslam.simulate_continuous(substeps=0)


def test_simulate_continuous_equals_the_command_line(tmp_path):
    lieslam.simulate_continuous(duration=2, num_landmarks=6, seed=4,
                                time_jitter=0.1).write(str(tmp_path / "py.log"))
    cli("simulate", "--simulator=continuous", "--duration=2",
        "--num_landmarks=6", "--seed=4", "--time_jitter=0.1",
        f"--out={tmp_path / 'cli.log'}")
    assert (tmp_path / "py.log").read_text() == (tmp_path / "cli.log").read_text()


@pytest.fixture(scope="module")
def continuous_run():
    data = lieslam.simulate_continuous(duration=4)
    return data, lieslam.slam(data)


@pytest.mark.parametrize("preintegration,approach,expected",
                         [(None, 1, "left"), (None, 3, "right"),
                          ("left", 1, "left"), ("right", 1, "right"),
                          ("forster", 1, "forster")])
def test_keyframe_slam_reaches_the_per_sample_accuracy(
        continuous_run, preintegration, approach, expected):
    data, per_sample = continuous_run
    result = lieslam.slam(data, approach=approach, keyframes="every:10",
                          preintegration=preintegration)
    assert isinstance(result, lieslam.ImuKeyframeSlamResult)
    assert result.converged and result.preintegration == expected
    assert result.schedule == "every:10" and result.solves >= 1
    assert result.reintegrated_intervals >= 0
    keyframes = result.keyframes
    assert keyframes[0] == 0 and keyframes[-1] == data.num_states - 1
    assert keyframes == sorted(set(keyframes))
    assert result.states.shape == (len(keyframes), 16)
    assert result.times == [data.times[k] for k in keyframes]
    assert result.landmarks.shape == (data.num_landmarks, 3)
    assert result.start == "dead_reckoning" and len(result.starts) == 1
    assert result.final_cost < result.initial_cost
    # Against the per-sample solve at the same states: within 20% (measured
    # 0.88 to 1.02 of it on this run).
    accuracy = result.accuracy
    assert accuracy is not None
    errors = per_sample.state_errors
    assert errors is not None
    for ours, column in [(accuracy.attitude_rmse_deg, 0),
                         (accuracy.velocity_rmse, 1),
                         (accuracy.position_rmse, 2)]:
        theirs = np.sqrt(np.mean(errors[keyframes, column] ** 2))
        assert ours == pytest.approx(theirs, rel=0.2)


def test_invariant_errors_reach_one_optimum(continuous_run):
    data, _ = continuous_run
    left = lieslam.slam(data, keyframes="every:10", preintegration="left")
    right = lieslam.slam(data, keyframes="every:10", preintegration="right")
    # One cost at the linearization bias, a second-order difference in the
    # bias correction away from it (THEORY.md 11.4): measured 5e-7 relative.
    assert left.final_cost == pytest.approx(right.final_cost, rel=1e-5)
    np.testing.assert_allclose(left.states[:, 4:], right.states[:, 4:],
                               rtol=0, atol=1e-4)


def test_keyframe_slam_equals_the_command_line(tmp_path):
    log = tmp_path / "continuous.log"
    lieslam.simulate_continuous(duration=3, seed=2).write(str(log))
    result = lieslam.slam(str(log), approach=3, keyframes="dt:0.05",
                          preintegration="forster")
    result.write(str(tmp_path / "python.csv"))
    out = cli("slam", f"--data={log}", "--approach=3", "--keyframes=dt:0.05",
              "--preintegration=forster", f"--output={tmp_path / 'cli.csv'}")
    assert ((tmp_path / "python.csv").read_text() ==
            (tmp_path / "cli.csv").read_text())
    assert f"final cost {result.final_cost:.12g} " in out
    assert f"{len(result.keyframes)} of " in out


def test_bad_keyframe_options_raise():
    data = lieslam.simulate_continuous(duration=1)
    with pytest.raises(ValueError, match="^--keyframes: ") as raised:
        lieslam.slam(data, keyframes="every:0")
    assert "every:" in str(raised.value)
    for bad in ("every:x", "dt:", "often", ""):
        with pytest.raises(ValueError, match="--keyframes"):
            lieslam.slam(data, keyframes=bad)
    with pytest.raises(ValueError, match="preintegration must be left, right "
                       "or forster, got 'euler'"):
        lieslam.slam(data, keyframes="every:10", preintegration="euler")
    with pytest.raises(ValueError, match="preintegration needs keyframes"):
        lieslam.slam(data, preintegration="left")
    with pytest.raises(ValueError, match="--init must be dead_reckoning, "
                       "incremental, filter or truth, got 'compare'"):
        lieslam.slam(data, keyframes="every:10", init="compare")
    with pytest.raises(ValueError, match="approach must be 1..6"):
        lieslam.slam(data, keyframes="every:10", approach=0)
    gyro_velocity = lieslam.simulate_gyro_velocity(duration=1)
    with pytest.raises(ValueError, match="keyframes is for IMU data"):
        lieslam.slam(gyro_velocity, keyframes="every:10")
    with pytest.raises(ValueError, match="preintegration is for IMU data"):
        lieslam.slam(gyro_velocity, preintegration="left")


INTERRUPTED = """
import lieslam
data = lieslam.simulate_continuous(duration=400, noise_scale=3, substeps=1)
print("solving", flush=True)
lieslam.slam(data, keyframes="every:2", max_iterations=100000)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_the_keyframe_solve(tmp_path):
    # 20,001 keyframes: the problem takes seconds to build and an iteration
    # about a second, so SIGINT arrives mid-solve.
    script = tmp_path / "run.py"
    script.write_text(INTERRUPTED)
    process = subprocess.Popen([sys.executable, str(script)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    assert process.stdout.readline().strip() == "solving"
    time.sleep(3)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert "finished" not in out
    assert "KeyboardInterrupt" in err
    assert process.returncode == -signal.SIGINT


def test_keyframe_slam_every_start_reaches_the_truth_optimum():
    data = lieslam.simulate_continuous(duration=6, substeps=10)
    costs = {}
    for init in ("truth", "incremental", "dead_reckoning", "filter"):
        result = lieslam.slam(data, keyframes="dt:0.1", init=init, window_lag=1,
                              solver="gauss_newton")
        assert result.converged and result.start == init
        costs[init] = result.final_cost
    assert lieslam.slam(data, keyframes="dt:0.1", init="incremental",
                        window_lag=1).starts[0].windows == 7
    for init in ("incremental", "dead_reckoning", "filter"):
        assert abs(costs[init] - costs["truth"]) <= 1e-9 * costs["truth"]


def test_array_properties_are_copies():
    p = lieslam.ImuPreintegration(np.zeros(3), np.zeros(3), NOISE)
    dt, gyro, accel = samples(4)
    p.integrate_many(dt[:3], gyro[:3], accel[:3])
    covariance, jacobian = p.covariance, p.bias_jacobian
    before = covariance.copy(), jacobian.copy()
    p.integrate(dt[3], gyro[3], accel[3])
    assert np.array_equal(covariance, before[0])
    assert np.array_equal(jacobian, before[1])
    assert not np.array_equal(p.covariance, covariance)
