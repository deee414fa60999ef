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
# The independent variable is Sundman's s, dt/ds = r1 (the distance from the Earth), with t
# integrated as a 15th component and the end located as the event t = tf: in t, DOP853's floor
# (rtol 100 machine epsilons, on an RMS norm) leaves errors of 2-8e-8 VU in the perigee passes of
# 10-16 revolutions (3 N N_rev 14: 5.4e-8 in t, 2.9e-8 in s, where lt3b's RKF78 ends 2.6e-8 from
# the target at 1e-15 and 1e-16; shooting/README.md, "Minimum fuel: the finish at 1e-15").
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
from scipy.optimize import brentq

# 3e-14: scipy raises any rtol below 2.2e-14 to it.
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 3e-14
# solve_ivp looks for sign changes of S only at its step ends: a coast shorter than a step (the
# 10 N N_rev 7 solution has one of 0.0045 TU near t = 0.91) would pass unseen. Steps of at most
# 1e-3 in s (1e-3 r1 TU) see any arc longer than 1.2e-3 TU while r1 < 1.2 LU, and the script
# says where r1 goes beyond.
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

    def rhs_s(s, z, u):
        # z = [y, t]: dz/ds = r1 [dy/dt, 1].
        r1 = math.sqrt((z[0] + mu) ** 2 + z[1] ** 2 + z[2] ** 2)
        return [r1 * d for d in rhs(z[14], z[:14], u)] + [r1]

    def at_tf(s, z, u):
        return z[14] - tf

    at_tf.terminal = True

    z = np.array(list(j["initial"]) + [1.0] + list(j["lambda0"]) + [0.0])
    s = 0.0
    u = 1.0 if switching(z) < 0 else 0.0
    switches = []
    sols = []
    while True:
        ev = lambda ss, zz, uu: switching(zz)
        ev.terminal = True
        ev.direction = 1.0 if u == 1.0 else -1.0  # a burn ends with S rising, a coast with S falling
        if switches:
            # Step off the switch just located (1e-9 in s on the new arc) so that its own root,
            # where S is 0 to the location's round-off, is not found again as the new arc's first
            # event.
            nudge = solve_ivp(rhs_s, (s, s + 1e-9), z, method="DOP853", rtol=rtol, atol=rtol,
                              args=(u,))
            s = nudge.t[-1]
            z = nudge.y[:, -1]
        # s never reaches the span's end: the event t = tf ends the last arc.
        sol = solve_ivp(rhs_s, (s, s + 1e3), z, method="DOP853", rtol=rtol, atol=rtol, args=(u,),
                        events=[at_tf, ev], dense_output=True, max_step=max_step)
        sols.append(sol)
        if sol.status != 1:
            sys.exit(f"{label}: integration failed: {sol.message}")
        if sol.t_events[0].size > 0:
            y = sol.y_events[0][0][:14]
            break
        s = sol.t_events[1][0]
        z = sol.y_events[1][0]
        u = 1.0 - u
        switches.append((z[14], "on" if u == 1.0 else "off"))

    pos = np.linalg.norm(y[:3] - tgt[:3])
    vel = np.linalg.norm(y[3:6] - tgt[3:6])
    file_sw = j["switches"]
    dt = max((abs(a[0] - b["t"]) for a, b in zip(switches, file_sw)), default=0.0)
    same_kinds = all(a[1] == b["to"] for a, b in zip(switches, file_sw))
    # |S| at the file's switch times, from the dense output of this integration: t is monotone
    # in s, so the s of each is the root of t(s) - t_switch on the arc that holds it.
    s_file = 0.0
    for sw in file_sw:
        for sol in sols:
            if sol.y[14, 0] <= sw["t"] <= sol.y[14, -1]:
                at = brentq(lambda ss: sol.sol(ss)[14] - sw["t"], sol.t[0], sol.t[-1],
                            xtol=1e-15, rtol=4 * np.finfo(float).eps)
                s_file = max(s_file, abs(switching(sol.sol(at))))
                break
    r1 = np.concatenate([np.sqrt((sol.y[0] + mu) ** 2 + sol.y[1] ** 2 + sol.y[2] ** 2)
                         for sol in sols])
    rmin = np.min(r1)
    if max_step * np.max(r1) > 1.2e-3:
        print(f"{label}: r1 reaches {np.max(r1):.3f} LU, steps up to {max_step * np.max(r1):.1e} TU:"
              " a shorter arc there may pass unseen")
    print(f"{label} DOP853 in s, rtol {rtol:g}: |r - rf| {pos:.2e} LU, |v - vf| {vel:.2e} VU, "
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
