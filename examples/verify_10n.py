#!/usr/bin/env python3
"""The 10 N verify table from the stored approximate solution, and a figure of the trajectory and
the thrust, with the lt3b module alone (no command line, no files parsed here).

    PYTHONPATH=build/python python3 examples/verify_10n.py [--approx FILE] [--out DIR]

It prints the table `lt3b verify --case 10N --from docs/10N/approx.json` prints, and draws
docs/python/verify_10n.png: the approximate and indirect paths in the synodic x-y plane, and the
thrust direction's components along the extremal against the approximate law's.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: no display on a cluster node or in CI
import matplotlib.pyplot as plt  # noqa: E402

import lt3b  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--approx", type=pathlib.Path, default=ROOT / "docs" / "10N" / "approx.json",
                        help="approximate solution file (lt3b approx --out)")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "docs" / "python",
                        help="directory of the figure")
    args = parser.parse_args()

    case = lt3b.Case("10N")
    approx = lt3b.ApproxResult.from_json(case, args.approx.read_text(), str(args.approx))
    result = lt3b.verify(case, approx)
    print(result.report_text(), end="")
    indirect = result.indirect
    print(f"\nextremal: {indirect.status}, tf {indirect.tf:.12f} TU, N_rev {indirect.n_rev}, "
          f"{indirect.iterations} iterations")

    a, e = approx.trajectory, indirect.trajectory
    days = case.units.time_unit_days
    fig, (path, thrust) = plt.subplots(1, 2, figsize=(13, 5.5))
    path.plot(a.state[:, 0], a.state[:, 1], lw=0.8, label=f"approximate (tf {approx.tf:.4f} TU)")
    path.plot(e.state[:, 0], e.state[:, 1], lw=0.8, ls="--",
              label=f"indirect (tf {indirect.tf:.4f} TU)")
    path.plot([-case.mu], [0.0], "o", color="tab:blue", ms=6, label="Earth")
    path.plot([1.0 - case.mu], [0.0], "o", color="gray", ms=3, label="Moon")
    path.plot([case.target[0]], [case.target[1]], "k*", ms=8, label="target on the L1 halo")
    path.set_xlabel("x [LU]")
    path.set_ylabel("y [LU]")
    path.set_aspect("equal")
    path.set_title("10 N: GTO to L1 halo, synodic frame")
    path.legend(loc="upper right", fontsize=8)
    for k, name in enumerate("xyz"):
        thrust.plot(a.t * days, a.thrust[:, k], lw=0.8, color=f"C{k}", label=f"approx alpha_{name}")
        thrust.plot(e.t * days, e.thrust[:, k], lw=0.8, ls="--", color=f"C{k}",
                    label=f"indirect alpha_{name}")
    thrust.set_xlabel("t [days]")
    thrust.set_ylabel("unit thrust direction (synodic)")
    thrust.set_title("thrust direction, always on at Tmax")
    thrust.legend(loc="lower left", fontsize=7, ncol=3)
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    figure = args.out / "verify_10n.png"
    fig.savefig(figure, dpi=110)
    print(f"wrote {figure}")


if __name__ == "__main__":
    main()
