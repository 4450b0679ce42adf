"""Arguments checked before they reach Rust: each bad one is a ValueError or
TypeError naming it, never a silent change, a wrapped seed or an abort."""

from __future__ import annotations

import math
import numbers
import os
import threading

import numpy as np

#: The largest seed corral takes: seeds are unsigned 64-bit integers.
MAX_SEED = 2**64 - 1


def integer(value, name: str, low: int, high: int) -> int:
    """``value`` as an int in ``[low, high]``; a float, a string or a bool is
    refused, not rounded or parsed."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: {value!r} is not an integer")
    value = int(value)
    if not low <= value <= high:
        raise ValueError(f"{name}: {value} is outside {low}..{high}")
    return value


#: The most of each kind an observation can list (``k_hunters`` and the rest).
MAX_OBSERVED = 1024


def observation_sizes(**sizes) -> None:
    """``k_hunters``, ``k_targets``, ``k_surfaces`` and ``k_messages``, each
    an integer in ``0..MAX_OBSERVED`` (2**62 once panicked in Rust)."""
    for name, value in sizes.items():
        integer(value, name, 0, MAX_OBSERVED)


def seed(value, name: str = "seed", count: int = 1) -> int:
    """A seed, with room for ``count`` consecutive ones (no wrapping)."""
    return integer(value, name, 0, MAX_SEED - (count - 1))


def path(value, name: str) -> str:
    """A path given as str or ``os.PathLike`` (``pathlib.Path``)."""
    try:
        text = os.fspath(value)
    except TypeError:
        raise TypeError(f"{name}: {value!r} is not a path") from None
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    return text


def finite_number(value, name: str) -> float:
    """A finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: {value!r} is not a number")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: {value} is not finite")
    return value


def action(value, name: str) -> np.ndarray:
    """One agent's action: two finite numbers (out of [-1, 1] they are
    clipped, as the action space says; NaN and infinity are refused)."""
    try:
        array = np.asarray(value, dtype=np.float32).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: {value!r} is not two numbers (v, omega)") from None
    if array.shape != (2,):
        raise ValueError(f"{name}: {array.size} numbers, expected 2 (v, omega)")
    if not np.isfinite(array).all():
        raise ValueError(f"{name}: {array.tolist()} holds NaN or infinity")
    return array


class OwnerThread:
    """The thread that made an env: its Rust core may only be used there."""

    def __init__(self):
        self._ident = threading.get_ident()

    def check(self, what: str):
        if threading.get_ident() != self._ident:
            raise RuntimeError(
                f"{what}: this env was made in another thread and can only be used there; "
                "make one per thread, or pickle it to copy it"
            )


def available_memory_bytes() -> int:
    """Memory the machine can give now (MemAvailable), or 0 if unknown."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 0
