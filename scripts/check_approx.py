#!/usr/bin/env python3
# Independent check of an lt3b approximate solution file (`lt3b approx --out`): integrates its
# always-on Fourier thrust law again from "initial" and m(0) = 1 over [0, "tf"] with scipy's DOP853,
# in synodic coordinates, the equations written out here from docs/formats.md, "approx.json"
# (sharing no code with lt3b, which integrates in ECRF polar coordinates with
# RKF78), and prints the end point's distance from where the file says it arrives: "target" for
# an arrival of kind "point", X_h(tau) for kind "halo" (the insertion phase free: "halo_initial"
# integrated "tau" TU along the ballistic CR3BP by the same DOP853, and compared with the file's
# arrival "state" too). The revolution count is recounted from the polar angle about the Earth,
# integrated along, against the file's "n_rev". Exit status 1 when a gap exceeds the limit.
#
#     scripts/check_approx.py FILE.json [rtol, default 1e-13] [limit, default 1e-8]
import json, math, sys

import numpy as np
from scipy.integrate import solve_ivp

j = json.load(open(sys.argv[1]))
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-13
limit = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-8
mu = j['mu']; tmax = j['engine']['tmax']; c = j['engine']['c']; tf = j['tf']
f = j['fourier']


def series(cos_terms, sin_terms, phase):
    value = cos_terms[0] / 2
    for n in range(1, len(cos_terms)):
        value += cos_terms[n] * math.cos(n * phase) + sin_terms[n - 1] * math.sin(n * phase)
    return value


def gravity(p):
    x, y, z = p
    r1 = math.sqrt((x + mu)**2 + y**2 + z**2); r2 = math.sqrt((x - 1 + mu)**2 + y**2 + z**2)
    a1 = (1 - mu) / r1**3; a2 = mu / r2**3
    return [x - a1 * (x + mu) - a2 * (x - 1 + mu), y - a1 * y - a2 * y, -a1 * z - a2 * z]


def thrusting(t, s):
    x, y, z, vx, vy, vz, theta = s
    phase = math.pi * t / tf
    delta = series(f['a'], f['b'], phase); phi = series(f['c'], f['d'], phase)
    th = math.atan2(y, x + mu)
    radial = (math.cos(th), math.sin(th)); transverse = (-math.sin(th), math.cos(th))
    ur = math.sin(phi) * math.sin(delta); ut = math.sin(phi) * math.cos(delta)
    acc = tmax / (1 - tmax / c * t)
    g = gravity((x, y, z))
    rho2 = (x + mu)**2 + y**2
    return [vx, vy, vz,
            g[0] + 2 * vy + acc * (ur * radial[0] + ut * transverse[0]),
            g[1] - 2 * vx + acc * (ur * radial[1] + ut * transverse[1]),
            g[2] + acc * math.cos(phi),
            ((x + mu) * vy - y * vx) / rho2]


def ballistic(t, s):
    g = gravity(s[:3])
    return [s[3], s[4], s[5], g[0] + 2 * s[4], g[1] - 2 * s[3], g[2]]


def integrate(rhs, start, duration):
    if duration == 0:
        return np.array(start)
    run = solve_ivp(rhs, (0, duration), start, method='DOP853', rtol=rtol, atol=rtol * 1e-2)
    if run.status != 0:
        sys.exit(f"integration failed: {run.message}")
    return run.y[:, -1]


x0 = j['initial']
theta0 = math.atan2(x0[1], x0[0] + mu)
end = integrate(thrusting, list(x0) + [theta0], tf)
arrival = j.get('arrival') or {'kind': 'point'}
gaps = []
if arrival['kind'] == 'halo':
    goal = integrate(ballistic, arrival['halo_initial'], arrival['tau'])
    state_gap = float(np.abs(goal - np.array(arrival['state'])).max())
    print(f"arrival on the halo at tau {arrival['tau']:.12f} TU "
          f"({360 * arrival['tau'] / arrival['halo_period']:.4f} deg of phase): "
          f"X_h(tau) here vs the file's state {state_gap:.2e}")
    gaps.append(state_gap)
else:
    goal = np.array(j['target'])
pos = float(np.linalg.norm(end[:3] - goal[:3])); vel = float(np.linalg.norm(end[3:6] - goal[3:]))
# The target's polar angle on the branch nearest the initial-angle history, then whole turns.
theta_goal = math.atan2(goal[1], goal[0] + mu)
turns = (end[6] - theta_goal) / (2 * math.pi)
n_rev = round(turns)
print(f"{sys.argv[1]}: DOP853 rtol {rtol:g}: end point vs {arrival['kind']} {pos:.2e} LU / "
      f"{vel:.2e} VU; turns to the target angle {turns:.9f} (file n_rev {j['n_rev']}); "
      f"m(tf) {1 - tmax / c * tf:.12f} vs 1 - m_p {1 - j['m_p']:.12f}")
gaps += [pos, vel, abs(turns - j['n_rev'])]
if n_rev != j['n_rev'] or max(gaps) > limit:
    print(f"FAIL: a gap exceeds {limit:g} or the revolution count differs")
    sys.exit(1)
print(f"pass: every gap within {limit:g}")
