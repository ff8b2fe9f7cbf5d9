"""Code units of the run files -> report units (docs/physics.md section 1).

Code: m = 1, k_s = 1, R_S = 0.5 (lengths in 2 R_S), times in t0 = eta/k_s.
Report: lengths in d_m = R_S + R_L = 1.2 code lengths, stresses in
k_s / d_m^(d-2), energies in k_s d_m^2, times in t0, strain and rates as is.
"""
import math

D_M = 1.2  # mean diameter in code lengths
R_SMALL = 0.5
SIZE_RATIO = 1.4


def length(x):
    return x / D_M


def wavenumber(k):
    return k * D_M


def energy(e):
    return e / (D_M * D_M)


def stress(s, d):
    return s * D_M ** (d - 2)


def velocity(v):
    return v / D_M


LENGTH = "d_m"
WAVENUMBER = "1/d_m"
ENERGY = "k_s d_m^2"
VELOCITY = "d_m/t0"


def stress_unit(d):
    return "k_s" if d == 2 else "k_s/d_m"


def volume_fraction(n, box_length, d, size_ratio=SIZE_RATIO):
    """phi of the 50:50 mixture of n particles in a box of side box_length (code units)."""
    def v(r):
        return 4.0 / 3.0 * math.pi * r ** 3 if d == 3 else math.pi * r ** 2
    return 0.5 * n * (v(R_SMALL) + v(R_SMALL * size_ratio)) / box_length ** d
