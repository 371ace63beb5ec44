"""Identify the arm's dynamics (Sec. 3.2, Table 2, Fig. 5).

Optimises a 5-harmonic Fourier excitation (ω_f = 2π·0.1 rad/s) for the condition number of the
base regressor, "measures" it on the shipped arm (torques from the true model with noise),
identifies the base parameters by least squares, and prints the per-joint RMSE of the torque
predicted on a different trajectory, like Table 2. With matplotlib, saves measured-vs-predicted
torque plots like Fig. 5.

    python identify_robot.py [--iterations 200] [--noise 1.0] [--out DIR]
"""

import argparse
import pathlib

import numpy as np

import trowel


def measure(robot, traj, noise, rng):
    """Torques τ = W π (rigid body + friction) of the true model, with Gaussian noise."""
    pi = robot.parameters()
    tau = np.array([robot.joint_torque_regressor(q, v, a) @ pi for q, v, a in zip(traj["q"], traj["v"], traj["a"])])
    sigma = np.array([noise] * 3 + [noise / 5] * 3)
    return tau, tau + rng.normal(0.0, 1.0, tau.shape) * sigma


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=200, help="excitation optimiser iterations")
    ap.add_argument("--noise", type=float, default=1.0, help="torque noise σ on joints 1-3, N·m (wrist: σ/5)")
    ap.add_argument("--out", default=".")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    robot = trowel.Robot.arm()
    base = robot.base_parameters()
    print(f"standard parameters: {robot.parameters().size}, base parameters: {base['rank']}")
    train = robot.excitation_trajectory(iterations=args.iterations, seed=1)
    print(f"excitation condition number: {train['condition']:.1f}")
    rng = np.random.default_rng(7)
    _, tau_meas = measure(robot, train, args.noise, rng)
    fit = robot.identify(train["q"], train["v"], train["a"], tau_meas)
    check = robot.excitation_trajectory(iterations=0, seed=99)
    tau_true, tau_check = measure(robot, check, args.noise, rng)
    pred = robot.predict(check["q"], check["v"], check["a"], fit)
    rmse = np.sqrt(np.mean((pred - tau_check) ** 2, axis=0))
    print("\n| joint | " + " | ".join(str(j + 1) for j in range(6)) + " |")
    print("|---|" + "---|" * 6)
    print("| RMSE vs measured (N·m) | " + " | ".join(f"{x:.4f}" for x in rmse) + " |")
    rmse_true = np.sqrt(np.mean((pred - tau_true) ** 2, axis=0))
    print("| RMSE vs true (N·m) | " + " | ".join(f"{x:.4f}" for x in rmse_true) + " |")
    print("| Table 2, real robot | 2.6772 | 2.8364 | 2.7827 | 0.5486 | 0.4570 | 0.5061 |")
    np.savetxt(out / "torque_prediction.csv", np.hstack([check["t"][:, None], tau_check, pred]), delimiter=",",
               header="t," + ",".join(f"measured_{j+1}" for j in range(6)) + "," + ",".join(f"predicted_{j+1}" for j in range(6)))
    try:
        from trowel.plotting import _plt

        plt = _plt()
        fig, axes = plt.subplots(6, 1, figsize=(9, 11), sharex=True)
        for j, ax in enumerate(axes):
            ax.plot(check["t"], tau_check[:, j], lw=0.8, label="measured")
            ax.plot(check["t"], pred[:, j], lw=0.8, label="predicted")
            ax.set_ylabel(f"τ{j + 1} [N·m]")
        axes[0].legend()
        axes[-1].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(out / "torque_prediction.png", dpi=110)
        print(f"plot: {out / 'torque_prediction.png'}")
    except ImportError as e:
        print(f"(no plot: {e})")


if __name__ == "__main__":
    main()
