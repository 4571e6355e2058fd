"""The text form of a number in the reference tables that make_fixture.py and
make_reference.py write for the report tests: repr() for a finite value,
nan, inf and -inf otherwise (what the C++ tests parse back)."""

import math


def fmt(v):
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(v)
