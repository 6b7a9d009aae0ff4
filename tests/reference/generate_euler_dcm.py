"""Reference data for dcm_to_euler and euler_to_dcm, all 24 sequences (mpmath, 50 digits).

Writes ``data/euler_dcm.txt`` (DCM -> angles) and ``data/euler_dcm_matrix.txt``
(angles -> DCM). Deterministic (its own seeded ``random.Random``); the formulas and
case builders are those of ``generate.py``, imported from it. Run from the repository:
``python tests/reference/generate_euler_dcm.py``.

The reference angles of a DCM are those of the rotation nearest to it (the polar
factor) by the classical formulas on the entries of the active matrix R = C^T, which
are not the core's method; at an exact lock (the two other entries of the row of C that
holds the middle angle's sine, Tait-Bryan, or cosine, proper Euler, exactly 0) they come
from the given entries by the lock rule: the third angle of the sequence is 0.
"""

from __future__ import annotations

import random
import sys
from collections.abc import Sequence
from pathlib import Path

from mpmath import mp, mpf

sys.path.insert(0, str(Path(__file__).resolve().parent))
from generate import (
    CHECK_TOL,
    DCM_COLS,
    F32,
    F64,
    SEED,
    SEQS,
    Mat,
    Prec,
    Row,
    check,
    euler_matrix,
    flat,
    inside_lock,
    is_proper,
    max_diff,
    perm_sign,
    polar_rotation,
    seq_columns,
    seq_intrinsic,
    transpose,
    uniform,
    write_table,
)

SEQ_COLS = ["a0", "a1", "a2", "extrinsic"]
ANGLE_COLS = ["first", "second", "third"]
SEQ_NOTE = (
    "sequence as axis indices a0 a1 a2 (x = 0, y = 1, z = 2) and extrinsic (1) or"
    " intrinsic (0), as in the label (scipy's spelling)"
)


def dcm_of_angles(seq: str, angles: Sequence[mpf]) -> Mat:
    """quatnav's DCM (reference to body) of the angles: the transposed active matrix."""
    return transpose(euler_matrix(seq, angles))


def lock_entries(seq: str) -> tuple[tuple[int, int], tuple[int, int]]:
    """The two entries of C that are 0 at the lock: in the row k of the intrinsic i-j-k
    (Tait-Bryan) or i (proper) that holds the middle angle's sine or cosine, the columns
    other than the one that holds it."""
    i, _, k = seq_intrinsic(seq)
    row = i if is_proper(seq) else k
    return tuple((row, col) for col in range(3) if col != i)  # type: ignore[return-value]


def euler_of_rotation(seq: str, c: Mat, lock: bool) -> list[mpf]:
    """Angles of seq of the DCM c (scale-free: atan2 and hypot), by the classical entry
    formulas on R = c^T for the composing axes i, j, k, m = 3 - i - j, e = perm_sign(i, j):
    Tait-Bryan R[i][k] = e sin b, R[j][k] = -e sin a cos b, R[k][k] = cos a cos b,
    R[i][j] = -e cos b sin g, R[i][i] = cos b cos g; proper Euler R[i][i] = cos b,
    R[j][i] = sin a sin b, R[m][i] = -e cos a sin b, R[i][j] = sin b sin g,
    R[i][m] = e sin b cos g. At the lock the heading from the entries of row or column
    j, in the first angle of an intrinsic sequence and the last of an extrinsic one."""
    r = transpose(c)
    i, j, k = seq_intrinsic(seq)
    m, e = 3 - i - j, perm_sign(i, j)
    if is_proper(seq):
        mid = mp.atan2(mp.hypot(r[j][i], r[m][i]), r[i][i])
        if not lock:
            t1, t3 = mp.atan2(r[j][i], -e * r[m][i]), mp.atan2(r[i][j], e * r[i][m])
        elif seq.isupper():  # R = R_i(a) R_j(b): column j is R_i(a) e_j
            t1, t3 = mp.atan2(e * r[m][j], r[j][j]), mpf(0)
        else:  # R = R_j(b) R_i(c): row j is that of R_i(c)
            t1, t3 = mpf(0), mp.atan2(-e * r[j][m], r[j][j])
    else:
        mid = mp.atan2(e * r[i][k], mp.hypot(r[i][i], r[i][j]))
        if not lock:
            t1, t3 = mp.atan2(-e * r[j][k], r[k][k]), mp.atan2(-e * r[i][j], r[i][i])
        elif seq.isupper():
            t1, t3 = mp.atan2(e * r[k][j], r[j][j]), mpf(0)
        else:
            t1, t3 = mpf(0), mp.atan2(e * r[j][i], r[j][j])
    return [t1, mid, t3] if seq.isupper() else [t3, mid, t1]


def dcm_cases(p: Prec, rng: random.Random, seq: str, n_random: int) -> list[Row]:
    """Random rotations, both sides of the lock at several distances, and the exact lock
    (entries that are 1e-51 in mpmath rounded to exact zeros by Prec.vec)."""
    rows: list[Row] = []
    locks = (mpf(0), mp.pi) if is_proper(seq) else (mp.pi / 2, -mp.pi / 2)
    mid_range = (mpf(0), mp.pi) if is_proper(seq) else (-mp.pi / 2, mp.pi / 2)
    zero_at_lock = lock_entries(seq)

    def add(label: str, angles: Sequence[mpf]) -> None:
        c = p.vec(flat(dcm_of_angles(seq, angles)))
        lock = all(c[3 * a + b] == 0 for a, b in zero_at_lock)
        check(lock == label.startswith("lock_"), f"{seq} {label}: lock entries")
        cm = [[mpf(c[3 * a + b]) for b in range(3)] for a in range(3)]
        ref = euler_of_rotation(seq, cm if lock else polar_rotation(c), lock)
        # the angles rebuild the nearest rotation; at the lock, from the given entries, to
        # the rounding of the input
        tol = 4 * mpf(2) ** -(24 if p.is32 else 53) if lock else CHECK_TOL
        back = dcm_of_angles(seq, ref)
        check(max_diff(flat(back), flat(polar_rotation(c))) < tol, f"{seq} {label}: rebuild C")
        lo, hi = mid_range
        check(lo <= ref[1] <= hi and all(-mp.pi < ref[n] <= mp.pi for n in (0, 2)), label)
        check(not lock or ref[2] == 0, f"{seq} {label}: lock rule")
        rows.append((f"{p.prefix}{seq}_{label}", (*seq_columns(seq), *c), ref))

    def rand_outer() -> mpf:
        return uniform(rng, -mp.pi, mp.pi)

    for k in range(n_random):
        add(f"random_{k}", [rand_outer(), uniform(rng, *mid_range), rand_outer()])
    for side, lock in zip(("lo", "hi"), locks, strict=True):
        for eps in ("1e-3", "1e-8", "1e-12") if not p.is32 else ("1e-3",):
            add(f"nearlock_{side}_{eps}", [rand_outer(), inside_lock(lock, mpf(eps)), rand_outer()])
        add(f"lock_{side}", [rand_outer(), lock, rand_outer()])
    return rows


def matrix_cases(p: Prec, rng: random.Random, seq: str) -> list[Row]:
    rows: list[Row] = []
    locks = (mpf(0), mp.pi) if is_proper(seq) else (mp.pi / 2, -mp.pi / 2)
    cases = [
        ("random", [uniform(rng, -mp.pi, mp.pi) for _ in range(3)]),
        ("lock", [uniform(rng, -mp.pi, mp.pi), locks[1], uniform(rng, -mp.pi, mp.pi)]),
        ("wrap", [mpf(7), mpf("-4.5"), mpf(20)]),  # outside the output ranges: valid inputs
    ]
    for label, v in cases if not p.is32 else cases[:2]:
        a = p.vec(v)
        rows.append(
            (f"{p.prefix}{seq}_{label}", (*seq_columns(seq), *a), flat(dcm_of_angles(seq, a)))
        )
    return rows


def main() -> None:
    rng = random.Random(SEED + 17)
    angle_rows: list[Row] = []
    matrix_rows: list[Row] = []
    for seq in SEQS:
        angle_rows += dcm_cases(F64, rng, seq, 3) + dcm_cases(F32, rng, seq, 2)
        matrix_rows += matrix_cases(F64, rng, seq) + matrix_cases(F32, rng, seq)
    n_a = write_table(
        "euler_dcm",
        [*SEQ_COLS, *DCM_COLS],
        ANGLE_COLS,
        angle_rows,
        [
            SEQ_NOTE,
            "angles of the rotation nearest to C (row-major, v_body = C v_ned); *_lock_*: the",
            "exact lock, angles from the given entries with third = 0; nearlock_*: the first and",
            "third angles ill-conditioned (check the backward error)",
        ],
        script="generate_euler_dcm.py",
    )
    n_m = write_table(
        "euler_dcm_matrix",
        [*SEQ_COLS, *ANGLE_COLS],
        DCM_COLS,
        matrix_rows,
        [SEQ_NOTE, "C = transposed product of the active axis rotations, row-major"],
        script="generate_euler_dcm.py",
    )
    print(f"euler_dcm {n_a} rows, euler_dcm_matrix {n_m} rows")


if __name__ == "__main__":
    main()
