#!/usr/bin/python3
"""SciPy reference of lhdopt's covariance path (the benchmark).

    /usr/bin/python3 bench/covariance_scipy.py DIR [REPEATS] [--lines]

DIR is written by `build/bench/bench_response --export DIR` (bench/run does both). For each case
in DIR and each scenario it reads the covariance path's own linear system - vehicle, road
shaping filters (one copy per contact group), operating-force filters and the ISO 2631-1
weighting filters as one state space z' = A z + B w driven by unit white noises, output rows
y = C z (lhd_response_system_build) - and computes the stationary covariance P with one
scipy.linalg.solve_continuous_lyapunov per scenario:

    A P + P A^T + Q = 0,   Q = sum_g B_g B_g^T + B_F B_F^T
                               + sum_{tau_h > tau_g} (E B_g B_h^T + B_h B_g^T E^T),
    E = expm(A (tau_h - tau_g)),

B_g the two road noises of contact group g (the same noises reach group h tau_h - tau_g
later), B_F the forces' noises. This is lhdopt's exact wheelbase delay, not a Pade
approximation: the delayed cross term e^{A d} X_gh of lhdopt (A X_gh + X_gh A^T + B_g B_h^T = 0)
solves the same Lyapunov equation with the right-hand side E B_g B_h^T (E commutes with A), so
the whole covariance is one solve (after a diagonal balancing of A, without which
Bartels-Stewart loses up to 1e-6 on this badly scaled system). The variances are
diag(C P C^T): the three weighted seat axes and every constraint output, the work of lhdopt's
covariance path. It times the ensemble
(CPU time on one thread, median of REPEATS, default 5, file loading excluded; the matrices are
given to SciPy, while lhdopt's time, lhd_ensemble_evaluate on one thread from c_timing.csv,
includes assembling the models and building the systems), prints the ratio SciPy / lhdopt and
the largest relative difference of the r.m.s. values (against s*_cov_rms.csv). Exit status 1
above 1e-6. With --lines: one line per case for bench/run, "scipy CASE SCIPY_MS LHDOPT_MS
MAX_REL_DIFF".
"""
import csv
import os
import sys
import time

# Single-threaded BLAS/LAPACK, as lhdopt is timed (must be set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.linalg import expm, matrix_balance, solve_continuous_lyapunov  # noqa: E402

TOLERANCE = 1e-6  # relative


def read(folder, name):
    return np.loadtxt(os.path.join(folder, name), delimiter=",", ndmin=2)


def load_case(folder):
    """Per scenario (A, B, C, delays, lhdopt's r.m.s.) and lhdopt's covariance time."""
    with open(os.path.join(folder, "scenarios.csv"), newline="") as fh:
        scenarios = [int(r["scenario"]) for r in csv.DictReader(fh)]
    systems = []
    for s in scenarios:
        A, B, C = (read(folder, f"s{s}_cov_{k}.csv") for k in "ABC")
        delays = read(folder, f"s{s}_cov_delays.csv")[:, 0]
        rms = read(folder, f"s{s}_cov_rms.csv")[:, 0]
        systems.append((A, B, C, delays, rms))
    with open(os.path.join(folder, "c_timing.csv"), newline="") as fh:
        c_seconds = float(next(csv.DictReader(fh))["covariance_seconds_per_ensemble"])
    return systems, c_seconds


def scenario_rms(A, B, C, delays):
    """r.m.s. of every output row: one Lyapunov solve with the delayed cross terms in Q."""
    # Balance the states first (a diagonal similarity): the road filters' 0.1 rad/s and the
    # weighting filters' 600 rad/s poles and the mixed units (m, m/s, rad) leave A badly
    # scaled, and Bartels-Stewart on it loses up to 1e-6 of the weighted vertical r.m.s.
    A, (scale, _) = matrix_balance(A, permute=False, separate=True)
    B, C = B / scale[:, None], C * scale[None, :]
    G = delays.size
    Q = B[:, 2 * G:] @ B[:, 2 * G:].T                 # operating forces
    for g in range(G):
        Bg = B[:, 2 * g:2 * g + 2]
        Q += Bg @ Bg.T
        for h in range(G):
            d = delays[h] - delays[g]
            if d > 0:
                cross = expm(A * d) @ Bg @ B[:, 2 * h:2 * h + 2].T
                Q += cross + cross.T
    P = solve_continuous_lyapunov(A, -Q)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    return np.sqrt(np.maximum(var, 0.0))


def cases(root):
    return sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))


def main():
    args = [a for a in sys.argv[1:] if a != "--lines"]
    lines = len(args) != len(sys.argv) - 1
    if len(args) not in (1, 2):
        sys.exit(__doc__)
    root, repeats = args[0], int(args[1]) if len(args) == 2 else 5
    failed = False
    for name in cases(root):
        systems, c_seconds = load_case(os.path.join(root, name))
        times = []
        for _ in range(repeats):
            t0 = time.process_time()
            rms = [scenario_rms(A, B, C, d) for A, B, C, d, _ in systems]
            times.append(time.process_time() - t0)
        took = float(np.median(times))
        worst = 0.0
        for ours, (_, _, _, _, ref) in zip(rms, systems):
            # a quantity without motion (a symmetric machine's cross-axis) has no relative error
            scale = np.where(ref > 1e-9 * ref[:3].max(), ref, np.inf)
            worst = max(worst, float(np.max(np.abs(ours - ref) / scale)))
        failed |= worst > TOLERANCE
        if lines:
            print(f"scipy {name} {took * 1e3:.6f} {c_seconds * 1e3:.6f} {worst:.3g}")
            continue
        A = systems[0][0]
        print(f"{name}: {len(systems)} scenarios, {A.shape[0]} states\n"
              f"  SciPy  {took * 1e3:9.3f} ms per ensemble (median of {repeats})\n"
              f"  lhdopt {c_seconds * 1e3:9.3f} ms per ensemble\n"
              f"  ratio SciPy/lhdopt {took / c_seconds:8.2f}  (goal >= 20)\n"
              f"  largest relative difference {worst:.2e}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
