"""Run the six batch-SLAM approaches of the thesis on one simulated scenario
and plot each state's attitude and position error.

    PYTHONPATH=build/python python3 scripts/examples/six_approaches.py rmse.png

Every approach is solved from dead reckoning with its exact Jacobians; their
errors coincide when they reach the same optimum, and the thesis's Jacobians
(jacobians="thesis") can be compared the same way.
"""
import sys

import matplotlib  # type: ignore[import]  # Debian's 3.6 has no type hints

import lieslam

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # type: ignore[import]  # noqa: E402


def main(figure: str) -> None:
    data = lieslam.simulate(duration=10, num_landmarks=10, seed=1)
    print(data)
    fig, (attitude, position) = plt.subplots(2, 1, sharex=True,
                                             figsize=(9, 6))
    for approach in range(1, 7):
        result = lieslam.slam(data, approach=approach)
        errors = result.state_errors
        assert errors is not None and result.accuracy is not None
        print(f"approach {approach}: cost {result.final_cost:.10g}, "
              f"{result.iterations} iterations, attitude RMSE "
              f"{result.accuracy.attitude_rmse_deg:.4f} deg, position RMSE "
              f"{result.accuracy.position_rmse:.4f} m")
        style = "-" if approach <= 3 else "--"
        attitude.plot(result.times, errors[:, 0], style, linewidth=0.8,
                      label=f"approach {approach}")
        position.plot(result.times, errors[:, 2], style, linewidth=0.8)
    attitude.set_ylabel("attitude error [deg]")
    position.set_ylabel("position error [m]")
    position.set_xlabel("t [s]")
    attitude.legend(ncol=3, fontsize="small")
    fig.tight_layout()
    fig.savefig(figure, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
