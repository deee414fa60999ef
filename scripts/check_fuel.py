#!/usr/bin/python3
# Independent check of an lt3b minimum-fuel file (`lt3b fuel --out`, kind "fuel"): integrates the
# extremal again from "initial", m(0) = 1 and "lambda0" (cost multiplier 1) over [0, "tf"] with
# scipy's DOP853 and the equations written out from shooting/README.md ("Minimum fuel"), sharing
# no code with lt3b:
#
#   S = 1 - c |lv| / m - lm;  u = 1 where S < 0, u = 0 where S > 0;  alpha = -lv / |lv|
#   r' = v, v' = g(r) + h(v) + (u tmax / m) alpha, m' = -u tmax / c,
#   lr' = -G lv, lv' = -lr - Hv^T lv, lm' = -u tmax |lv| / m^2
#
# The switches are solve_ivp's own terminal events on S; the script prints the distance from
# "target", lm(tf), m(tf) against 1 - m_p, its switches against the file's (count and the largest
# time difference), |S| at the file's switch times, and the lowest sampled altitude over the Earth.
#
#     /usr/bin/python3 scripts/check_fuel.py out/fuel.json [rtol, default 3e-14]
#
# A sweep's file (`lt3b fuel --sweep`, fuel_sweep.json: {"points": [fuel files]}) is checked point
# by point; the exit status is 0 only if every point passes.
import json
import math
import sys

import numpy as np
from scipy.integrate import solve_ivp

# 3e-14: scipy raises any rtol below 2.2e-14 to it; at 1e-13 the 10 N N_rev 7 end point moves
# by 1.35e-8 VU (the bang-bang shooting is sensitive: condition ~1e8).
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 3e-14
# solve_ivp looks for sign changes of S only at its step ends: a coast shorter than a step (the
# 10 N N_rev 7 solution has one of 0.0045 TU near t = 0.91) would pass unseen. Steps of at most
# 1e-3 TU see any arc longer than that.
max_step = 1e-3


def check(j, label):
    assert j["kind"] == "fuel", "not a fuel file"
    mu = j["mu"]
    T = j["engine"]["tmax"]
    c = j["engine"]["c"]
    tf = j["tf"]
    tgt = np.array(j["target"])

    def switching(y):
        return 1.0 - c * np.linalg.norm(y[10:13]) / y[6] - y[13]

    def rhs(t, y, u):
        x, yy, z, vx, vy, vz, m, lx, ly, lz, lvx, lvy, lvz, lm = y
        r1 = math.sqrt((x + mu) ** 2 + yy**2 + z**2)
        r2 = math.sqrt((x - 1 + mu) ** 2 + yy**2 + z**2)
        a1 = (1 - mu) / r1**3
        a2 = mu / r2**3
        gx = x - a1 * (x + mu) - a2 * (x - 1 + mu)
        gy = yy - a1 * yy - a2 * yy
        gz = -a1 * z - a2 * z
        nlv = math.sqrt(lvx**2 + lvy**2 + lvz**2)
        acc = u * T / m
        b1 = 3 * (1 - mu) / r1**5
        b2 = 3 * mu / r2**5
        d1, d2 = x + mu, x - 1 + mu
        gxx = 1 - a1 - a2 + b1 * d1**2 + b2 * d2**2
        gyy = 1 - a1 - a2 + b1 * yy**2 + b2 * yy**2
        gzz = -a1 - a2 + b1 * z**2 + b2 * z**2
        gxy = b1 * d1 * yy + b2 * d2 * yy
        gxz = b1 * d1 * z + b2 * d2 * z
        gyz = b1 * yy * z + b2 * yy * z
        return [vx, vy, vz,
                gx + 2 * vy - acc * lvx / nlv, gy - 2 * vx - acc * lvy / nlv, gz - acc * lvz / nlv,
                -u * T / c,
                -(gxx * lvx + gxy * lvy + gxz * lvz),
                -(gxy * lvx + gyy * lvy + gyz * lvz),
                -(gxz * lvx + gyz * lvy + gzz * lvz),
                -lx + 2 * lvy, -ly - 2 * lvx, -lz,
                -u * T * nlv / m**2]

    y = np.array(list(j["initial"]) + [1.0] + list(j["lambda0"]))
    t = 0.0
    u = 1.0 if switching(y) < 0 else 0.0
    switches = []
    sols = []
    while t < tf:
        ev = lambda tt, yy, uu: switching(yy)
        ev.terminal = True
        ev.direction = 1.0 if u == 1.0 else -1.0  # a burn ends with S rising, a coast with S falling
        if switches:
            # Step off the switch just located (1e-9 TU on the new arc) so that its own root, where
            # S is 0 to the location's round-off, is not found again as the new arc's first event.
            nudge = solve_ivp(rhs, (t, min(tf, t + 1e-9)), y, method="DOP853", rtol=rtol, atol=rtol,
                              args=(u,))
            t = nudge.t[-1]
            y = nudge.y[:, -1]
        sol = solve_ivp(rhs, (t, tf), y, method="DOP853", rtol=rtol, atol=rtol, args=(u,),
                        events=ev, dense_output=True, max_step=max_step)
        sols.append(sol)
        if sol.status == 1 and len(sol.t_events[0]) > 0 and sol.t_events[0][0] > t:
            t = sol.t_events[0][0]
            y = sol.y_events[0][0]
            u = 1.0 - u
            switches.append((t, "on" if u == 1.0 else "off"))
        else:
            t = sol.t[-1]
            y = sol.y[:, -1]
            break

    pos = np.linalg.norm(y[:3] - tgt[:3])
    vel = np.linalg.norm(y[3:6] - tgt[3:6])
    file_sw = j["switches"]
    dt = max((abs(a[0] - b["t"]) for a, b in zip(switches, file_sw)), default=0.0)
    same_kinds = all(a[1] == b["to"] for a, b in zip(switches, file_sw))
    # |S| at the file's switch times, from the dense output of this integration.
    s_file = 0.0
    for sw in file_sw:
        for sol in sols:
            if sol.t[0] <= sw["t"] <= sol.t[-1]:
                s_file = max(s_file, abs(switching(sol.sol(sw["t"]))))
                break
    rmin = min(np.min(np.sqrt((sol.y[0] + mu) ** 2 + sol.y[1] ** 2 + sol.y[2] ** 2))
               for sol in sols)
    print(f"{label} DOP853 rtol {rtol:g}: |r - rf| {pos:.2e} LU, |v - vf| {vel:.2e} VU, "
          f"lm(tf) {y[13]:.2e}, m(tf) {y[6]:.12f} (1 - m_p {1 - j['m_p']:.12f}), "
          f"switches {len(switches)} (file {len(file_sw)}, same directions: {same_kinds}), "
          f"max |t_switch - file| {dt:.2e} TU, max |S| at the file's switches {s_file:.1e}, "
          f"min sampled altitude "
          f"{rmin * j['units']['lu_km'] - 6378.137:.1f} km")
    ok = pos < 1e-8 and vel < 1e-8 and abs(y[13]) < 1e-8 and len(switches) == len(file_sw)
    print("independent check:", "PASS" if ok else "FAIL")
    return ok


data = json.load(open(sys.argv[1]))
if "points" in data:
    results = [check(p, f"{sys.argv[1]} tf_ratio {p['tf'] / p['family_tf_min']:.2f} "
                        f"n_rev {p['n_rev']}") for p in data["points"]]
else:
    results = [check(data, sys.argv[1])]
sys.exit(0 if all(results) else 1)
