"""SciPy reference for the plant benchmark: the same full model (paper Eqs 4-6) and case,
integrated with solve_ivp(method="DOP853") at rtol 1e-10, as a researcher would.

Case (as in plant.rs): Earth, lambda1 = 0.5, perigee 6,778 km, e = 0.02, alpha = 0,
inertial spin 0.051 rad/s, l = 20 km and 180 km, 1 and 10 orbits. Prints wall time per
orbit, right-hand-side evaluations, and the relative drift of the energy (Eq 8) and of the
angular momentum (Eq 7) at the end, to compare with BENCHMARKS.md's Rust figures.

Run: pip install scipy numpy && python3 sim-host/benches/scipy_reference.py
"""

import math
import time

from scipy.integrate import solve_ivp

MU = 3.986004418e14
LAMBDA1 = 0.5
LAMBDA2 = 1.0 - LAMBDA1
PERIGEE = 6.778e6
ECC = 0.02
SPIN = 0.051
RTOL = 1e-10


def rhs(_t, y, length):
    rho, rho_dot, _phi, phi_dot, alpha, alpha_dot = y
    s, c = math.sin(alpha), math.cos(alpha)
    r1sq = rho * rho - 2.0 * rho * LAMBDA2 * length * c + (LAMBDA2 * length) ** 2
    r2sq = rho * rho + 2.0 * rho * LAMBDA1 * length * c + (LAMBDA1 * length) ** 2
    i1 = r1sq ** -1.5
    i2 = r2sq ** -1.5
    g_r = -MU * LAMBDA1 * (rho - LAMBDA2 * length * c) * i1 - MU * LAMBDA2 * (rho + LAMBDA1 * length * c) * i2
    g_t = MU * LAMBDA1 * LAMBDA2 * length * s * (i1 - i2)
    g_s = -MU * rho * s * i1 + MU * rho * s * i2
    theta_dot = phi_dot + alpha_dot
    rho_ddot = rho * phi_dot * phi_dot + g_r
    phi_ddot = (g_t - 2.0 * rho_dot * phi_dot) / rho
    alpha_ddot = g_s / length - phi_ddot
    return [rho_dot, rho_ddot, phi_dot, phi_ddot, alpha_dot, alpha_ddot]


def invariants(y, length):
    rho, rho_dot, _phi, phi_dot, alpha, alpha_dot = y
    red = LAMBDA1 * LAMBDA2
    theta_dot = phi_dot + alpha_dot
    c = math.cos(alpha)
    r1 = math.sqrt(rho * rho - 2.0 * rho * LAMBDA2 * length * c + (LAMBDA2 * length) ** 2)
    r2 = math.sqrt(rho * rho + 2.0 * rho * LAMBDA1 * length * c + (LAMBDA1 * length) ** 2)
    m = rho * rho * phi_dot + red * length * length * theta_dot
    e = 0.5 * (rho_dot ** 2 + (rho * phi_dot) ** 2 + red * (length * theta_dot) ** 2) - MU * LAMBDA1 / r1 - MU * LAMBDA2 / r2
    return m, e


def main():
    h = math.sqrt(MU * PERIGEE * (1.0 + ECC))
    phi_dot = h / PERIGEE ** 2
    y0 = [PERIGEE, 0.0, 0.0, phi_dot, 0.0, SPIN - phi_dot]
    a = PERIGEE / (1.0 - ECC)
    period = 2.0 * math.pi * math.sqrt(a ** 3 / MU)
    v = math.sqrt(MU / PERIGEE)
    # Same absolute floors as the Rust plant (rtol times the component scales).
    atol = [RTOL * s for s in (PERIGEE, v, 1.0, phi_dot, 1.0, SPIN)]
    for length in (20e3, 180e3):
        m0, e0 = invariants(y0, length)
        for orbits in (1, 10):
            t0 = time.perf_counter()
            sol = solve_ivp(rhs, (0.0, orbits * period), y0, method="DOP853", rtol=RTOL,
                            atol=atol, args=(length,))
            wall = time.perf_counter() - t0
            m1, e1 = invariants(sol.y[:, -1], length)
            print(f"l = {length / 1e3:.0f} km, {orbits:3d} orbits: {1e3 * wall / orbits:8.2f} ms/orbit, "
                  f"{sol.nfev} evaluations, |dE/E| = {abs((e1 - e0) / e0):.1e}, "
                  f"|dM/M| = {abs((m1 - m0) / m0):.1e}, status {sol.status}")


if __name__ == "__main__":
    main()
