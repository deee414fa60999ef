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
# as lt3b's own re-integration judged it; exit 1 on FAIL.
#
# A minimum-fuel file (kind "ephemeris_fuel") is integrated with its throttle: S = 1 - c |lv| / m
# - lm, u = 1 where S <= 0 and u = 0 where S > 0 (the file's smoothing must be 0: bang-bang),
# thrust, m' and lm' scaled by u; bang-bang arcs end at solve_ivp's terminal events on S (a burn at
# S rising through 0, a coast at S falling) and the next starts there with u flipped. PASS when
# the end point and lm(tf) are within the file's tolerances and the switches are the file's in
# number and direction.
#
# The independent variable is Sundman's s, dt/ds = |r| (r from the Earth), with t integrated as a
# 15th component and the end located as the event t = tf: DOP853's floor (rtol 100 machine
# epsilons, 2.2e-14, on an RMS norm) is too loose for the perigee passes in t. Measured on 5 N's
# N_rev 8 fuel file (docs/ephemeris/README.md): in t the end point moves from 8.5e-8 VU (rtol
# 1e-13) to 1.6e-8 (2.3e-14), and halving the largest step changes it by 10 %; in s it ends
# 5.2e-9 VU from the arrival at both, where lt3b's RKF78 ends at 1e-15 and 1e-16 (4.1e-9, 5.0e-9).
# rtol defaults to the file's check_rel (fuel: its re-integration's), raised to that floor.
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
if j.get('kind') not in ('ephemeris', 'ephemeris_fuel'):
    sys.exit('%s: kind must be "ephemeris" or "ephemeris_fuel"' % sys.argv[1])
fuel = j['kind'] == 'ephemeris_fuel'
if fuel and j['smoothing'] != 0:
    sys.exit('%s: smoothing must be 0 (bang-bang), got %g' % (sys.argv[1], j['smoothing']))
file_rtol = j['tolerances']['reintegration' if fuel else 'check_rel']
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else max(file_rtol, RTOL_FLOOR)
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


def switching(y):
    return 1.0 - c * np.linalg.norm(y[10:13]) / y[6] - y[13]


def rhs(t, y, u=1.0):
    r, v, mass, lr, lv, lm = y[:3], y[3:6], y[6], y[7:10], y[10:13], y[13]
    rm, rs = bodies(t)
    g = -gm_e * pull(r) - gm_m * (pull(r - rm) + pull(rm)) - gm_s * (pull(r - rs) + pull(rs))
    G = -gm_e * K(r) - gm_m * K(r - rm) - gm_s * K(r - rs)
    n = np.linalg.norm(lv)
    dy = np.empty(14)
    dy[:3] = v
    dy[3:6] = g - u * tmax / mass * lv / n
    dy[6] = -u * tmax / c
    dy[7:10] = -G @ lv
    dy[10:13] = -lr
    dy[13] = -u * tmax * n / mass**2
    return dy


def rhs_s(s, z, u=1.0):
    # z = [y, t]: dz/ds = |r| [dy/dt, 1].
    r = np.linalg.norm(z[:3])
    return r * np.append(rhs(z[14], z[:14], u), 1.0)


def at_tf(s, z, u):
    return z[14] - tf


at_tf.terminal = True

# solve_ivp looks for sign changes of S only at its step ends: steps of at most 1e-3 in s (1e-3
# |r| TU, and the transfer stays within 1 LU of the Earth) see any arc longer than 1e-3 TU (as
# scripts/check_fuel.py in the CR3BP).
MAX_STEP = 1e-3


def integrate(y0, with_switches):
    # Arc by arc in s, u constant on each; returns the state at t = tf (None if the integration
    # failed), the switches (t, "on" / "off"), the steps and the last solve_ivp result.
    z, s, switches, steps = np.append(y0, 0.0), 0.0, [], 0
    u = 1.0 if not with_switches or switching(z) <= 0 else 0.0
    while True:
        events, max_step = [at_tf], np.inf
        if with_switches:
            sw = lambda ss, zz, uu: switching(zz)
            sw.terminal = True
            sw.direction = 1.0 if u == 1.0 else -1.0
            events, max_step = [at_tf, sw], MAX_STEP
        if switches:
            # Off the switch just located (1e-9 in s on the new arc), so that its own root is not
            # found again as the new arc's first event.
            nudge = solve_ivp(rhs_s, (s, s + 1e-9), z, method='DOP853', rtol=rtol, atol=rtol,
                              args=(u,))
            s, z = nudge.t[-1], nudge.y[:, -1]
        # s never reaches the span's end: the event t = tf ends every last arc.
        sol = solve_ivp(rhs_s, (s, s + 1e3), z, method='DOP853', rtol=rtol, atol=rtol, args=(u,),
                        events=events, max_step=max_step)
        steps += sol.t.size - 1
        if sol.status != 1:
            return None, switches, steps, sol
        if sol.t_events[0].size > 0:
            return sol.y_events[0][0][:14], switches, steps, sol
        s, z = sol.t_events[1][0], sol.y_events[1][0]
        u = 1.0 - u
        switches.append((z[14], 'on' if u == 1.0 else 'off'))


departure = mapped(j['initial'], 0.0, False)
arrival = mapped(j['target'], tf, True)
print('departure: |recomputed - file| %.3e LU, %.3e VU' %
      (np.linalg.norm(departure[:3] - j['departure'][:3]),
       np.linalg.norm(departure[3:] - j['departure'][3:])))
print('arrival:   |recomputed - file| %.3e LU, %.3e VU' %
      (np.linalg.norm(arrival[:3] - j['arrival'][:3]),
       np.linalg.norm(arrival[3:] - j['arrival'][3:])))
y0 = np.concatenate([departure, [1.0], lam])
yf, switches, steps, sol = integrate(y0, fuel)
if yf is None:
    sys.exit('integration failed: ' + (sol.message if sol.status < 0 else 'tf not reached'))
dr = np.linalg.norm(yf[:3] - arrival[:3]); dv = np.linalg.norm(yf[3:6] - arrival[3:])
vu_mps = lu * 1e3 / tu
print('DOP853 in s, rtol %g, %d steps: |r(tf) - arrival| %.3e LU (%.3e km), |v(tf) - arrival| %.3e VU '
      '(%.3e m/s), m(tf) %.12f against 1 - m_p %.12f, lm(tf) %.2e' %
      (rtol, steps, dr, dr * lu, dv, dv * vu_mps, yf[6], 1 - j['m_p'], yf[13]))
tol = j['tolerances']
ok = dr < tol['pos_err_lu'] and dv < tol['vel_err_vu']
if fuel:
    file_sw = j['switches']
    same = len(switches) == len(file_sw) and all(a[1] == b['to'] for a, b in zip(switches, file_sw))
    dt = max((abs(a[0] - b['t']) for a, b in zip(switches, file_sw)), default=0.0)
    print('switches: %d (file %d, same directions: %s), max |t_switch - file| %.2e TU' %
          (len(switches), len(file_sw), same, dt))
    ok = ok and abs(yf[13]) < tol['lm_tf'] and same
print('%s: end point within the file\'s tolerances, %.1e LU and %.1e VU%s' %
      ('PASS' if ok else 'FAIL', tol['pos_err_lu'], tol['vel_err_vu'],
       ', lm(tf) and the switches' if fuel else ''))
sys.exit(0 if ok else 1)
