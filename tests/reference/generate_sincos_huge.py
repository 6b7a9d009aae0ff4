#!/usr/bin/env python3
"""Reference sin and cos of huge arguments: data/sincos_huge.txt.

The inputs beyond the Cody-Waite reduction of c/src/simd/elementary.h (|x| above
2^20, float32 2^16), which Payne & Hanek's reduction (c/src/simd/payne_hanek.h)
takes: the hardest cases for any reduction, the doubles and floats nearest a
multiple of pi/2 (for double, 6381956970095103 * 2^797, Muller, "Elementary
Functions", ch. 11; for float32, found here by searching every float above 2^16),
the largest finite numbers, the first numbers past the Cody-Waite range, and one
random number in every third binary exponent (double) and every exponent
(float32) up to the largest. sin and cos from mpmath at a working precision above
the exponent of the largest double, so that mpmath's own reduction is exact.

Run: python tests/reference/generate_sincos_huge.py  (needs mpmath and numpy; under a minute)
"""

from __future__ import annotations

import random
import time

import numpy as np
from generate import DATA, F32, F64, Prec, head_tail, write_table
from mpmath import mp, mpf

SEED = 20261220
NAME = "sincos_huge"
DBL_MAX = float.fromhex("0x1.fffffffffffffp+1023")
FLT_MAX = float.fromhex("0x1.fffffep+127")
MULLER_WORST = 6381956970095103 * 2.0**797


def quarter_turns_off(x: float) -> mpf:
    """|x / (pi/2) - k| for the nearest integer k: how near x is to a multiple of pi/2."""
    with mp.workprec(1400):
        t = mpf(x) / (mp.pi / 2)
        return abs(t - mp.nint(t))


def hardest_floats(count: int) -> list[float]:
    """The count float32 numbers above 2^16 nearest a multiple of pi/2, by an exhaustive
    search: for each exponent E, x = m 2^E with m in [2^23, 2^24), and x 2/pi modulo 1 is
    m a_E modulo 1, a_E = 2^E 2/pi modulo 1 as a 64-bit fixed-point fraction (its error,
    m 2^-64 < 2^-40, is far below the distances sought, about 2^-29); the best few of
    each exponent are then measured exactly."""
    m = np.arange(2**23, 2**24, dtype=np.uint64)
    cands = []
    for e in range(-7, 128 - 23):
        with mp.workprec(400):
            a = mpf(2) ** e * 2 / mp.pi
            frac = int(mp.floor((a - mp.floor(a)) * mpf(2) ** 64))
        prod = m * np.uint64(frac)  # modulo 2^64: the fraction of m a_E
        dist = np.minimum(prod, np.uint64(0) - prod)
        for i in np.argpartition(dist, 4)[:4]:
            x = float(int(m[i]) * mpf(2) ** e)
            if x > 65536.0:
                cands.append(x)
    cands.sort(key=quarter_turns_off)
    return cands[:count]


def random_in_exponent(rng: random.Random, p: Prec, e: int) -> float:
    x = p.rnd(mpf(1 + rng.random()) * mpf(2) ** e)
    return -x if rng.random() < 0.5 else x


def cases(rng: random.Random) -> list[tuple[str, tuple[float]]]:
    out: list[tuple[str, tuple[float]]] = []

    def add(label: str, x: float) -> None:
        out.append((label, (x,)))

    for j, x in enumerate(
        (MULLER_WORST, np.nextafter(MULLER_WORST, 0), np.nextafter(MULLER_WORST, np.inf))
    ):
        add(f"worst_{j}", float(x))
        add(f"worst_{j}_neg", -float(x))
    add("max", DBL_MAX)
    add("max_neg", -DBL_MAX)
    add("past_cody_waite", float(np.nextafter(2.0**20, np.inf)))
    add("past_cody_waite_neg", -float(np.nextafter(2.0**20, np.inf)))
    for e in range(20, 1024, 3):
        add(f"exp_{e}", random_in_exponent(rng, F64, e))
    for j, x in enumerate(hardest_floats(16)):
        add(f"f32_worst_{j}", x if j % 2 == 0 else -x)
    add("f32_max", FLT_MAX)
    add("f32_max_neg", -FLT_MAX)
    add("f32_past_cody_waite", float(np.nextafter(np.float32(65536), np.float32(np.inf))))
    for e in range(16, 128):
        add(f"f32_exp_{e}", random_in_exponent(rng, F32, e))
    return out


def main() -> None:
    start = time.perf_counter()
    rng = random.Random(SEED)
    rows = []
    inputs = cases(rng)
    f32_worst = dict(inputs)["f32_worst_0"][0]
    for label, (x,) in inputs:
        with mp.workprec(1400):  # above the exponent of DBL_MAX, plus 300 bits
            rows.append((label, (x,), head_tail(mp.sin(mpf(x))) + head_tail(mp.cos(mpf(x)))))
    n = write_table(
        NAME,
        ["x"],
        ["sin_head", "sin_tail", "cos_head", "cos_tail"],
        rows,
        [
            "sin(x), cos(x) of huge x, each as the nearest float64 and the float64 nearest the"
            " rest",
            "worst_*: the double nearest a multiple of pi/2 and its neighbours; f32_worst_*: the"
            " floats nearest one; the distance in quarter turns of the first:"
            f" {mp.nstr(quarter_turns_off(MULLER_WORST), 5)},"
            f" {mp.nstr(quarter_turns_off(f32_worst), 5)}",
        ],
        exact_out=True,
    )
    # write_table names generate.py as the writer; this table is this script's
    path = DATA / f"{NAME}.txt"
    path.write_text(
        path.read_text().replace(
            "tests/reference/generate.py", "tests/reference/generate_sincos_huge.py"
        )
    )
    print(f"{NAME}: {n} rows in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
