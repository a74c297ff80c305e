"""The work a sweep file asks for, counted before any of it is done, and the limits it must stay
under (a sweep file's ``work_limits`` raises them): so that a typo (``num: 1000000000``,
``duration_s: 1e9``) is refused by ``sweep plan`` in a second, with the number and the limit, rather
than allocating gigabytes or running for days.

The costs are counted in the units that take the time: points, rig solves (one periodic steady state
of the mount at one amplitude and frequency; 10-100 ms each for the fluid model with the shooting
solver) and transient samples (samples of the engine-force record integrated per point). The example
sweep (sweeps/decoupler_design.yaml) asks for 20 points, 320 rig solves and 60,000 samples.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field

from hydromount.params.specs import _Frozen

MAX_POINTS = 10_000
"""Points of one sweep by default (about 10 CPU hours at the example sweep's 3 s a point)."""
MAX_RIG_SOLVES = 200_000
"""Rig solves (points x amplitudes x frequencies) of one sweep by default."""
MAX_TRANSIENT_SAMPLES = 100_000_000
"""Transient samples (points x duration x sample rate) of one sweep by default."""

_Limit = Annotated[int, Field(strict=True, ge=1, le=10**12)]


class WorkLimits(_Frozen):
    """A sweep file's ``work_limits``: raise any of the defaults explicitly to run a larger sweep."""

    points: _Limit = MAX_POINTS
    rig_solves: _Limit = MAX_RIG_SOLVES
    transient_samples: _Limit = MAX_TRANSIENT_SAMPLES


def grid_size(axes: list) -> int:
    """Points per mount of a grid of ``GridAxis`` (and ``ChoiceAxis``) entries, without expanding it
    (exact integers). A random axis in a grid is refused later, with its own message; it counts as
    one value here."""

    def count(a) -> int:
        for form in ("values", "choices"):
            if getattr(a, form, None) is not None:
                return len(getattr(a, form))
        return getattr(a, "num", None) or 1

    return math.prod(count(a) for a in axes)


def work_problems(points: int, outputs, limits: WorkLimits) -> list[tuple[str, str]]:
    """(key, problem) for each cost of a sweep of ``points`` points and ``outputs`` above ``limits``."""
    problems = []
    raise_it = "raise work_limits.{} in the sweep file to run it anyway"
    if points > limits.points:
        problems.append(
            ("parameters", f"{points} points exceed the limit of {limits.points}; " + raise_it.format("points"))
        )
        return problems  # the per-point costs below would only repeat it
    rig = outputs.dynamic_stiffness
    if rig is not None:
        solves = points * len(rig.amplitudes_pp_mm) * len(rig.freqs_hz)
        if solves > limits.rig_solves:
            problems.append(
                (
                    "outputs.dynamic_stiffness",
                    f"{points} points x {len(rig.amplitudes_pp_mm)} amplitudes x {len(rig.freqs_hz)} frequencies = "
                    f"{solves} rig solves exceed the limit of {limits.rig_solves}; " + raise_it.format("rig_solves"),
                )
            )
    force = outputs.transmitted_force
    if force is not None:
        samples = points * round(force.duration_s * force.sample_rate_hz)
        if samples > limits.transient_samples:
            problems.append(
                (
                    "outputs.transmitted_force",
                    f"{points} points x {force.duration_s:g} s x {force.sample_rate_hz:g} Hz = {samples} samples "
                    f"exceed the limit of {limits.transient_samples}; " + raise_it.format("transient_samples"),
                )
            )
    return problems
