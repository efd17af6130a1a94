# Type stubs of the extension module (python/*.cc) for editors and mypy. Arrays are float64 numpy arrays: storage and tangent
# vectors of the groups' sizes, N x size for the batch functions.
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

__version__: str

class InputError(ValueError): ...

class _Group:
    dof: int
    num_parameters: int
    def storage(self) -> Array: ...
    def matrix(self) -> Array: ...
    def log(self) -> Array: ...
    def adjoint(self) -> Array: ...
    @staticmethod
    def hat(xi: npt.ArrayLike) -> Array: ...
    @staticmethod
    def vee(matrix: npt.ArrayLike) -> Array: ...
    @staticmethod
    def jl(xi: npt.ArrayLike) -> Array: ...
    @staticmethod
    def jl_inv(xi: npt.ArrayLike) -> Array: ...
    @staticmethod
    def jr(xi: npt.ArrayLike) -> Array: ...
    @staticmethod
    def jr_inv(xi: npt.ArrayLike) -> Array: ...
    @staticmethod
    def exp_many(xi: npt.ArrayLike, out: Optional[Array] = ...) -> Array: ...
    @staticmethod
    def log_many(storage: npt.ArrayLike,
                 out: Optional[Array] = ...) -> Array: ...

class SO2(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> SO2: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> SO2: ...
    def inverse(self) -> SO2: ...
    def __matmul__(self, other: SO2) -> SO2: ...
    def act(self, p: npt.ArrayLike) -> Array: ...

class SE2(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> SE2: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> SE2: ...
    def inverse(self) -> SE2: ...
    def __matmul__(self, other: SE2) -> SE2: ...
    def act(self, p: npt.ArrayLike) -> Array: ...

class SO3(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> SO3: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> SO3: ...
    def inverse(self) -> SO3: ...
    def __matmul__(self, other: SO3) -> SO3: ...
    def act(self, p: npt.ArrayLike) -> Array: ...

class SE3(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> SE3: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> SE3: ...
    def inverse(self) -> SE3: ...
    def __matmul__(self, other: SE3) -> SE3: ...
    def act(self, p: npt.ArrayLike) -> Array: ...

class SE23(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> SE23: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> SE23: ...
    def inverse(self) -> SE23: ...
    def __matmul__(self, other: SE23) -> SE23: ...
    def act(self, p: npt.ArrayLike) -> Array: ...

class ExtendedPoseBias(_Group):
    def __init__(self) -> None: ...
    @staticmethod
    def from_storage(storage: npt.ArrayLike) -> ExtendedPoseBias: ...
    @staticmethod
    def exp(xi: npt.ArrayLike) -> ExtendedPoseBias: ...
    def inverse(self) -> ExtendedPoseBias: ...
    def __matmul__(self, other: ExtendedPoseBias) -> ExtendedPoseBias: ...

class Certificate:
    certified: bool
    lambda_min: float
    f: float
    f_sdp: float
    relative_gap: float
    rank: int
    f_vertices: float
    vertices_optimal: bool

class PoseGraphResult:
    initial_cost: float
    final_cost: float
    iterations: int
    converged: bool
    termination: str
    solve_time: float
    init_time: float
    summary_lines: List[str]
    ids: List[int]
    estimates: List[Array]
    edge_chi2: List[float]
    edge_inlier: List[bool]
    certificate: Optional[Certificate]
    same_optimum: bool
    def write_g2o(self, path: str) -> None: ...

def optimize_g2o(path: str, *, perturbation: str = ..., error: str = ...,
                 information: str = ..., robust: str = ...,
                 robust_width: float = ..., init: Optional[str] = ...,
                 max_iterations: int = ..., threads: int = ...,
                 known_inliers: str = ...,
                 inlier_probability: float = ...,
                 certify: bool = ...) -> PoseGraphResult: ...

class ImuNoiseDensity:
    gyro_density: float
    accel_density: float
    gyro_random_walk: float
    accel_random_walk: float
    def __init__(self, gyro_density: float, accel_density: float,
                 gyro_random_walk: float, accel_random_walk: float) -> None: ...
    @staticmethod
    def from_per_sample(gyro: float, accel: float, gyro_bias: float,
                        accel_bias: float, dt: float) -> ImuNoiseDensity: ...
    def gyro_sample_variance(self, dt: float) -> float: ...
    def accel_sample_variance(self, dt: float) -> float: ...
    def gyro_bias_step_variance(self, dt: float) -> float: ...
    def accel_bias_step_variance(self, dt: float) -> float: ...

class _Preintegration:
    elapsed: float
    num_samples: int
    gyro_bias: Array
    accel_bias: Array
    covariance: Array
    bias_jacobian: Array
    def integrate(self, dt: float, gyro: npt.ArrayLike,
                  accel: npt.ArrayLike) -> None: ...
    def integrate_many(self, dt: npt.ArrayLike, gyro: npt.ArrayLike,
                       accel: npt.ArrayLike) -> None: ...
    def reintegrate(self, gyro_bias: npt.ArrayLike,
                    accel_bias: npt.ArrayLike) -> None: ...
    def needs_reintegration(self, gyro_bias: npt.ArrayLike,
                            accel_bias: npt.ArrayLike,
                            fraction: float = ...) -> bool: ...
    @overload
    def predict(self, state: ExtendedPoseBias,
                gravity: npt.ArrayLike = ...) -> ExtendedPoseBias: ...
    @overload
    def predict(self, state: npt.ArrayLike,
                gravity: npt.ArrayLike = ...) -> Array: ...

class ImuPreintegration(_Preintegration):
    delta: SE23
    def __init__(self, gyro_bias: npt.ArrayLike, accel_bias: npt.ArrayLike,
                 noise: ImuNoiseDensity) -> None: ...
    def corrected_delta(self, gyro_bias: npt.ArrayLike,
                        accel_bias: npt.ArrayLike) -> SE23: ...
    def left_tangent_covariance(self) -> Array: ...
    def __copy__(self) -> ImuPreintegration: ...
    def __deepcopy__(self, memo: Dict[Any, Any]) -> ImuPreintegration: ...

class ForsterPreintegration(_Preintegration):
    delta_rotation: Array
    delta_velocity: Array
    delta_position: Array
    def __init__(self, gyro_bias: npt.ArrayLike, accel_bias: npt.ArrayLike,
                 noise: ImuNoiseDensity) -> None: ...
    def __copy__(self) -> ForsterPreintegration: ...
    def __deepcopy__(self, memo: Dict[Any, Any]) -> ForsterPreintegration: ...

class ImuDataset:
    num_states: int
    num_landmarks: int
    num_measurements: int
    has_truth: bool
    true_states: Array
    true_landmarks: Array
    noise_density: Optional[ImuNoiseDensity]
    times: List[float]
    inputs: Tuple[Array, Array, Array]
    def write(self, path: str) -> None: ...

class GyroVelocityDataset:
    num_poses: int
    num_landmarks: int
    num_measurements: int
    has_truth: bool
    camera: StereoCamera
    pixel_variances: Array
    times: List[float]
    true_poses: Array
    known_landmarks: Array
    def write(self, path: str) -> None: ...

class Accuracy:
    attitude_rmse_deg: float
    attitude_max_deg: float
    position_rmse: float
    position_max: float
    velocity_rmse: float
    gyro_bias_rmse: float
    accel_bias_rmse: float
    landmark_rmse: float
    within_3_sigma: float

class Start:
    strategy: str
    final_cost: float
    iterations: int
    termination: str
    init_time: float
    solve_time: float
    windows: int

class _SlamResult:
    initial_cost: float
    final_cost: float
    iterations: int
    converged: bool
    termination: str
    solve_time: float
    start: str
    starts: List[Start]
    times: List[float]
    landmarks: Array
    states: Array

class ImuSlamResult(_SlamResult):
    accuracy: Optional[Accuracy]
    state_errors: Optional[Array]
    iteration_costs: List[float]
    def write(self, path: str) -> None: ...

class ImuKeyframeSlamResult(_SlamResult):
    keyframes: List[int]
    accuracy: Optional[Accuracy]
    preintegration: str
    schedule: str
    reintegrated_intervals: int
    solves: int
    preintegration_time: float
    build_time: float
    def write(self, path: str) -> None: ...

class GyroVelocitySlamResult(_SlamResult):
    sigmas: Array
    accuracy: Optional[Accuracy]
    dead_reckoning_accuracy: Optional[Accuracy]
    truth_final_cost: Optional[float]
    num_measurements: int
    num_dropped_measurements: int
    def write_tum(self, path: str) -> None: ...
    def write_sigmas(self, path: str) -> None: ...

def read_log(path: str) -> Union[ImuDataset, GyroVelocityDataset]: ...

def simulate(*, duration: float = ..., imu_rate: float = ...,
             measurement_rate: float = ..., num_landmarks: int = ...,
             max_range: float = ..., noise_scale: float = ...,
             sigma_gyro: float = ..., sigma_accel: float = ...,
             sigma_gyro_bias: float = ..., sigma_accel_bias: float = ...,
             sigma_landmark: float = ..., sigma_position: float = ...,
             seed: int = ...) -> ImuDataset: ...

def simulate_continuous(*, duration: float = ..., imu_rate: float = ...,
                        measurement_rate: float = ..., num_landmarks: int = ...,
                        max_range: float = ...,
                        noise_density: Optional[ImuNoiseDensity] = ...,
                        sigma_landmark: float = ..., noise_scale: float = ...,
                        gravity: npt.ArrayLike = ...,
                        pose_prior_sigma: float = ...,
                        bias_prior_sigma: float = ..., substeps: int = ...,
                        time_jitter: float = ..., drop_probability: float = ...,
                        seed: int = ...) -> ImuDataset: ...

def noise_density_of(data: ImuDataset) -> ImuNoiseDensity: ...

def simulate_gyro_velocity(*, duration: float = ..., rate: float = ...,
                           num_landmarks: int = ..., noise_scale: float = ...,
                           seed: int = ...) -> GyroVelocityDataset: ...

@overload
def slam(data: ImuDataset, *,
         approach: Optional[int] = ..., jacobians: Optional[str] = ...,
         landmarks: Optional[str] = ..., measurement: Optional[str] = ...,
         perturbation: Optional[str] = ..., error: Optional[str] = ...,
         robust: Optional[str] = ..., robust_width: Optional[float] = ...,
         window: Optional[Tuple[int, int]] = ..., marginals: bool = ...,
         solver: str = ..., init: str = ..., max_iterations: int = ...,
         threads: int = ..., window_length: str = ...,
         window_lag: int = ...,
         keyframes: None = ...,
         preintegration: None = ...) -> ImuSlamResult: ...
@overload
def slam(data: Union[ImuDataset, str], *,
         approach: Optional[int] = ..., jacobians: Optional[str] = ...,
         landmarks: Optional[str] = ..., measurement: Optional[str] = ...,
         perturbation: Optional[str] = ..., error: Optional[str] = ...,
         robust: Optional[str] = ..., robust_width: Optional[float] = ...,
         window: Optional[Tuple[int, int]] = ..., marginals: bool = ...,
         solver: str = ..., init: str = ..., max_iterations: int = ...,
         threads: int = ..., window_length: str = ...,
         window_lag: int = ...,
         keyframes: str,
         preintegration: Optional[str] = ...) -> ImuKeyframeSlamResult: ...
@overload
def slam(data: GyroVelocityDataset, *,
         approach: Optional[int] = ..., jacobians: Optional[str] = ...,
         landmarks: Optional[str] = ..., measurement: Optional[str] = ...,
         perturbation: Optional[str] = ..., error: Optional[str] = ...,
         robust: Optional[str] = ..., robust_width: Optional[float] = ...,
         window: Optional[Tuple[int, int]] = ..., marginals: bool = ...,
         solver: str = ..., init: str = ..., max_iterations: int = ...,
         threads: int = ..., window_length: str = ...,
         window_lag: int = ...,
         keyframes: None = ...,
         preintegration: None = ...) -> GyroVelocitySlamResult: ...
@overload
def slam(data: str, *,
         approach: Optional[int] = ..., jacobians: Optional[str] = ...,
         landmarks: Optional[str] = ..., measurement: Optional[str] = ...,
         perturbation: Optional[str] = ..., error: Optional[str] = ...,
         robust: Optional[str] = ..., robust_width: Optional[float] = ...,
         window: Optional[Tuple[int, int]] = ..., marginals: bool = ...,
         solver: str = ..., init: str = ..., max_iterations: int = ...,
         threads: int = ..., window_length: str = ...,
         window_lag: int = ...,
         keyframes: Optional[str] = ...,
         preintegration: Optional[str] = ...
         ) -> Union[ImuSlamResult, ImuKeyframeSlamResult,
                    GyroVelocitySlamResult]: ...

class MonteCarloRun:
    finished: bool
    trials_written: int
    trials_planned: int

def run_montecarlo(out: str, *, sweep: str = ..., levels: Optional[str] = ...,
                   trials: int = ..., approaches: str = ...,
                   jacobians: str = ..., solver: str = ...,
                   max_iterations: int = ..., seed: int = ...,
                   nees: bool = ..., solve_every_approach: bool = ...,
                   duration: float = ..., imu_rate: float = ...,
                   measurement_rate: float = ..., num_landmarks: int = ...,
                   max_range: float = ..., threads: int = ...,
                   shard: Tuple[int, int] = ..., resume: bool = ...,
                   progress: bool = ...) -> MonteCarloRun: ...

def montecarlo_merge(out: str, shards: List[str]) -> None: ...

class Se3Filter:
    estimate: SE3
    covariance: Array
    def __init__(self, kind: str, initial: SE3,
                 covariance: npt.ArrayLike) -> None: ...
    def predict(self, u: npt.ArrayLike, dt: float,
                input_variances: npt.ArrayLike) -> None: ...
    def update_position(self, y: npt.ArrayLike, r: npt.ArrayLike) -> None: ...
    def update_landmarks(self, landmarks: npt.ArrayLike,
                         measurements: npt.ArrayLike,
                         r: npt.ArrayLike) -> None: ...
    def update_stereo(self, camera: StereoCamera, landmarks: npt.ArrayLike,
                      pixels: npt.ArrayLike,
                      pixel_variances: npt.ArrayLike) -> Tuple[int, int]: ...

class FilterLogResult:
    times: List[float]
    states: Array
    sigmas: Array
    attitude_rmse: float
    position_rmse: float
    nees: List[float]
    nees_inside: float
    updates: int
    def write_tum(self, path: str) -> None: ...

def filter_log(path: str, *, filter: str = ...,
               bias: bool = ...) -> FilterLogResult: ...

class StereoCamera:
    fu: float
    fv: float
    cu: float
    cv: float
    baseline: float
    camera_in_vehicle: SE3
    def __init__(self, fu: float, fv: float, cu: float, cv: float, baseline: float,
                 camera_in_vehicle: SE3 = ...) -> None: ...
    def project(self, point_in_camera: npt.ArrayLike) -> Array: ...
    def pseudo_measurement(self, pixels: npt.ArrayLike) -> Optional[Array]: ...

class PseudoMeasurementNoise:
    mean: Array
    covariance: Array
    count: int

class StereoFilterResult:
    times: List[float]
    states: Array
    sigmas: Array
    accuracy: Optional[Accuracy]
    pseudo_noise: Optional[PseudoMeasurementNoise]
    measurements: int
    behind_camera: int
    non_positive_disparity: int
    def write_tum(self, path: str) -> None: ...

def stereo_filter_log(path: str, *, filter: str = ...,
                      window: Optional[Tuple[int, int]] = ...,
                      pseudo_noise: str = ...) -> StereoFilterResult: ...

def read_recording(folder: str) -> Dict[str, Any]: ...
def draw_fixes(folder: str, output: str, *, kind: str = ..., rate_hz: float = ...,
               sigma: float = ..., sigma_rotation: float = ..., seed: int = ...,
               outage: Optional[Tuple[float, float]] = ...,
               lever_arm: Optional[Array] = ...) -> int: ...
def solve_recording(folder: str, fixes: List[str], *, keyframes: str = ...,
                    solver: str = ..., max_iterations: int = ...,
                    imu_noise_scale: Union[float, Sequence[float]] = ...,
                    gravity: float = ..., init: str = ...,
                    baselines: bool = ..., threads: int = ...) -> Dict[str, Any]: ...
