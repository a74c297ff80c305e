"""One line for a computation that failed on input that passed validation (an integrator's step size
underflow, an overflow, a singular matrix): what failed, on which input, and the likely cause, so
that a user sees neither a Traceback nor a failure without a reason. Light (no numpy at import)."""

from __future__ import annotations

import os

EXIT_NUMERICAL_FAILURE = 1
"""Exit status of a command whose computation failed on valid input (2 is bad input)."""

TRACEBACK_VARIABLE = "HYDROMOUNT_TRACEBACK"
"""Set it (to anything) to get the full Traceback of such a failure, for a bug report."""


def likely_cause(exc: BaseException) -> str:
    """A short guess at why ``exc`` happened, for the one-line error."""
    text = str(exc).lower()
    name = type(exc).__name__
    if name == "StepLimitError":
        return "the model is too stiff for the explicit solver at these parameter values"
    if "step size" in text or "required step" in text:
        return "the integrator cannot follow the response: parameters far apart in scale make the model too stiff"
    if isinstance(exc, (OverflowError, FloatingPointError)) or "overflow" in text:
        return "the response grows without bound: parameter values too extreme for the model"
    if isinstance(exc, ZeroDivisionError) or "divide" in text:
        return "a quantity that the model divides by is (numerically) zero: check the smallest parameter values"
    if name == "LinAlgError" or "singular" in text:
        return "a singular system: masses, stiffnesses or compliances too far apart in scale"
    if isinstance(exc, MemoryError):
        return "the computation needs more memory than there is: reduce the frequencies, samples or points"
    return "a failure of the solver on these parameter values"


def describe_failure(exc: BaseException, where: str) -> str:
    """``<where>: computation failed: <Type>: <message> (likely cause: ...)`` on one line."""
    message = " ".join(str(exc).split()) or "(no message)"
    if len(message) > 300:
        message = message[:300] + "..."
    return f"{where}: computation failed: {type(exc).__name__}: {message} (likely cause: {likely_cause(exc)})"


def show_traceback() -> bool:
    return bool(os.environ.get(TRACEBACK_VARIABLE))
