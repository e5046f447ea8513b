"""subnewton: Newton's interpolation through four points (thesis ch. 3.3.2, flowchart C.9).

The thesis interpolates the corrected fuel flow across altitude "by Newtons method of the fourth
order": the cubic through four (altitude, fuel flow) points, in Newton's divided-difference form.
"""
from __future__ import annotations


def divided_differences(xs, ys) -> list[float]:
    """Newton coefficients [f[x0], f[x0,x1], f[x0,x1,x2], f[x0..x3]] (flowchart C.9).

    xs: four distinct abscissae (here altitudes in ft); ys: their values (here lb/hr/engine).
    """
    if len(xs) != len(ys) or len(xs) < 2:
        raise ValueError("subnewton needs as many values as abscissae, at least two")
    if len(set(xs)) != len(xs):
        raise ValueError(f"subnewton: abscissae must be distinct, got {list(xs)}")
    coef = [float(y) for y in ys]
    n = len(xs)
    for k in range(1, n):
        for i in range(n - 1, k - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) / (xs[i] - xs[i - k])
    return coef


def newton(xs, ys, x: float) -> float:
    """Value at ``x`` of the polynomial through (xs, ys), Newton form, Horner evaluation (C.9).

    With four points this is the thesis's cubic; it reproduces cubic data exactly and the
    given points exactly.  Units: those of the data (here altitude in ft, corrected fuel flow in
    lb/hr/engine).
    """
    coef = divided_differences(xs, ys)
    n = len(xs)
    result = coef[-1]
    for i in range(n - 2, -1, -1):
        result = result * (x - xs[i]) + coef[i]
    return result


def terms(xs, x: float) -> tuple:
    """The parts of :func:`newton` that depend on the abscissae alone (here altitudes in ft), for
    reuse with many ordinates (flowchart C.9): (x - x_i for each i, the divided-difference
    denominators in the order :func:`divided_differences` uses them)."""
    n = len(xs)
    if n < 1:
        raise ValueError("subnewton needs at least one abscissa")
    if len(set(xs)) != n:
        raise ValueError(f"subnewton: abscissae must be distinct, got {list(xs)}")
    den = tuple(xs[i] - xs[i - k] for k in range(1, n) for i in range(n - 1, k - 1, -1))
    return tuple(x - xi for xi in xs), den


def newton_at(ys, terms_) -> float:
    """:func:`newton` with its abscissa terms precomputed by :func:`terms`: the same operations in
    the same order, so the same value to the last bit (C.9).  Units: those of ``ys`` (lb/hr/engine)."""
    dx, den = terms_
    n = len(ys)
    if n == 4:   # the thesis's cubic, unrolled
        c0, c1, c2, c3 = ys
        c3 = (c3 - c2) / den[0]
        c2 = (c2 - c1) / den[1]
        c1 = (c1 - c0) / den[2]
        c3 = (c3 - c2) / den[3]
        c2 = (c2 - c1) / den[4]
        c3 = (c3 - c2) / den[5]
        return ((c3 * dx[2] + c2) * dx[1] + c1) * dx[0] + c0
    coef, m = list(ys), 0
    for k in range(1, n):
        for i in range(n - 1, k - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) / den[m]
            m += 1
    result = coef[-1]
    for i in range(n - 2, -1, -1):
        result = result * dx[i] + coef[i]
    return result
