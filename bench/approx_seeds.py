#!/usr/bin/env python3
"""The approximate stage as a guide, seed by seed: `lt3b verify` for each seed, tabulated.

    bench/approx_seeds.py --case 10N --seeds 1..5 --out /tmp/seeds10 [--lt3b build/app/lt3b]
        [--thrust-n T] [-- extra verify flags]

For each seed, verify's report.json gives the approximate solution's family and tf, the family
and tf of the extremal shot from it, whether the two are one family, and the RMS angle between
the approximate law's thrust direction and the extremal's at equal t / tf. The table goes to
stdout as Markdown; a seed whose report exists in DIR/seed<S> is read back, not rerun, so an
interrupted run resumes. Wall times are verify's own figures (approximate stage, then the rest).
"""

import argparse
import json
import os
import subprocess
import sys


def parse_seeds(text):
    if ".." in text:
        first, last = text.split("..", 1)
        seeds = list(range(int(first), int(last) + 1))
    else:
        seeds = [int(s) for s in text.split(",")]
    if not seeds or min(seeds) < 0:
        raise ValueError(f"--seeds must be A..B or a list of non-negative integers, got '{text}'")
    return seeds


def run_seed(args, seed, extra):
    folder = os.path.join(args.out, f"seed{seed}")
    report = os.path.join(folder, "report.json")
    if not os.path.exists(report):
        command = [args.lt3b, "verify", "--case", args.case, "--seed", str(seed), "--out", folder,
                   "--no-plots", "--quiet"]
        if args.thrust_n is not None:
            command += ["--thrust-n", str(args.thrust_n)]
        command += extra
        print("running: " + " ".join(command), file=sys.stderr)
        # verify exits 1 when the shooting does not converge; its report still says how far it got.
        subprocess.run(command, stdout=subprocess.DEVNULL, check=False)
    if not os.path.exists(report):
        return None
    with open(report) as f:
        return json.load(f)


def row(seed, r):
    if r is None:
        return f"| {seed} | no report | | | | | | |"
    a, i = r["approx"], r["indirect"]
    same = r["errors"]["approx_vs_indirect"]
    extremal = f"{i['n_rev']} | {i['tf']:.6f}" if i and i["status"] == "converged" else "not converged |"
    family = "yes" if same and same["same_family"] else "no"
    angle = r["thrust_angle_deg"]["rms"] if r.get("thrust_angle_deg") else float("nan")
    return (f"| {seed} | {a['n_rev']} | {a['tf']:.6f} | {extremal} | {family} | {angle:.1f} | "
            f"{a['wall_s']:.1f} + {i['wall_s'] if i else float('nan'):.1f} |")


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", required=True)
    parser.add_argument("--seeds", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--lt3b", default="build/app/lt3b")
    parser.add_argument("--thrust-n", type=float)
    args = parser.parse_args(argv)
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError as e:
        print(f"approx_seeds.py: error: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    print(f"{args.case}" + (f" at {args.thrust_n} N" if args.thrust_n else "") + ":\n")
    print("| seed | approx N_rev | approx tf (TU) | extremal N_rev | extremal tf (TU) | "
          "same family | law vs extremal (deg RMS) | wall s (approx + rest) |")
    print("|---|---|---|---|---|---|---|---|")
    for seed in seeds:
        print(row(seed, run_seed(args, seed, extra)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
