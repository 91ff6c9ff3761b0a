"""Shared helpers: input validation, seeding and RNG (de)serialisation.

Every check raises :class:`ValueError` naming the offending field and its
allowed range, so bad input is reported where it arrives.
"""

from __future__ import annotations

import contextlib
import functools
import numbers
from typing import Any

import numpy as np

__all__ = [
    "as_generator",
    "check_bounds",
    "check_float",
    "check_point",
    "check_points",
    "check_positive_int",
    "single_threaded_blas",
    "generator_from_state",
    "generator_state",
    "to_unit",
    "from_unit",
]


def check_bounds(bounds: Any, name: str = "bounds") -> np.ndarray:
    """Validate a box.

    Args:
        bounds: Array-like of shape (d, 2), one ``[low, high]`` row per input,
            finite, with ``low < high``.
        name: Field name used in error messages.

    Returns:
        A float64 copy of shape (d, 2).

    Raises:
        ValueError: If the shape is not (d, 2) with d >= 1, a value is not
            finite, or a row has ``low >= high``.
    """
    try:
        b = np.array(bounds, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape (d, 2); got {bounds!r}") from exc
    if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] < 1:
        raise ValueError(
            f"{name} must have shape (d, 2) with d >= 1 (one [low, high] row per input); "
            f"got shape {b.shape}"
        )
    if not np.all(np.isfinite(b)):
        raise ValueError(f"{name} must be finite; got {b.tolist()}")
    bad = np.flatnonzero(b[:, 0] >= b[:, 1])
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name}[{i}] = {b[i].tolist()} must satisfy low < high"
        )
    return b


def check_point(x: Any, bounds: np.ndarray, name: str = "x", bounds_name: str = "bounds") -> np.ndarray:
    """Validate one point against a box.

    Args:
        x: Array-like of shape (d,).
        bounds: Box of shape (d, 2).
        name: Field name used in error messages.
        bounds_name: Name of the box used in error messages.

    Returns:
        A float64 copy of shape (d,). Values within a relative 1e-9 of the
        box (rounding) are clipped onto it.

    Raises:
        ValueError: On wrong length, a non-finite value, or a value outside
            the box.
    """
    d = bounds.shape[0]
    try:
        arr = np.array(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of length {d}; got {x!r}") from exc
    if arr.ndim == 0 and d == 1:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.shape[0] != d:
        raise ValueError(f"{name} must have length {d} (one value per row of {bounds_name}); got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite; got {arr.tolist()}")
    tol = 1e-9 * (bounds[:, 1] - bounds[:, 0])
    out = (arr < bounds[:, 0] - tol) | (arr > bounds[:, 1] + tol)
    if np.any(out):
        i = int(np.flatnonzero(out)[0])
        raise ValueError(
            f"{name}[{i}] = {float(arr[i])!r} is outside {bounds_name}[{i}] = "
            f"[{float(bounds[i, 0])!r}, {float(bounds[i, 1])!r}]"
        )
    return np.clip(arr, bounds[:, 0], bounds[:, 1])


def check_points(X: Any, bounds: np.ndarray, name: str = "X", bounds_name: str = "bounds") -> np.ndarray:
    """Validate a batch of points (n x d) against a box; see :func:`check_point`."""
    d = bounds.shape[0]
    try:
        arr = np.array(X, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape (n, {d}); got {X!r}") from exc
    if arr.ndim == 1 and d == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != d:
        raise ValueError(f"{name} must have shape (n, {d}); got shape {arr.shape}")
    return np.array(
        [check_point(row, bounds, f"{name}[{j}]", bounds_name) for j, row in enumerate(arr)],
        dtype=float,
    ).reshape(-1, d)


def check_positive_int(value: Any, name: str, minimum: int = 1) -> int:
    """Validate an integer option ``value >= minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def check_float(value: Any, name: str, low: float = -np.inf, high: float = np.inf, *,
                low_open: bool = False) -> float:
    """Validate a real option in ``[low, high]`` (``(low, high]`` if low_open)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value):
        raise ValueError(f"{name} must be a finite number in {'(' if low_open else '['}{low}, {high}]; got {value!r}")
    v = float(value)
    if v < low or v > high or (low_open and v == low):
        raise ValueError(f"{name} must be in {'(' if low_open else '['}{low}, {high}]; got {value!r}")
    return v


def as_generator(seed: Any) -> np.random.Generator:
    """Turn ``seed`` (None, int or Generator) into a fresh numpy Generator.

    A Generator passed in is copied (its state), so the optimiser never
    advances the caller's generator.
    """
    if isinstance(seed, np.random.Generator):
        return generator_from_state(generator_state(seed))
    if seed is None or (isinstance(seed, numbers.Integral) and not isinstance(seed, bool) and seed >= 0):
        return np.random.default_rng(seed)
    raise ValueError(f"seed must be None, a non-negative integer or a numpy Generator; got {seed!r}")


def generator_state(rng: np.random.Generator) -> dict:
    """JSON-serialisable state of a Generator (``bit_generator.state``)."""
    return _jsonable(rng.bit_generator.state)


def generator_from_state(state: dict) -> np.random.Generator:
    """Rebuild a Generator from :func:`generator_state` output."""
    name = state["bit_generator"]
    bitgen_cls = getattr(np.random, name, None)
    if bitgen_cls is None or not isinstance(bitgen_cls, type) or not issubclass(bitgen_cls, np.random.BitGenerator):
        raise ValueError(f"unknown bit generator {name!r} in saved RNG state")
    bg = bitgen_cls()
    bg.state = _from_jsonable(state)
    return np.random.Generator(bg)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return {"__ndarray__": obj.tolist(), "dtype": str(obj.dtype)}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def _from_jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        if "__ndarray__" in obj:
            return np.array(obj["__ndarray__"], dtype=obj["dtype"])
        return {k: _from_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_from_jsonable(v) for v in obj]
    return obj


def to_unit(X: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Map points (n x d or d) from the box to the unit cube."""
    return (X - bounds[:, 0]) / (bounds[:, 1] - bounds[:, 0])


def from_unit(U: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Map points (n x d or d) from the unit cube to the box (clipped onto it)."""
    X = bounds[:, 0] + U * (bounds[:, 1] - bounds[:, 0])
    return np.clip(X, bounds[:, 0], bounds[:, 1])


_CONTROLLER = None


def single_threaded_blas(func):
    """Decorator: run ``func`` with BLAS limited to one thread.

    The matrices here are small (n <= a few hundred): threads only add
    synchronisation cost, and on a busy machine spinning BLAS threads can
    slow such code by an order of magnitude.
    """

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        global _CONTROLLER
        try:
            if _CONTROLLER is None:
                from threadpoolctl import ThreadpoolController

                _CONTROLLER = ThreadpoolController()
            ctx = _CONTROLLER.limit(limits=1, user_api="blas")
        except Exception:  # threadpoolctl missing or failing: run as is
            ctx = contextlib.nullcontext()
        with ctx:
            return func(*args, **kwargs)

    return wrapper
