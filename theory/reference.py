"""Arbitrary-precision (mpmath) references for the BCK integral, used by the tests and
the benchmark; independent of the float64 code (needs ``mpmath``, a test dependency).

``ln F_d(y) = y + s ln y + ln g`` with ``g = y M(1, s+2, -y)/(s+1)`` (Kummer's
transformation of ``F_d = y^{s+1} M(s+1, s+2, y)/(s+1)``), ``s = d/2``.
"""
from __future__ import annotations

import mpmath as mp


def ref_log_time(y, d, dps: int = 50):
    """ln F_d(y) as an mpmath number, ``dps`` digits."""
    with mp.workdps(dps):
        y = mp.mpf(y)
        s = mp.mpf(d) / 2
        g = y * mp.hyp1f1(1, s + 2, -y) / (s + 1)
        return y + s * mp.log(y) + mp.log(g)


def ref_radius_from_log_tau(log_tau, d, dps: int = 50, start=None):
    """y solving ln F_d(y) = log_tau (log_tau taken as exact), by mpmath's secant/Newton
    iteration in ln y from ``start`` (default: a crude two-regime guess)."""
    with mp.workdps(dps):
        a = mp.mpf(log_tau)
        s = mp.mpf(d) / 2
        if start is None:
            if a < 1:
                start = mp.exp((a + mp.log(s + 1)) / (s + 1))
            else:
                start = a - s * mp.log(a) + s / a
        f = lambda v: ref_log_time(mp.exp(v), d, dps) - a  # noqa: E731
        v = mp.findroot(f, mp.log(mp.mpf(start)), tol=mp.mpf(10) ** (-dps + 5))
        return mp.exp(v)
