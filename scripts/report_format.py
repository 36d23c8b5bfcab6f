"""Formatting shared by the report writers (validate.py, bench.py)."""
import math


def pf(ok):
    return "PASS" if ok else "FAIL"


def fmt_s(s):
    """Seconds as '12.3 s', '4 min 5 s' or '2 h 10 min'; '?' when unknown."""
    if s is None or not math.isfinite(s):
        return "?"
    if round(s, 1) < 60:
        return f"{s:.1f} s"
    if round(s) < 7200:
        whole = int(round(s))  # round first, so 299.6 s reads 5 min 0 s, not 4 min 60 s
        return f"{whole // 60} min {whole % 60} s"
    minutes = int(round(s / 60))
    return f"{minutes // 60} h {minutes % 60} min"
