#!/usr/bin/env python3
# Independent check of an lt3b indirect solution file (`lt3b shoot/verify/scan --out`): integrates
# its extremal again from "initial", "lambda0" (multiplier 1) and m(0) = 1 over [0, "tf"] with a
# Dormand-Prince 5(4) of its own and the equations of METHOD.md section 2 written out from the
# text, sharing no code with lt3b, and prints the distance from "target", m(tf) against 1 - m_p,
# lm(tf), H and the lowest altitude over the Earth. With "touches" (the altitude bound's), the
# integration lands on each touch time t and adds 2 nu (r(t) - r_E) to [lr_x, lr_y, lr_z] there
# (r_E = [-mu, 0, 0]), computed here from nu and the state, and prints each touch's altitude,
# dS/dt = 2 (r - r_E).v and the jump's distance from the file's. With "arrival" of kind "halo"
# (the insertion phase free), the end point is compared with X_h(tau) instead of "target": the
# ballistic CR3BP (written out here too) integrated from "halo_initial" over "tau" TU (backward for
# tau < 0) by the same Dormand-Prince, and the transversality [lr, lv](tf) . f(X_h(tau)) is
# recomputed (0 at the optimal phase); X_h(tau) is also compared with the file's "state". Pure
# Python, no packages.
#
# A file that records its "tolerances" (lt3b writes them since the convergence rule is stated
# there) is judged by them: the default rtol is its check_rel (the tolerance of lt3b's own
# re-integration), and the last line says whether the end point, each touch and the
# transversality meet the file's thresholds here. Older files have no "tolerances": rtol 1e-12
# and no verdict.
#
#     scripts/check_indirect.py docs/2N/indirect.json [rtol, default the file's check_rel or 1e-12]
#
# A file with nothing to integrate (tf not positive, or lv(0) = 0: an lt3b scan before it stopped
# writing the files of guides that produced no extremal) is named with its status, exit 1.
import json, math, sys
j = json.load(open(sys.argv[1]))
if not j.get('tf', 0) > 0 or not any(j.get('lambda0', [0] * 7)[3:6]):
    sys.exit(f"{sys.argv[1]}: no extremal to integrate (tf {j.get('tf')}, status "
             f"{j.get('status', 'unknown')}: {j.get('message', '')})")
tol = j.get('tolerances')
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else (tol['check_rel'] if tol else 1e-12)
mu = j['mu']; T = j['engine']['tmax']; c = j['engine']['c']
x0 = j['initial']; lam = j['lambda0']; tf = j['tf']; tgt = j['target']
def rhs(y):
    x, yy, z, vx, vy, vz, m, lx, ly, lz, lvx, lvy, lvz, lm = y
    r1 = math.sqrt((x + mu)**2 + yy**2 + z**2); r2 = math.sqrt((x - 1 + mu)**2 + yy**2 + z**2)
    a1 = (1 - mu) / r1**3; a2 = mu / r2**3
    gx = x - a1 * (x + mu) - a2 * (x - 1 + mu); gy = yy - a1 * yy - a2 * yy; gz = -a1 * z - a2 * z
    nlv = math.sqrt(lvx**2 + lvy**2 + lvz**2); acc = T / m
    ux, uy, uz = -lvx / nlv, -lvy / nlv, -lvz / nlv
    # G = dg/dr
    b1 = 3 * (1 - mu) / r1**5; b2 = 3 * mu / r2**5
    dx1, dx2 = x + mu, x - 1 + mu
    Gxx = 1 - a1 - a2 + b1 * dx1**2 + b2 * dx2**2
    Gyy = 1 - a1 - a2 + b1 * yy**2 + b2 * yy**2
    Gzz = -a1 - a2 + b1 * z**2 + b2 * z**2
    Gxy = b1 * dx1 * yy + b2 * dx2 * yy
    Gxz = b1 * dx1 * z + b2 * dx2 * z
    Gyz = b1 * yy * z + b2 * yy * z
    dlx = -(Gxx * lvx + Gxy * lvy + Gxz * lvz)
    dly = -(Gxy * lvx + Gyy * lvy + Gyz * lvz)
    dlz = -(Gxz * lvx + Gyz * lvy + Gzz * lvz)
    # h(v) = [2 vy, -2 vx, 0]; Hv^T lv = [-2 lvy, 2 lvx, 0]
    dlvx = -lx + 2 * lvy; dlvy = -ly - 2 * lvx; dlvz = -lz
    return [vx, vy, vz, gx + 2 * vy + acc * ux, gy - 2 * vx + acc * uy, gz + acc * uz, -T / c,
            dlx, dly, dlz, dlvx, dlvy, dlvz, -T * nlv / m**2]
def ham(y):
    d = rhs(y)
    return sum(y[7 + i] * d[i] for i in range(6)) + y[13] * d[6] + 1.0
A = [[], [1/5], [3/40, 9/40], [44/45, -56/15, 32/9], [19372/6561, -25360/2187, 64448/6561, -212/729],
     [9017/3168, -355/33, 46732/5247, 49/176, -5103/18656], [35/384, 0, 500/1113, 125/192, -2187/6784, 11/84]]
C = [0, 1/5, 3/10, 4/5, 8/9, 1, 1]
B = [35/384, 0, 500/1113, 125/192, -2187/6784, 11/84, 0]
E = [71/57600, 0, -71/16695, 71/1920, -17253/339200, 22/525, -1/40]
y = list(x0) + [1.0] + list(lam); t = 0.0; h = 1e-4; H0 = ham(y); hmax = 0; steps = 0
rmin = 1e9
touches = j.get('touches', []); nxt = 0; touch_lines = []; touch_checks = []
while t < tf:
    stop = touches[nxt]['t'] if nxt < len(touches) else tf
    h = min(h, stop - t)
    k = []
    for s in range(7):
        ys = [y[i] + h * sum(A[s][q] * k[q][i] for q in range(s)) for i in range(14)]
        k.append(rhs(ys))
    yn = [y[i] + h * sum(B[q] * k[q][i] for q in range(7)) for i in range(14)]
    err = max(abs(h * sum(E[q] * k[q][i] for q in range(7))) / (rtol * (1 + max(abs(y[i]), abs(yn[i])))) for i in range(14))
    if err <= 1:
        t += h; y = yn; steps += 1
        hmax = max(hmax, abs(ham(y) - H0))
        rmin = min(rmin, math.sqrt((y[0] + mu)**2 + y[1]**2 + y[2]**2))
        if nxt < len(touches) and t == stop:
            d = [y[0] + mu, y[1], y[2]]; nu = touches[nxt]['nu']
            jump = [2 * nu * di for di in d]
            h_before = ham(y)
            for i in range(3): y[7 + i] += jump[i]
            alt = math.sqrt(sum(di * di for di in d)) * j['units']['lu_km'] - 6378.137
            sdot = 2 * sum(d[i] * y[3 + i] for i in range(3))
            dj = math.sqrt(sum((jump[i] - touches[nxt]['jump'][i])**2 for i in range(3)))
            touch_checks.append((alt - (j['min_altitude_bound_km'] or 0.0), sdot / (2 * math.sqrt(sum(di * di for di in d)))))
            touch_lines.append(f"touch {nxt} at t {t:.12f}: altitude {alt:.9f} km, dS/dt {sdot:.2e}, "
                               f"H jump {ham(y) - h_before:.2e}, |jump - file's| {dj:.1e}")
            nxt += 1
    h *= min(5, max(0.2, 0.9 * err ** (-0.2))) if err > 0 else 5
def ballistic(x):
    px, py, pz, vx, vy, vz = x
    r1 = math.sqrt((px + mu)**2 + py**2 + pz**2); r2 = math.sqrt((px - 1 + mu)**2 + py**2 + pz**2)
    a1 = (1 - mu) / r1**3; a2 = mu / r2**3
    return [vx, vy, vz, px + 2 * vy - a1 * (px + mu) - a2 * (px - 1 + mu),
            py - 2 * vx - a1 * py - a2 * py, -a1 * pz - a2 * pz]
def flow(x, duration):
    # Dormand-Prince 5(4) on the ballistic field, duration of either sign.
    x = list(x); t = 0.0; sgn = 1.0 if duration >= 0 else -1.0; span = abs(duration); hh = 1e-4
    while t < span:
        hh = min(hh, span - t)
        k = []
        for s_ in range(7):
            xs = [x[i] + sgn * hh * sum(A[s_][q] * k[q][i] for q in range(s_)) for i in range(6)]
            k.append(ballistic(xs))
        xn = [x[i] + sgn * hh * sum(B[q] * k[q][i] for q in range(7)) for i in range(6)]
        e = max(abs(hh * sum(E[q] * k[q][i] for q in range(7))) / (rtol * (1 + max(abs(x[i]), abs(xn[i])))) for i in range(6))
        if e <= 1:
            t += hh; x = xn
        hh *= min(5, max(0.2, 0.9 * e ** (-0.2))) if e > 0 else 5
    return x
arrival = j.get('arrival') or {'kind': 'point'}
if arrival['kind'] == 'halo':
    tgt = flow(arrival['halo_initial'], arrival['tau'])
    state_gap = math.sqrt(sum((tgt[i] - arrival['state'][i])**2 for i in range(6)))
    fx = ballistic(tgt)
    trans = sum(y[7 + i] * fx[i] for i in range(6))
pos = math.sqrt(sum((y[i] - tgt[i])**2 for i in range(3))); vel = math.sqrt(sum((y[i] - tgt[i])**2 for i in range(3, 6)))
print(f"{sys.argv[1]} rtol {rtol:g}: steps {steps}, |r - rf| {pos:.2e} LU, |v - vf| {vel:.2e} VU, m(tf) {y[6]:.15f} (1 - m_p {1 - j['m_p']:.15f}), lm(tf) {y[13]:.2e}, H(0) {H0:.2e}, H drift {hmax:.2e}, min alt {(rmin * j['units']['lu_km'] - 6378.137):.1f} km")
for line in touch_lines: print(line)
if arrival['kind'] == 'halo':
    print(f"arrival on the halo at tau {arrival['tau']:.12f} TU ({360 * arrival['tau'] / arrival['halo_period']:.4f} deg of phase): "
          f"X_h(tau) from halo_initial here vs the file's state {state_gap:.2e}, end point vs X_h(tau) {pos:.2e} LU / {vel:.2e} VU, "
          f"transversality [lr, lv](tf) . f(X_h(tau)) {trans:.2e}")
if tol:
    # The file's rule (its description states it) on this integration's end point and touches.
    checks = [('|r - rf|', pos, tol['pos_err_lu']), ('|v - vf|', vel, tol['vel_err_vu'])]
    for k, (gap, speed) in enumerate(touch_checks):
        checks += [(f'touch {k} |altitude - bound|', abs(gap), tol['touch_altitude_km']),
                   (f'touch {k} radial speed', abs(speed), tol['touch_radial_speed_vu'])]
    if arrival['kind'] == 'halo':
        checks.append(('transversality', abs(trans), tol['transversality']))
    failed = [f"{name} {value:.2e} >= {limit:g}" for name, value, limit in checks if not value < limit]
    print(f"the file's tolerances: {'all met' if not failed else 'missed: ' + ', '.join(failed)} "
          f"(file says converged: {str(j['converged']).lower()})")
