#!/usr/bin/env python3
"""Minimax coefficients of the branch-free atan2 in codegen/src/expr/atan2.rs.

On the reduced argument t in [0, 1] the generated code evaluates

    atan(t) ~ t + t * s * P(s),    s = t^2,

with P of degree n - 1 in Horner form. This script finds P by the Remez exchange on the
error *relative to atan(t)*, i.e. it minimises

    max over s in [0, 1] of |t s (P(s) - f(s))| / atan(t),   f(s) = (atan(t)/t - 1) / s,

in 80-digit arithmetic (mpmath), rounds the coefficients to the target precision and
prints them for the Rust source, together with the error of the rounded polynomial
evaluated exactly (the rounding of the generated code's own operations comes on top; the
test `conformance/tests/atan2.rs` measures the whole function against the platform's atan2).

    python3 -m venv /tmp/mp && /tmp/mp/bin/pip install mpmath
    /tmp/mp/bin/python scripts/atan_minimax.py 20 f64
    /tmp/mp/bin/python scripts/atan_minimax.py 9 f32
"""
import struct
import sys

import mpmath as mp

mp.mp.dps = 80


def f(s):
    """(atan(t)/t - 1)/s with its series near 0, where the quotient cancels."""
    if s < mp.mpf("1e-20"):
        return -mp.mpf(1) / 3 + s / 5 - s * s / 7
    t = mp.sqrt(s)
    return (mp.atan(t) / t - 1) / s


def weight(s):
    """|d atan / d P| / atan(t): turns the error of P into an error relative to atan(t)."""
    if s == 0:
        return mp.mpf(0)
    t = mp.sqrt(s)
    return t * s / mp.atan(t)


def horner(c, s):
    acc = mp.mpf(0)
    for a in reversed(c):
        acc = acc * s + a
    return acc


def remez(n, iterations=40):
    # n coefficients, n + 1 alternation points. The weight vanishes at s = 0, so the points
    # start just inside the interval; Chebyshev points of the second kind as the first guess.
    pts = [(1 - mp.cos(mp.pi * (i + mp.mpf(1) / 2) / (n + 1))) / 2 for i in range(n + 1)]
    for _ in range(iterations):
        # Solve sum_j c_j s_i^j + (-1)^i E / w(s_i) = f(s_i).
        a = mp.matrix(n + 1, n + 1)
        b = mp.matrix(n + 1, 1)
        for i, s in enumerate(pts):
            for j in range(n):
                a[i, j] = s**j
            a[i, n] = (-1) ** i / weight(s)
            b[i] = f(s)
        sol = mp.lu_solve(a, b)
        c = [sol[j] for j in range(n)]

        def err(s):
            return weight(s) * (horner(c, s) - f(s))

        # New points: the extremum of the error between consecutive sign changes.
        grid = [mp.mpf(k) / 4000 for k in range(1, 4001)]
        vals = [err(s) for s in grid]
        new, best = [], None
        for s, v in zip(grid, vals):
            if best is None or mp.sign(v) != mp.sign(best[1]):
                if best is not None:
                    new.append(best)
                best = (s, v)
            elif abs(v) > abs(best[1]):
                best = (s, v)
        new.append(best)
        if len(new) < n + 1:
            break
        # Keep the n + 1 largest alternating extrema.
        while len(new) > n + 1:
            if abs(new[0][1]) < abs(new[-1][1]):
                new.pop(0)
            else:
                new.pop()
        pts = [s for s, _ in new]
    return c, max(abs(v) for _, v in new)


def round_to(x, precision):
    if precision == "f64":
        return float(x)
    return struct.unpack("f", struct.pack("f", float(x)))[0]


def main():
    n = int(sys.argv[1])
    precision = sys.argv[2]
    c, e = remez(n)
    rounded = [round_to(a, precision) for a in c]
    worst = max(
        abs(weight(s) * (horner([mp.mpf(a) for a in rounded], s) - f(s)))
        for s in [mp.mpf(k) / 20000 for k in range(1, 20001)]
    )
    eps = mp.mpf(2) ** (-52 if precision == "f64" else -23)
    print(f"# {n} coefficients: minimax relative error {mp.nstr(e, 5)} = {mp.nstr(e / eps, 4)} eps;"
          f" after rounding {mp.nstr(worst, 5)} = {mp.nstr(worst / eps, 4)} eps")
    for a in rounded:
        print(f"{a!r},")


if __name__ == "__main__":
    main()
