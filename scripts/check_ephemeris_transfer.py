#!/usr/bin/env python3
# Independent check of an lt3b ephemeris file (`lt3b ephemeris --out DIR`, DIR/ephemeris.json):
# from the file's numbers alone, with Python's ERFA bindings (python3-erfa), numpy and scipy's
# DOP853 (an integrator that shares nothing with lt3b's RKF78), and the equations written out here
# from the file's "description":
# - the departure: the case's synodic "initial" by the fixed-LU map at "epoch" (the Earth-Moon
#   frame from erfa.moon98's positions and their differences), against the file's "departure";
# - the arrival: the case's synodic "target" by the pulsating map at epoch + tf, against the
#   file's "arrival";
# - the extremal: y = [departure, 1, lambda0] integrated over [0, tf] in the Earth-Moon-Sun
#   point-mass model with the Moon from erfa.moon98 and the Sun from erfa.epv00 at every
#   right-hand side call (lt3b interpolates a table of them), and its end against the arrival
#   recomputed here, in km and m/s.
# PASS when the end point is within the file's convergence tolerances (pos_err_lu, vel_err_vu),
# as lt3b's own re-integration judged it; exit 1 on FAIL. rtol defaults to the file's check_rel,
# raised to scipy's floor for DOP853 (100 machine epsilons, 2.2e-14): at that floor the check's
# own integration error is ~2e-10 LU over 5 N's eight revolutions, ~2e-11 on 10 N's.
#
#     /usr/bin/python3 scripts/check_ephemeris_transfer.py docs/ephemeris/10N-n5-2027-01-15/ephemeris.json [rtol]
import json, re, sys

import erfa
import numpy as np
from scipy.integrate import solve_ivp

AU_KM = erfa.DAU / 1e3
DAY_S = erfa.DAYSEC
RTOL_FLOOR = 2.3e-14

j = json.load(open(sys.argv[1]))
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else max(j['tolerances']['check_rel'], RTOL_FLOOR)
if j.get('kind') != 'ephemeris':
    sys.exit('%s: kind must be "ephemeris"' % sys.argv[1])
mu = j['mu']; lu = j['units']['lu_km']; tu = j['units']['tu_s']
tmax = j['engine']['tmax']; c = j['engine']['c']
model = j['model']
gm_e, gm_m, gm_s = model['earth_gm'], model['moon_gm'], model['sun_gm']
tf = j['tf']; lam = np.array(j['lambda0'])

m = re.fullmatch(r'(\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d(?:\.\d+)?)', j['epoch'])
jd1, jd2 = erfa.dtf2d('TDB', int(m[1]), int(m[2]), int(m[3]), int(m[4]), int(m[5]), float(m[6]))


def moon_km(s):
    return erfa.moon98(jd1, jd2 + s / DAY_S)[0] * AU_KM


def sun_km(s):
    return -erfa.epv00(jd1, jd2 + s / DAY_S)[0][0] * AU_KM


def frame(s, h=1800.0):
    # x toward the Moon, z along r x dr/ds, with dr/ds and d2r/ds2 by fourth-order differences.
    r = [moon_km(s + k * h) for k in (-2, -1, 0, 1, 2)]
    v = (8 * (r[3] - r[1]) - (r[4] - r[0])) / (12 * h)
    a = (16 * (r[3] + r[1]) - (r[4] + r[0]) - 30 * r[2]) / (12 * h * h)
    x = r[2] / np.linalg.norm(r[2]); hv = np.cross(r[2], v); z = hv / np.linalg.norm(hv)
    C = np.column_stack([x, np.cross(z, x), z])
    d = np.linalg.norm(r[2])
    w = np.linalg.norm(hv) / d**2 * z + d * np.dot(a, z) / np.linalg.norm(hv) * x
    return C, w, d, np.dot(r[2], v) / d


def mapped(state, t, pulsating):
    # r = L C q, v = C (L' q + L (w x q) + (L / T) rho'), q = rho + mu e_x; then normalised.
    C, w_in, d, ddot = frame(t * tu)
    L, Ld = (d, ddot) if pulsating else (lu, 0.0)
    q = np.array(state[:3]) + np.array([mu, 0, 0]); w = C.T @ w_in
    r = L * C @ q
    v = C @ (Ld * q + L * np.cross(w, q) + (L / tu) * np.array(state[3:]))
    return np.concatenate([r / lu, v * tu / lu])


def bodies(t):
    s = t * tu
    return moon_km(s) / lu, sun_km(s) / lu


def pull(d):
    return d / np.linalg.norm(d)**3


def K(d):
    n = np.linalg.norm(d)
    return np.eye(3) / n**3 - 3 * np.outer(d, d) / n**5


def rhs(t, y):
    r, v, mass, lr, lv, lm = y[:3], y[3:6], y[6], y[7:10], y[10:13], y[13]
    rm, rs = bodies(t)
    g = -gm_e * pull(r) - gm_m * (pull(r - rm) + pull(rm)) - gm_s * (pull(r - rs) + pull(rs))
    G = -gm_e * K(r) - gm_m * K(r - rm) - gm_s * K(r - rs)
    n = np.linalg.norm(lv)
    dy = np.empty(14)
    dy[:3] = v
    dy[3:6] = g - tmax / mass * lv / n
    dy[6] = -tmax / c
    dy[7:10] = -G @ lv
    dy[10:13] = -lr
    dy[13] = -tmax * n / mass**2
    return dy


departure = mapped(j['initial'], 0.0, False)
arrival = mapped(j['target'], tf, True)
print('departure: |recomputed - file| %.3e LU, %.3e VU' %
      (np.linalg.norm(departure[:3] - j['departure'][:3]),
       np.linalg.norm(departure[3:] - j['departure'][3:])))
print('arrival:   |recomputed - file| %.3e LU, %.3e VU' %
      (np.linalg.norm(arrival[:3] - j['arrival'][:3]),
       np.linalg.norm(arrival[3:] - j['arrival'][3:])))
y0 = np.concatenate([departure, [1.0], lam])
sol = solve_ivp(rhs, (0.0, tf), y0, method='DOP853', rtol=rtol, atol=rtol)
if not sol.success:
    sys.exit('integration failed: ' + sol.message)
yf = sol.y[:, -1]
dr = np.linalg.norm(yf[:3] - arrival[:3]); dv = np.linalg.norm(yf[3:6] - arrival[3:])
vu_mps = lu * 1e3 / tu
print('DOP853 rtol %g, %d steps: |r(tf) - arrival| %.3e LU (%.3e km), |v(tf) - arrival| %.3e VU '
      '(%.3e m/s), m(tf) %.12f against 1 - m_p %.12f, lm(tf) %.2e' %
      (rtol, sol.t.size - 1, dr, dr * lu, dv, dv * vu_mps, yf[6], 1 - j['m_p'], yf[13]))
tol = j['tolerances']
ok = dr < tol['pos_err_lu'] and dv < tol['vel_err_vu']
print('%s: end point within the file\'s tolerances, %.1e LU and %.1e VU' %
      ('PASS' if ok else 'FAIL', tol['pos_err_lu'], tol['vel_err_vu']))
sys.exit(0 if ok else 1)
