"""How much openBF's scheme damps a wave on its own grid (issue 28 §3; model card §7n).

The circle of Willis rings at its resonances (about 11 and 27 Hz, both in openBF's stored
run and in ours), and openBF's rings 2-4 times less. This script measures the numerical
damping of a scheme of openBF's kind, written here from the description of its solver
(`src/solver.jl` of github.com/INSIGNEO/openBF: cell averages, slopes limited by superbee,
Lax-Friedrichs fluxes whose dissipation speed is Δx/Δt, two stages of Heun's method;
`calculateΔt`: Δt = Ccfl Δx / max(u + c)), none of its code copied.

The test is the ring-down of `tests/network_engine.rs`, where our scheme keeps 0.980 of a
pulse (friction alone 0.985), in a form that suits a finite-volume scheme: the same soft
50 cm tube at 80 mmHg (E = 0.4 MPa, R0 = 5 mm, h0 = 0.5 mm), a fortieth of blood's
viscosity, both ends closed, and at rest a 2 mmHg sin² bump 37 ms × c long at its middle.
Printed: the bump's height at the middle in the last 90 ms of 1 s over its first, for
elements of 1 and 0.5 mm and Ccfl = 0.9 (openBF's) and 0.5 (what a vessel whose waves are
half as fast as the network's fastest sees).

    .venv/bin/python examples/openbf_scheme_damping.py
"""

import numpy as np

RHO, MU = 1060.0, 1e-4
L, R0, H0, E = 0.5, 0.005, 0.0005, 4.0e5
A0 = np.pi * R0**2
BETA = 4.0 / 3.0 * E * H0 / R0  # P − P_ext = β (√(A/A0) − 1)
GAMMA = BETA / (3.0 * RHO * np.sqrt(A0))  # the flux's γ A^{3/2} term: ∂/∂x = (A/ρ) ∂P/∂x
MMHG = 133.322


def area(p):
    return A0 * (1.0 + p / BETA) ** 2


def limited_slopes(u, dx):
    """Superbee-limited slopes × Δx/2 of cell values u (zero at the two ghost cells)."""
    a = (u[1:-1] - u[:-2]) / dx
    b = (u[2:] - u[1:-1]) / dx
    up = np.maximum(np.minimum(a, 2 * b), np.minimum(2 * a, b))
    down = np.minimum(np.maximum(a, 2 * b), np.maximum(2 * a, b))
    s = np.where(a > 0, np.where(b > 0, up, 0.0), np.where(b < 0, down, 0.0))
    return np.concatenate(([0.0], s * dx / 2, [0.0]))


def update(a, q, dx, dt):
    """One forward-Euler stage of the finite-volume update with closed ends (mirror ghosts)."""
    ga = np.concatenate(([a[0]], a, [a[-1]]))
    gq = np.concatenate(([-q[0]], q, [-q[-1]]))
    sa, sq = limited_slopes(ga, dx), limited_slopes(gq, dx)
    al, ar, ql, qr = ga + sa, ga - sa, gq + sq, gq - sq  # each cell's right / left face states
    fl = ql**2 / al + GAMMA * al**1.5
    fr = qr**2 / ar + GAMMA * ar**1.5
    speed = dx / dt  # Lax-Friedrichs: the dissipation speed is the grid's, not the wave's
    flux_a = 0.5 * (qr[1:] + ql[:-1] - speed * (ar[1:] - al[:-1]))
    flux_q = 0.5 * (fr[1:] + fl[:-1] - speed * (qr[1:] - ql[:-1]))
    return a - dt / dx * np.diff(flux_a), q - dt / dx * np.diff(flux_q)


def ring_down(dx, ccfl, t_end=1.0):
    m = int(round(L / dx))
    dx = L / m
    x = (np.arange(m) + 0.5) * dx
    p0 = 80.0 * MMHG
    c = np.sqrt(1.5 * GAMMA * np.sqrt(area(p0)))
    width = 0.037 * c
    bump = np.where(np.abs(x - L / 2) < width / 2, np.cos(np.pi * (x - L / 2) / width) ** 2, 0.0)
    a, q = area(p0 + 2.0 * MMHG * bump), np.zeros(m)
    dt = ccfl * dx / c
    steps = int(round(t_end / dt))
    mid = m // 2
    height = []
    for k in range(steps):
        a1, q1 = update(a, q, dx, dt)
        a2, q2 = update(a1, q1, dx, dt)
        a, q = 0.5 * (a + a2), 0.5 * (q + q2)
        q -= 8 * np.pi * MU / RHO * q / a * dt  # Poiseuille friction, as a source after the flux
        if (k + 1) * dt > t_end - 0.09:
            height.append(abs(BETA * (np.sqrt(a[mid] / A0) - 1.0) - p0))
    return max(height) / (2.0 * MMHG)


if __name__ == "__main__":
    print(f"friction alone keeps {np.exp(-4 * MU / (RHO * R0**2)):.3f} over 1 s")
    for dx in (1e-3, 5e-4):
        for ccfl in (0.9, 0.5):
            kept = ring_down(dx, ccfl)
            print(f"  {dx * 1e3:.1f} mm elements, Ccfl {ccfl}: the bump keeps {kept:.3f} of its height")
