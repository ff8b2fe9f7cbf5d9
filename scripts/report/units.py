"""Code units of the run files -> report units (docs/physics.md section 1).

Code: m = 1, k_s = 1, R_S = 0.5 (lengths in 2 R_S), times in t0 = eta/k_s.
Report: lengths in d_m = R_S + R_L code lengths (1.2 at the default size ratio
1.4; the report sets it from its input files with set_mean_diameter), stresses
in k_s / d_m^(d-2), energies in k_s d_m^2, times in t0, strain and rates as is.
"""
import math

D_M = 1.2  # mean diameter in code lengths, until set_mean_diameter
R_SMALL = 0.5


def set_mean_diameter(d_m):
    global D_M
    D_M = float(d_m)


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


def volume_fraction(n, box_length, d, d_m):
    """phi of the 50:50 mixture of n particles, radii R_S and d_m - R_S, in a box of side box_length (code units)."""
    def v(r):
        return 4.0 / 3.0 * math.pi * r ** 3 if d == 3 else math.pi * r ** 2
    return 0.5 * n * (v(R_SMALL) + v(d_m - R_SMALL)) / box_length ** d
