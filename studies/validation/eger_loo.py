#!/usr/bin/env python3
"""Leave-one-out calibration of a bundled LHD model on the seat vibration Eger et al. (2008)
measured on seven LHDs (docs/validation-eger.md).

The unknowns are fleet-wide: the road roughness Gd(n0) and the r.m.s. of the two operating forces
`traction` (fore-aft wheel force) and `lateral` (lateral wheel force). The response is linear in
independent inputs, so each axis' mean square is the sum of three unit responses:
    aw_a^2 = g R_a + t^2 X_a + s^2 Y_a
with g the road's Gd(n0) in units of the reference road and t, s multipliers of the file's force
r.m.s. A fit minimises the squared log errors of the machines it sees, each divided by that
machine's coefficient of variation sd/mean (the measured spread of 5-min means), in two stages:
the road on awz (the forces act horizontally and add little to z), then the forces on awx and
awy with that road. (Fitting all three at once on all axes is ill-posed: the model gives one
answer for the whole fleet, so three parameters can match the three fleet means in many ways,
down to a road of zero.) Leaving each machine out in turn gives a prediction for a machine the
fit has not seen.

usage: eger_loo.py LHDOPT [VEHICLE.yaml] [--markdown]
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MEASURED = os.path.join(HERE, "eger2008-seat-wbv.csv")
GD_REF = 1.0e-3          # m^3, the reference road of the unit responses
SPEED_KMH = 10.0
LOAD_CASE = "loaded_tramming"


def measured():
    rows = {}
    with open(MEASURED) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            if r["lhd"] == "overall":
                continue
            rows.setdefault(r["lhd"], {})[r["stat"]] = [float(r[a]) for a in ("awx", "awy", "awz")]
    return {k: (v["mean"], v["sd"]) for k, v in rows.items()}


def force_rms(vehicle, name):
    text = open(vehicle).read()
    text = text[text.index("operating_forces:"):]
    block = re.search(r"- name: %s\n(.*?)(?=\n  - name:|\Z)" % name, text, re.S).group(1)
    m = re.search(r"rms: (?:\{value: )?([0-9.eE+-]+)", block)
    return float(m.group(1))


def unit_responses(lhdopt, vehicle):
    """aw^2 per axis for the reference road alone and each force alone (file r.m.s.)."""
    cases = {"road": (GD_REF, 0, 0), "traction": (1e-16, 1, 0), "lateral": (1e-16, 0, 1)}
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for key, (gd, t, s) in cases.items():
            study = os.path.join(tmp, key + ".yaml")
            with open(study, "w") as f:
                f.write(f"name: loo_{key}\nvehicle: {os.path.abspath(vehicle)}\n"
                        "ensemble:\n  road_model: {coherence: rational, coherence_cutoff: 0.2}\n"
                        "  scenarios:\n"
                        f"    - {{name: haul, load_case: {LOAD_CASE}, road: {{gd_n0: {gd}}}, "
                        f"speed_kmh: {SPEED_KMH}, hours: 7,\n"
                        f"       operating_forces: {{traction: {t}, lateral: {s}, bucket: 0}}}}\n")
            res = subprocess.run([lhdopt, "response", study, "--format", "json"], check=True,
                                 capture_output=True, text=True)
            sc = json.loads(res.stdout)["scenarios"][0]
            out[key] = [sc[a] ** 2 for a in ("awx_m_per_s2", "awy_m_per_s2", "awz_m_per_s2")]
    return out


def model(units, theta):
    g, t, s = (math.exp(x) for x in theta)
    return [math.sqrt(g * units["road"][a] + t * t * units["traction"][a] +
                      s * s * units["lateral"][a]) for a in range(3)]


OFF = -60.0  # log multiplier of an input left out of the model


def cost(units, data, theta, axes):
    pred = model(units, theta)
    return sum(((math.log(pred[a]) - math.log(mean[a])) / (sd[a] / mean[a])) ** 2
               for mean, sd in data for a in axes)


def nelder_mead(f, x0, step=1.0, tol=1e-12, iters=4000):
    n = len(x0)
    pts = [list(x0)] + [[x0[j] + (step if j == i else 0.0) for j in range(n)] for i in range(n)]
    vals = [f(p) for p in pts]
    for _ in range(iters):
        order = sorted(range(n + 1), key=lambda i: vals[i])
        pts, vals = [pts[i] for i in order], [vals[i] for i in order]
        if abs(vals[-1] - vals[0]) < tol:
            break
        c = [sum(p[j] for p in pts[:-1]) / n for j in range(n)]
        r = [c[j] + (c[j] - pts[-1][j]) for j in range(n)]
        fr = f(r)
        if fr < vals[0]:
            e = [c[j] + 2 * (c[j] - pts[-1][j]) for j in range(n)]
            fe = f(e)
            pts[-1], vals[-1] = (e, fe) if fe < fr else (r, fr)
        elif fr < vals[-2]:
            pts[-1], vals[-1] = r, fr
        else:
            k = [c[j] + 0.5 * (pts[-1][j] - c[j]) for j in range(n)]
            fk = f(k)
            if fk < vals[-1]:
                pts[-1], vals[-1] = k, fk
            else:
                pts = [pts[0]] + [[pts[0][j] + 0.5 * (p[j] - pts[0][j]) for j in range(n)]
                                  for p in pts[1:]]
                vals = [vals[0]] + [f(p) for p in pts[1:]]
    return pts[0]


def fit_free(units, data, theta, free, axes):
    """Minimise over the parameters flagged in `free`, the others held at theta's values."""
    idx = [i for i in range(3) if free[i]]

    def f(x):
        th = list(theta)
        for i, v in zip(idx, x):
            th[i] = v
        return cost(units, data, th, axes)

    best = None
    for start in (0.0, 1.5, 3.0):
        x = nelder_mead(f, [start] * len(idx))
        if best is None or f(x) < f(best):
            best = x
    th = list(theta)
    for i, v in zip(idx, best):
        th[i] = v
    return th


def fit(units, data, with_forces):
    """Road on awz; then, with_forces, the two forces on awx and awy with that road. (Iterating
    the two stages is no better posed: where a force adds z, as the lateral force does through
    the roll of an offset cab, the iteration trades the road for forces until the road is 0.)"""
    th = fit_free(units, data, [0.0, OFF, OFF], (1, 0, 0), (2,))
    if with_forces:
        th = fit_free(units, data, th, (0, 1, 1), (0, 1))
    return th


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if not args:
        sys.exit(__doc__)
    lhdopt = args[0]
    vehicle = args[1] if len(args) > 1 else os.path.join(ROOT, "studies/vehicles/r1700g-3d.yaml")
    meas = measured()
    units = unit_responses(lhdopt, vehicle)
    names = list(meas)
    rms = {k: force_rms(vehicle, k) for k in ("traction", "lateral")}
    print(f"model {os.path.basename(vehicle)}, {LOAD_CASE}, {SPEED_KMH:g} km/h")
    print("unit responses aw^2 (x, y, z): road Gd %.0e m^3 %s; traction %g N %s; lateral %g N %s"
          % (GD_REF, units["road"], rms["traction"], units["traction"], rms["lateral"],
             units["lateral"]))
    for label, forces in (("road only", False), ("road + operating forces", True)):
        th_all = fit(units, [meas[k] for k in names], forces)
        g, t, s = (math.exp(x) for x in th_all)
        print(f"\n## {label}: fit on all seven")
        print(f"Gd(n0) = {g * GD_REF:.6g} m^3, " +
              (f"traction rms = {t * rms['traction']:.6g} N, lateral rms = "
               f"{s * rms['lateral']:.6g} N" if forces else "operating forces off"))
        p = model(units, th_all)
        print(f"fleet model awx {p[0]:.3f} awy {p[1]:.3f} awz {p[2]:.3f}; awx/awz {p[0]/p[2]:.2f}, "
              f"awy/awz {p[1]/p[2]:.2f}")
        print("\n| LHD | measured awx | awy | awz | predicted (left out) awx | awy | awz |"
              " error x | y | z | error/sd x | y | z | left-out fit Gd m^3, traction N, lateral N |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        sq = [0.0, 0.0, 0.0]
        within = 0
        for k in names:
            th = fit(units, [meas[j] for j in names if j != k], forces)
            pr = model(units, th)
            mean, sd = meas[k]
            err = [100 * (pr[a] / mean[a] - 1) for a in range(3)]
            zs = [(pr[a] - mean[a]) / sd[a] for a in range(3)]
            within += sum(abs(z) <= 1 for z in zs)
            for a in range(3):
                sq[a] += (pr[a] - mean[a]) ** 2
            g, t, s = (math.exp(x) for x in th)
            print(f"| {k} | {mean[0]:.2f} ± {sd[0]:.2f} | {mean[1]:.2f} ± {sd[1]:.2f} | "
                  f"{mean[2]:.2f} ± {sd[2]:.2f} | {pr[0]:.3f} | {pr[1]:.3f} | {pr[2]:.3f} | "
                  f"{err[0]:+.0f} % | {err[1]:+.0f} % | {err[2]:+.0f} % | "
                  f"{zs[0]:+.2f} | {zs[1]:+.2f} | {zs[2]:+.2f} | "
                  f"{g * GD_REF:.3g}, " +
                  (f"{t * rms['traction']:.3g}, {s * rms['lateral']:.3g} |" if forces else "-, - |"))
        n = len(names)
        print(f"\nleave-one-out r.m.s. error: x {math.sqrt(sq[0]/n):.3f}, y {math.sqrt(sq[1]/n):.3f}, "
              f"z {math.sqrt(sq[2]/n):.3f} m/s^2; {within} of {3*n} predictions within one sd")


if __name__ == "__main__":
    main()
