"""
The horizon's time-step schedule and time shifts of sequences defined on it.

A sequence U (H, n) holds one value per step; step k starts at
``start_times[k] = sum(dt[:k])`` and lasts ``dt[k]`` (s).
"""

import torch


def time_steps(horizon: int, base_dt: float, uniform_steps: int, max_dt: float) -> torch.Tensor:
    """
    Return the step lengths dt (H,) in s.

    The first ``uniform_steps`` steps last ``base_dt``; the remaining ones rise
    linearly to ``max_dt`` at the last step (released STORM: 15 x 0.02 s, then
    15 steps up to 0.2 s). ``max_dt == base_dt`` or ``uniform_steps >= horizon``
    give a uniform schedule.
    """
    uniform = min(uniform_steps, horizon)
    rising = horizon - uniform
    dt = torch.full((horizon,), base_dt, dtype=torch.float64)
    if rising > 0:
        dt[uniform:] = torch.linspace(base_dt, max_dt, rising + 1, dtype=torch.float64)[1:]
    return dt


def start_times(dt: torch.Tensor) -> torch.Tensor:
    """Return the start time (H,) of every step, s."""
    return torch.cumsum(dt, 0) - dt


def time_to_end(dt: torch.Tensor) -> torch.Tensor:
    """Return the time (H,) from the start of every step to the end of the horizon, s."""
    return torch.flip(torch.cumsum(torch.flip(dt, [0]), 0), [0])


def resample(sequence: torch.Tensor, times: torch.Tensor, query: torch.Tensor) -> torch.Tensor:
    """
    Evaluate a sequence (..., H, n) given at ``times`` (H,) at ``query`` (H',) s.

    Linear between the given times; past the last one the last value is held.
    """
    times = times.to(sequence.dtype)
    query = query.to(sequence.dtype).clamp(min=float(times[0]), max=float(times[-1]))
    upper = torch.searchsorted(times, query, right=True).clamp(1, len(times) - 1)
    lower = upper - 1
    span = (times[upper] - times[lower]).clamp(min=1e-12)
    weight = ((query - times[lower]) / span).clamp(0.0, 1.0)[:, None]
    return sequence[..., lower, :] * (1 - weight) + sequence[..., upper, :] * weight


def shift_in_time(sequence: torch.Tensor, dt: torch.Tensor, elapsed: float) -> torch.Tensor:
    """
    Return ``sequence`` (..., H, n) advanced by ``elapsed`` s on the schedule ``dt`` (H,).

    Value k of the result is the sequence at start_times[k] + elapsed,
    interpolated between step start times (not rounded to an index).
    """
    times = start_times(dt)
    return resample(sequence, times, times + elapsed)
