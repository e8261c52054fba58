#!/usr/bin/env python3
"""Write the illustrative seat transmissibility curves of this folder (README.md says how and
why): |T(f)| of the seat pad over the platform of a two-degree-of-freedom seat, suspension and
cushion, at 1/12-octave points from 0.5 Hz, four significant digits.

Usage: python3 make_curves.py [DIR]   (default: the folder of this script)
"""
import math
import os
import sys

# name: frame mass m1 (kg) on the suspension k1 (N/m), c1 (N s/m); test mass m2 (kg) on the
# cushion k2 (N/m), c2 (N s/m); the last point (1/12 octaves above 0.5 Hz)
SEATS = {
    "air-seat.csv": dict(m1=12, k1=5250, c1=530, m2=98, k2=42000, c2=400, last=52),
    "mechanical-seat.csv": dict(m1=15, k1=14500, c1=1020, m2=98, k2=33000, c2=260, last=60),
}


def transmissibility(f, m1, k1, c1, m2, k2, c2):
    """|x2 / u| with z = k + c s: T = z1 z2 / ((m1 s^2 + z1 + z2)(m2 s^2 + z2) - z2^2)."""
    s = 2j * math.pi * f
    z1, z2 = k1 + c1 * s, k2 + c2 * s
    return abs(z1 * z2 / ((m1 * s * s + z1 + z2) * (m2 * s * s + z2) - z2 * z2))


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name, p in SEATS.items():
        with open(os.path.join(folder, name), "w", newline="") as out:
            out.write("freq_hz,transmissibility\n")
            for i in range(p["last"] + 1):
                f = 0.5 * 2 ** (i / 12)
                t = transmissibility(f, p["m1"], p["k1"], p["c1"], p["m2"], p["k2"], p["c2"])
                out.write("%.4g,%.4g\n" % (f, t))


if __name__ == "__main__":
    main()
