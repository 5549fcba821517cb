"""Argument checks at the boundary, with numpy's and scipy's conventions: a
``TypeError`` for an argument of the wrong kind, a ``ValueError`` for a value
out of range, each naming the parameter, the value and what is allowed; and
the caps on work the command line applies (``rowdyn::limits``)."""

from __future__ import annotations

import math
import numbers
import os
from typing import Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _native

_MAX_THREADS, _MAX_RESAMPLES, _MAX_SAMPLES, _MAX_TABLE_BYTES = _native.limits()

#: The caps in force (``set_limits`` changes them): the command line's defaults.
LIMITS: Dict[str, int] = {
    "max_threads": _MAX_THREADS,
    "max_resamples": _MAX_RESAMPLES,
    "max_samples": _MAX_SAMPLES,
    "max_table_bytes": _MAX_TABLE_BYTES,
}

_U64 = 2**64 - 1


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def integer(
    name: str, value: object, *, minimum: Optional[int] = None, maximum: Optional[int] = None, limit: Optional[str] = None
) -> int:
    """``value`` as an ``int`` (a Python or numpy integer, not a bool)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, not {type(value).__name__} ({_shown(value)})")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name}={v}: must be at least {minimum}")
    if maximum is not None and v > maximum:
        hint = f" (raise it with rowdyn.set_limits({limit}=N))" if limit else ""
        raise ValueError(f"{name}={v}: more than the limit of {maximum}{hint}")
    return v


def optional_integer(name: str, value: object, **bounds: Optional[Union[int, str]]) -> Optional[int]:
    """``None``, or :func:`integer`."""
    return None if value is None else integer(name, value, **bounds)  # type: ignore[arg-type]


def number(name: str, value: object, *, positive: bool = False) -> float:
    """``value`` as a finite ``float`` (a Python or numpy number, not a str or bool)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, not {type(value).__name__} ({_shown(value)})")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}={v}: must be finite")
    if positive and v <= 0:
        raise ValueError(f"{name}={v}: must be above 0")
    return v


def optional_number(name: str, value: object, *, positive: bool = False) -> Optional[float]:
    """``None``, or :func:`number`."""
    return None if value is None else number(name, value, positive=positive)


def flag(name: str, value: object) -> bool:
    """``value`` as a ``bool`` (``True``/``False``, not ``"yes"`` or 1)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, not {type(value).__name__} ({_shown(value)})")
    return bool(value)


def choice(name: str, value: object, allowed: Sequence[str], aliases: Sequence[str] = ()) -> str:
    """``value``, one of ``allowed`` (or of the old names ``aliases``), in
    the words of the command line's bad flag value."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, one of {', '.join(map(repr, allowed))}; not {type(value).__name__} ({_shown(value)})")
    if value not in allowed and value not in aliases:
        raise ValueError(f"invalid value {value!r} for {name!r} (possible values: {', '.join(allowed)})")
    return value


def path(name: str, value: object) -> str:
    """``value`` as a path string (``str`` or ``os.PathLike``)."""
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name} must be a path (str or os.PathLike), not {type(value).__name__} ({_shown(value)})")
    text = os.fspath(value)
    if not isinstance(text, str):
        raise TypeError(f"{name} must be a text path, not {type(text).__name__}")
    return text


def axis_values(name: str, values: npt.ArrayLike) -> List[float]:
    """A grid axis' values: a 1-D sequence of finite numbers."""
    if isinstance(values, (str, bytes)):
        raise TypeError(f"grid[{name!r}] must be a 1-D sequence of numbers, not {type(values).__name__} ({_shown(values)})")
    array = np.asarray(values)
    if array.dtype.kind not in "iuf":
        raise TypeError(f"grid[{name!r}] must hold numbers (changes in m, factors or ms), not {array.dtype} ({_shown(values)})")
    if array.ndim != 1:
        raise ValueError(f"grid[{name!r}] must be 1-D (one value per step), not of shape {array.shape}")
    array = array.astype(float)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"grid[{name!r}]: every value must be finite, got {_shown(values)}")
    return [float(v) for v in array]


def threads(value: object) -> Optional[int]:
    """``threads``: ``None`` (all cores) or 1 … the limit, as ``--threads``."""
    if value is None:
        return None
    n = integer("threads", value)
    if n < 1:
        raise ValueError(f"threads={n}: give at least 1 (or None for all cores)")
    limit = LIMITS["max_threads"]
    if n > limit:
        raise ValueError(
            f"threads={n}: more than the limit of {limit} threads on this {os.cpu_count() or 1}-core machine "
            "(raise it with rowdyn.set_limits(max_threads=N))"
        )
    return n


def seed(value: object) -> int:
    """A bootstrap seed: an unsigned 64-bit integer."""
    return integer("seed", value, minimum=0, maximum=_U64)


def bootstrap(value: object) -> int:
    """Bootstrap resamples: 0 (none) … the limit (the native side checks the minimum of an interval)."""
    return integer("bootstrap", value, minimum=0, maximum=LIMITS["max_resamples"], limit="max_resamples")


def set_limits(**limits: int) -> Dict[str, int]:
    """Changes the caps on work: ``max_threads``, ``max_resamples``,
    ``max_samples`` (of a synthetic twin), ``max_table_bytes`` (a sweep's
    table in memory); returns the caps now in force."""
    for name, value in limits.items():
        if name not in LIMITS:
            raise TypeError(f"set_limits() got an unexpected keyword {name!r} (limits: {', '.join(LIMITS)})")
        LIMITS[name] = integer(name, value, minimum=1)
    return dict(LIMITS)
