#!/usr/bin/env python3
"""Minimax polynomials of the atan, sin and cos in c/src/simd/elementary.h.

Each function is written as its leading terms plus a polynomial P in z = r^2
(atan(r) = r + r^3 P, sin(r) = r + r^3 P, cos(r) = 1 - z/2 + z^2 P), and P is
fitted by the Remez exchange algorithm (Remez 1934; see Cheney, "Introduction
to Approximation Theory", 1966, ch. 3) to minimize the largest error relative
to the function, over the reduced argument range of elementary.h. The
coefficients are then rounded to the working precision and the error of the
rounded polynomial is measured again at 2000 points; both are printed.

Run: python tests/reference/minimax.py  (prints the C tables; needs mpmath)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from mpmath import mp, mpf

mp.dps = 60


@dataclass(frozen=True)
class Fit:
    name: str
    f: Callable[[mpf], mpf]  # the target of P, as a function of z
    weight: Callable[[mpf], mpf]  # error of the whole function per unit error of P
    z_max: mpf


def atan_fit(r_max: mpf) -> Fit:
    def f(z: mpf) -> mpf:
        r = mp.sqrt(z)
        return (mp.atan(r) - r) / (z * r)

    return Fit("atan", f, lambda z: z * mp.sqrt(z) / mp.atan(mp.sqrt(z)), r_max**2)


def sin_fit(r_max: mpf) -> Fit:
    def f(z: mpf) -> mpf:
        r = mp.sqrt(z)
        return (mp.sin(r) - r) / (z * r)

    return Fit("sin", f, lambda z: z * mp.sqrt(z) / mp.sin(mp.sqrt(z)), r_max**2)


def cos_fit(r_max: mpf) -> Fit:
    def f(z: mpf) -> mpf:
        return (mp.cos(mp.sqrt(z)) - 1 + z / 2) / (z * z)

    return Fit("cos", f, lambda z: z * z / mp.cos(mp.sqrt(z)), r_max**2)


def horner(c: list[mpf], z: mpf) -> mpf:
    acc = mpf(0)
    for v in reversed(c):
        acc = acc * z + v
    return acc


def weighted_error(fit: Fit, c: list[mpf], z: mpf) -> mpf:
    return fit.weight(z) * (horner(c, z) - fit.f(z))


def remez(fit: Fit, degree: int, iterations: int = 30) -> tuple[list[mpf], mpf]:
    """Coefficients c[0..degree] of P and the levelled weighted error."""
    lo, hi = fit.z_max * mpf("1e-9"), fit.z_max
    n = degree + 2
    ref = [(lo + hi) / 2 - (hi - lo) / 2 * mp.cos(mp.pi * i / (n - 1)) for i in range(n)]
    grid = [lo + (hi - lo) * (mpf(i) / 4000) ** 2 for i in range(4001)]
    c: list[mpf] = []
    level = mpf(0)
    for _ in range(iterations):
        a = mp.matrix(n, n)
        b = mp.matrix(n, 1)
        for i, z in enumerate(ref):
            for j in range(degree + 1):
                a[i, j] = z**j
            a[i, degree + 1] = (-1) ** i / fit.weight(z)
            b[i] = fit.f(z)
        sol = mp.lu_solve(a, b)
        c = [sol[j] for j in range(degree + 1)]
        level = abs(sol[degree + 1])
        errs = [weighted_error(fit, c, z) for z in grid]
        # one extremum per run of equal sign, then the n largest consecutive ones
        ext: list[tuple[mpf, mpf]] = []
        for z, e in zip(grid, errs, strict=True):
            if ext and mp.sign(e) == mp.sign(ext[-1][1]):
                if abs(e) > abs(ext[-1][1]):
                    ext[-1] = (z, e)
            else:
                ext.append((z, e))
        while len(ext) > n:  # drop the smaller end
            ext.pop(0 if abs(ext[0][1]) < abs(ext[-1][1]) else -1)
        if len(ext) < n:
            break
        new_ref = [z for z, _ in ext]
        worst = max(abs(e) for e in errs)
        ref = new_ref
        if worst <= level * (1 + mpf("1e-6")):
            break
    return c, level


def rounded_error(fit: Fit, c: list[float]) -> float:
    zs = [fit.z_max * mpf(i) / 2000 for i in range(1, 2001)]
    return float(max(abs(weighted_error(fit, [mpf(v) for v in c], z)) for z in zs))


def table(fit: Fit, degree: int, dtype: type) -> None:
    c, level = remez(fit, degree)
    rounded = [float(dtype(float(v))) for v in c]
    eps = float(np.finfo(dtype).eps)  # relative error / eps: ulp at the top of a binade
    print(
        f"/* {fit.name}, degree {degree} in z, {np.dtype(dtype)}: minimax relative error "
        f"{float(level):.3g} ({float(level) / eps:.3f} ulp), "
        f"rounded coefficients {rounded_error(fit, rounded) / eps:.3f} ulp */"
    )
    digits = 17 if dtype is np.float64 else 9
    print(", ".join(f"{v:.{digits}g}" for v in rounded))


def main() -> None:
    # the reduced ranges of elementary.h (with a margin for rounding at the edges)
    atan_r = mpf(7) / 16 * (1 + mpf("1e-6"))
    trig_r = mp.pi / 4 * (1 + mpf("1e-6"))
    for dtype, degrees in ((np.float64, (10, 5, 5)), (np.float32, (4, 2, 2))):
        table(atan_fit(atan_r), degrees[0], dtype)
        table(sin_fit(trig_r), degrees[1], dtype)
        table(cos_fit(trig_r), degrees[2], dtype)


if __name__ == "__main__":
    main()
