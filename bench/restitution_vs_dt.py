#!/usr/bin/env python3
"""Restitution and steps per contact of the linear spring-dashpot law under the solver's
leapfrog scheme (dashpot on the half-step velocity, force clipped at zero), as a function of
the time step, over all phases of first touch. The engine reproduces this map to 1e-6
(tests/verification/test_normal_impact.cpp). Defaults: the paper's particle (d = 70 um,
1000 kg/m^3, k_n = 4 N/m, e = 0.9).

    bench/restitution_vs_dt.py [--kn 4] [--e 0.9] [--d 70e-6] [--rho 1000]
"""
import argparse
import math


def restitution(meff, k, e, dt, phase, v=0.2):
    zeta = -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2) if e < 1 else 0.0
    eta = 2 * zeta * math.sqrt(meff * k)
    s, u, touched, steps = (phase + 0.5) * v * dt, -v, False, 0
    while True:
        delta = -s
        f = 0.0
        if delta > 0:
            touched, steps = True, steps + 1
            f = max(0.0, k * delta - eta * u)
        elif touched:
            return abs(u) / v, steps
        u += dt * f / meff
        s += dt * u


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kn", type=float, default=4.0)
    ap.add_argument("--e", type=float, default=0.9)
    ap.add_argument("--d", type=float, default=70e-6)
    ap.add_argument("--rho", type=float, default=1000.0)
    a = ap.parse_args()
    m = math.pi / 6 * a.d ** 3 * a.rho
    zeta = -math.log(a.e) / math.sqrt(math.pi ** 2 + math.log(a.e) ** 2) if a.e < 1 else 0.0
    tsuji = 0.4 * math.pi * math.sqrt(m / a.kn)
    print(f"particle mass {m:.5g} kg, Tsuji dt (Eq. 6) {tsuji:.4g} s")
    print("contact  dt [s]      t_c/dt  steps  e_min   e_mean  e_max")
    for name, meff in (("pair", m / 2), ("wall", m)):
        tc = math.pi / (math.sqrt(a.kn / meff) * math.sqrt(1 - zeta ** 2))
        dts = [tsuji, 3.7e-6] + [tc / n for n in (2, 3, 5, 10, 20, 50)]
        for dt in sorted(set(dts), reverse=True):
            res = [restitution(meff, a.kn, a.e, dt, p / 100) for p in range(100)]
            es = [r[0] for r in res]
            steps = sorted({r[1] for r in res})
            print(f"{name:7s}  {dt:.4g}  {tc / dt:6.2f}  {steps[0]}-{steps[-1]:<3d}  "
                  f"{min(es):.4f}  {sum(es) / len(es):.4f}  {max(es):.4f}")


if __name__ == "__main__":
    main()
