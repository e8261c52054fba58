#!/usr/bin/python3
"""NumPy/SciPy reference of lhdopt's frequency-domain ensemble evaluation (the benchmark).

    /usr/bin/python3 bench/response_numpy.py DIR [REPEATS]

DIR is written by `build/bench/bench_response --export DIR` (bench/compare_numpy.sh does both).
For each vehicle in DIR it recomputes the weighted r.m.s. seat accelerations awx, awy, awz of
every scenario on the exported grid, written as an experienced NumPy user would (vectorized
over frequency, one batched numpy.linalg.solve per scenario), times the whole ensemble (best
of REPEATS, default 10, file loading excluded) and prints that time, lhdopt's time
(c_timing.csv), their ratio (NumPy / lhdopt) and the worst relative difference of the results.
Exit status 1 if any difference exceeds 1e-6 relative. Run it through compare_numpy.sh, which
also sets the glibc malloc tunables that keep NumPy's temporaries from being re-faulted.

Mathematics: docs/study-format.md (frequency domain) and docs/architecture.md (weightings).
"""
import csv
import os
import sys
import time

# Single-threaded BLAS/LAPACK, as lhdopt is timed (must be set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.integrate import trapezoid  # noqa: E402

VEHICLES = ("seed-6dof", "r1700g")
N0 = 0.1          # ISO 8608 reference spatial frequency, cycles/m
TOLERANCE = 1e-6  # relative
# ISO 2631-1 Annex A / ISO 8041-1 parameters (docs/architecture.md): f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K
INF = np.inf
WEIGHTINGS = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
}
AXIS_WEIGHTING = ("Wd", "Wd", "Wk")  # seated health: x, y Wd; z Wk


def weighting(name, f):
    """Complex H = Hh Hl Ht Hs at s = i 2 pi f; an infinite frequency drops its stage term."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, gain = WEIGHTINGS[name]
    s = 2j * np.pi * f
    w = lambda fk: 2.0 * np.pi * fk
    inv = lambda fk: 0.0 if np.isinf(fk) else 1.0 / w(fk)  # 1/w, 0 for an absent stage
    hh = 1.0 / (1.0 + np.sqrt(2.0) * w(f1) / s + (w(f1) / s) ** 2)
    hl = 1.0 / (1.0 + np.sqrt(2.0) * s * inv(f2) + (s * inv(f2)) ** 2)
    ht = gain * (1.0 + s * inv(f3)) / (1.0 + s * inv(f4) / q4 + (s * inv(f4)) ** 2)
    if np.isinf(f5):
        hs = 1.0
    else:
        hs = ((w(f5) / w(f6)) ** 2 * (1.0 + s / (q5 * w(f5)) + (s / w(f5)) ** 2)
              / (1.0 + s / (q6 * w(f6)) + (s / w(f6)) ** 2))
    return hh * hl * ht * hs


def load_vehicle(folder):
    """Grid, scenario table and per-scenario model arrays of one exported vehicle."""
    read = lambda name: np.loadtxt(os.path.join(folder, name), delimiter=",", ndmin=2)
    grid = read("grid.csv")[:, 0]
    with open(os.path.join(folder, "scenarios.csv"), newline="") as fh:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    models = []
    for r in rows:
        s = int(r["scenario"])
        m = {k: read(f"s{s}_{k}.csv") for k in ("M", "K", "C", "Bk", "Bc", "seat")}
        contacts = read(f"s{s}_contacts.csv")
        m["track"], m["x"] = contacts[:, 0], contacts[:, 1]
        models.append(m)
    with open(os.path.join(folder, "c_timing.csv"), newline="") as fh:
        c_seconds = float(next(csv.DictReader(fh))["seconds_per_ensemble"])
    return grid, rows, models, c_seconds


def scenario_aw(f, w2, m, sc):
    """awx, awy, awz of one scenario; w2 = |W(f)|^2 per axis, shape (F, 3)."""
    v = sc["speed_m_s"]
    om = 2.0 * np.pi * f
    # contacts: weights on the road components [S, A] and delays behind the leading contact
    two_tracks = np.any(m["track"] != 0)
    track = m["track"] if two_tracks else np.zeros_like(m["track"])
    weights = np.stack([np.ones_like(track), track], 1)                     # (p, 2)
    tau = (m["x"].max() - m["x"]) / v
    # road: one-sided temporal displacement PSD (waviness 2) and left/right coherence
    n = f / v
    g = sc["gd_n0_m3"] * N0**2 / (n**2 + sc["n_min"] ** 2) / v
    gamma = {0: np.ones_like(n), 1: np.zeros_like(n),
             2: sc["n_c"] ** 2 / (n**2 + sc["n_c"] ** 2)}[int(sc["coherence"])]
    p_comp = np.stack([g * (1 + gamma) / 2, g * (1 - gamma) / 2] if two_tracks
                      else [g, np.zeros_like(g)], 1)                         # (F, 2)
    # dynamic stiffness stack and right-hand sides for both components, all frequencies
    z = m["K"] - (om**2)[:, None, None] * m["M"] + (1j * om)[:, None, None] * m["C"]  # (F, n, n)
    delay = np.exp(-1j * om[:, None] * tau)                                  # (F, p)
    bf = (m["Bk"] + (1j * om)[:, None, None] * m["Bc"]) * delay[:, None, :]  # (F, n, p)
    x = np.linalg.solve(z, bf @ weights)                                     # (F, n, 2)
    acc = -(om**2)[:, None, None] * (m["seat"] @ x)                          # (F, 3, 2)
    psd = w2 * np.einsum("fak,fk->fa", np.abs(acc) ** 2, p_comp)             # (F, 3)
    return np.sqrt(trapezoid(psd, f, axis=0))


def ensemble_aw(f, models, rows):
    w2 = np.stack([np.abs(weighting(name, f)) ** 2 for name in AXIS_WEIGHTING], 1)
    return np.array([scenario_aw(f, w2, m, sc) for m, sc in zip(models, rows)])


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    root, repeats = sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else 10
    failed = False
    for name in VEHICLES:
        grid, rows, models, c_seconds = load_vehicle(os.path.join(root, name))
        best = np.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            aw = ensemble_aw(grid, models, rows)
            best = min(best, time.perf_counter() - t0)
        ref = np.array([[r["awx"], r["awy"], r["awz"]] for r in rows])
        # an axis without motion (seed 6-DOF x, y) has no meaningful relative difference
        used = ref >= 1e-9 * ref[:, 2:3]
        rel = np.where(used, np.abs(aw - ref) / np.where(used, ref, 1.0), 0.0)
        worst = rel.max(axis=0)
        failed |= bool(worst.max() > TOLERANCE)
        print(f"{name}: {len(rows)} scenarios, {models[0]['M'].shape[0]} DOF, {grid.size} "
              f"frequencies\n  NumPy  {best * 1e3:9.3f} ms per ensemble (best of {repeats})\n"
              f"  lhdopt {c_seconds * 1e3:9.3f} ms per ensemble\n"
              f"  ratio NumPy/lhdopt {best / c_seconds:8.2f}  (goal >= 100)\n"
              "  worst relative difference  " + "  ".join(
                  f"a{ax} {d:.2e}" if used[:, i].any() else f"a{ax} (no motion)"
                  for i, (ax, d) in enumerate(zip("xyz", worst))))
    print("results agree to 1e-6" if not failed else "DIFFERENCE ABOVE 1e-6 RELATIVE")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
