#!/usr/bin/python3
"""NumPy/SciPy reference of lhdopt's frequency-domain ensemble evaluation (the benchmark).

    /usr/bin/python3 bench/response_numpy.py DIR [REPEATS] [--lines]

DIR is written by `build/bench/bench_response --export DIR` (bench/run and
bench/compare_numpy.sh do both). For each case in DIR (a folder per vehicle or study) it
recomputes the weighted r.m.s. seat accelerations awx, awy, awz of every scenario on the
exported grid - road and operating forces, series branches (rolling tyres' slip dampers) in the
dynamic stiffness - written as an experienced NumPy user would (vectorized over frequency, one
batched numpy.linalg.solve per scenario), times the whole ensemble (CPU time on one thread,
median of REPEATS, default 10, file loading excluded) and prints that time, lhdopt's time on the
same grid (c_timing.csv, also CPU time on one thread), their ratio (NumPy / lhdopt) and the
worst relative difference of the results. Exit status 1 if any difference exceeds 1e-6
relative. Run it through bench/run or compare_numpy.sh, which also set the glibc malloc
tunables that keep NumPy's temporaries from being re-faulted. With --lines it prints one line
per case for bench/run instead: "numpy CASE NUMPY_MS LHDOPT_MS MAX_REL_DIFF".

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
    def read(name):
        path = os.path.join(folder, name)
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            return None
        return np.loadtxt(path, delimiter=",", ndmin=2)
    grid = read("grid.csv")[:, 0]
    with open(os.path.join(folder, "scenarios.csv"), newline="") as fh:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    models = []
    for r in rows:
        s = int(r["scenario"])
        m = {k: read(f"s{s}_{k}.csv") for k in ("M", "K", "C", "Bk", "Bc", "seat", "Bf",
                                                 "forces", "series", "series_map")}
        contacts = read(f"s{s}_contacts.csv")
        m["track"], m["x"] = contacts[:, 0], contacts[:, 1]
        models.append(m)
    with open(os.path.join(folder, "c_timing.csv"), newline="") as fh:
        c_seconds = float(next(csv.DictReader(fh))["seconds_per_ensemble"])
    return grid, rows, models, c_seconds


def force_psd(f, rms, centre_hz, zeta):
    """One-sided PSD of a band-pass operating force, N^2/Hz (core/lhd_operating_force.h)."""
    wc, w = 2.0 * np.pi * centre_hz, 2.0 * np.pi * f
    re, im = wc * wc - w * w, 2.0 * zeta * wc * w
    return 2.0 * rms * rms / (zeta * wc) * im * im / (re * re + im * im)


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
    if m["series"] is not None:
        # series branches k c s / (k + c s), c = c0 + c_speed / v: in Z, and -d z_m u at a contact
        k, c = m["series"][:, 0], m["series"][:, 1] + m["series"][:, 2] / v
        contact = m["series"][:, 3].astype(int)
        d = m["series_map"]                                                  # (b, n)
        zs = k * (1j * om[:, None] * c) / (k + 1j * om[:, None] * c)         # (F, b)
        dz = d.T[None, :, :] * zs[:, None, :]                                # (F, n, b)
        z = z + dz @ d
        at = contact >= 0
        if at.any():
            sel = np.zeros((d.shape[0], tau.size))
            sel[np.flatnonzero(at), contact[at]] = 1.0
            bf = bf - (dz @ sel) * delay[:, None, :]
    rhs = bf @ weights                                                       # (F, n, 2)
    psd_in = p_comp
    if m["Bf"] is not None:
        forces = m["forces"]
        rhs = np.concatenate([rhs, np.broadcast_to(m["Bf"], (f.size,) + m["Bf"].shape)], 2)
        psd_in = np.concatenate(
            [p_comp, np.stack([force_psd(f, *row) for row in forces], 1)], 1)
    x = np.linalg.solve(z, rhs)                                              # (F, n, k)
    acc = -(om**2)[:, None, None] * (m["seat"] @ x)                          # (F, 3, k)
    psd = w2 * np.einsum("fak,fk->fa", np.abs(acc) ** 2, psd_in)             # (F, 3)
    return np.sqrt(trapezoid(psd, f, axis=0))


def ensemble_aw(f, models, rows):
    w2 = np.stack([np.abs(weighting(name, f)) ** 2 for name in AXIS_WEIGHTING], 1)
    return np.array([scenario_aw(f, w2, m, sc) for m, sc in zip(models, rows)])


def cases(root):
    """The exported cases of DIR, in name order."""
    return sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))


def main():
    args = [a for a in sys.argv[1:] if a != "--lines"]
    lines = len(args) != len(sys.argv) - 1
    if len(args) not in (1, 2):
        sys.exit(__doc__)
    root, repeats = args[0], int(args[1]) if len(args) == 2 else 10
    failed = False
    for name in cases(root):
        grid, rows, models, c_seconds = load_vehicle(os.path.join(root, name))
        times = []
        for _ in range(repeats):
            t0 = time.process_time()
            aw = ensemble_aw(grid, models, rows)
            times.append(time.process_time() - t0)
        took = float(np.median(times))
        ref = np.array([[r["awx"], r["awy"], r["awz"]] for r in rows])
        # an axis without motion (seed 6-DOF x, y) has no meaningful relative difference
        used = ref >= 1e-9 * ref[:, 2:3]
        rel = np.where(used, np.abs(aw - ref) / np.where(used, ref, 1.0), 0.0)
        worst = rel.max(axis=0)
        failed |= bool(worst.max() > TOLERANCE)
        if lines:
            print(f"numpy {name} {took * 1e3:.6f} {c_seconds * 1e3:.6f} {worst.max():.3g}")
            continue
        print(f"{name}: {len(rows)} scenarios, {models[0]['M'].shape[0]} DOF, {grid.size} "
              f"frequencies\n  NumPy  {took * 1e3:9.3f} ms per ensemble (median of {repeats})\n"
              f"  lhdopt {c_seconds * 1e3:9.3f} ms per ensemble\n"
              f"  ratio NumPy/lhdopt {took / c_seconds:8.2f}  (goal >= 100)\n"
              "  worst relative difference  " + "  ".join(
                  f"a{ax} {d:.2e}" if used[:, i].any() else f"a{ax} (no motion)"
                  for i, (ax, d) in enumerate(zip("xyz", worst))))
    if not lines:
        print("results agree to 1e-6" if not failed else "DIFFERENCE ABOVE 1e-6 RELATIVE")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
