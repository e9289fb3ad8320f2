"""The checks of Python arguments before they reach the C++ (whose own checks
give the ranges): a number is an int or a real float, never a bool, a string or
a complex; a count is a whole number. ValueError names the keyword."""
import math as _math
import numbers as _numbers
import os as _os

import numpy as _np


def whole(value, what):
    """A whole number (an int, or a real float without a fractional part) as an
    int; its range is the C++ side's check."""
    if not isinstance(value, (bool, _np.bool_)):
        if isinstance(value, _numbers.Integral):
            return int(value)
        if isinstance(value, _numbers.Real) and _math.isfinite(value) and float(value).is_integer():
            return int(value)
    raise ValueError(f"{what} must be a whole number (got {value!r})")


def real(value, what):
    """A real number as a float (its range is the C++ side's check)."""
    if isinstance(value, _numbers.Real) and not isinstance(value, (bool, _np.bool_)):
        return float(value)
    raise ValueError(f"{what} must be a real number (got {value!r})")


def optional_real(value, what):
    return None if value is None else real(value, what)


def reals(values, count, what):
    """`count` real numbers as a tuple of floats."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__") or len(values) != count:
        raise ValueError(f"{what} must be {count} real numbers (got {values!r})")
    return tuple(real(v, f"{what}[{i}]") for i, v in enumerate(values))


def path(value, what):
    """A file name (str or os.PathLike of str) as a str; bytes, other types and
    a NUL (which would cut the name short in the C++) are refused."""
    if isinstance(value, _os.PathLike):
        value = _os.fspath(value)
    if not isinstance(value, str):
        raise ValueError(f"{what} must be a file name (str or path-like; got {value!r})")
    if "\0" in value:
        raise ValueError(f"{what} must be a file name without a NUL character (got {value!r})")
    return value
