#!/usr/bin/env python3
"""The bits of 2/pi and pi/2 for the Payne-Hanek reduction of c/src/simd/payne_hanek.h.

Prints the C tables: qn_two_over_pi, 2/pi = 0.b1 b2 b3 ... in binary, 32 bits a
word, most significant first, after two words of zeros (the integer bits of
2/pi, which the reduction reads for inputs below 2^62). The words cover the
bits that the largest double needs: its exponent (971 for the last bit of its
53) plus the reduction's 256-bit window and one word for the window's shift.
And qn_pio2_fixed, pi/2 * 2^127 rounded to an integer of 128 bits, which turns the
reduced argument from quarter turns into radians. Both as words of 32 bits, for the
multiplication of uint32_t words in uint64_t; qn_two_over_pi most significant first (it is
read as a bit string), qn_pio2_fixed least significant first (it is a number). mpmath
computes pi to 1600 bits, far beyond the last bit printed.

Run: python tests/reference/two_over_pi.py  (prints the C table; needs mpmath)
"""

from __future__ import annotations

from mpmath import mp, mpf

mp.prec = 1600

WORDS = 40  # bits 1 .. 1280 of 2/pi
PAD = 2  # zero words before bit 1


def two_over_pi_words(words: int) -> list[int]:
    """The first 32 * words bits of 2/pi after the binary point, 32 a word."""
    bits = int(mp.floor(2 / mp.pi * mpf(2) ** (32 * words)))
    return [(bits >> (32 * (words - 1 - i))) & 0xFFFFFFFF for i in range(words)]


def pio2_words() -> list[int]:
    """pi/2 * 2^127 rounded to the nearest integer, 32 bits a word, least significant first."""
    c = int(mp.nint(mp.pi / 2 * mpf(2) ** 127))
    return [(c >> (32 * i)) & 0xFFFFFFFF for i in range(4)]


def c_words(words: list[int]) -> str:
    rows = [", ".join(f"0x{w:08X}" for w in words[i : i + 6]) for i in range(0, len(words), 6)]
    return ",\n".join(f"    {row}" for row in rows)


def main() -> None:
    words = [0] * PAD + two_over_pi_words(WORDS)
    print(f"/* 2/pi in {WORDS} words of 32 bits after {PAD} of zeros")
    print(" * (tests/reference/two_over_pi.py) */")
    print(f"static const uint32_t qn_two_over_pi[{len(words)}] = {{")
    print(c_words(words))
    print("};")
    print("/* pi/2 * 2^127, rounded, least significant word first */")
    print("static const uint32_t qn_pio2_fixed[4] = {")
    print(c_words(pio2_words()))
    print("};")


if __name__ == "__main__":
    main()
