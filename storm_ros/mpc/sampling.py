"""
Noise sequences for MPPI: Halton + knot B-spline, Gaussian + comb filter, mixed.

Every sampler returns unit-scale noise eps (K, H, n); the controller turns it
into accelerations ``mean + std * eps``. Halton sequences are deterministic
(scrambled with a fixed seed), so fixed-sample mode reproduces released STORM.
"""

import numpy as np
from scipy import interpolate, special
from scipy.stats import qmc
import torch


def halton_normal(count: int, dim: int, seed: int) -> np.ndarray:
    """Return ``count`` quasi-random standard-normal points (count, dim) from a Halton set."""
    points = qmc.Halton(d=dim, scramble=True, seed=seed).random(count)
    return special.ndtri(np.clip(points, 1e-6, 1 - 1e-6))


def bspline_through_knots(knots: np.ndarray, horizon: int, degree: int = 3) -> np.ndarray:
    """
    Evaluate an interpolating B-spline through knot values at every step index.

    knots: (K, n_knots, n) values spread evenly over step indices 0..H-1;
    returns (K, H, n).
    """
    n_knots = knots.shape[1]
    knot_index = np.linspace(0, horizon - 1, n_knots)
    spline = interpolate.make_interp_spline(knot_index, knots, k=min(degree, n_knots - 1),
                                            axis=1)
    return spline(np.arange(horizon))


def halton_bspline(count: int, horizon: int, dof: int, knot_scale: int,
                   seed: int) -> np.ndarray:
    """
    Return Halton knot B-spline noise (count, H, n).

    Knots per joint = max(2, H // knot_scale), drawn from a Halton set mapped
    through the inverse normal CDF; each sequence is scaled back to unit
    standard deviation over the batch so ``std`` keeps its meaning.
    """
    n_knots = max(2, horizon // knot_scale)
    knots = halton_normal(count, n_knots * dof, seed).reshape(count, n_knots, dof)
    noise = bspline_through_knots(knots, horizon)
    return noise / max(noise.std(), 1e-9)


def comb_filtered(count: int, horizon: int, dof: int, coefficients, seed: int) -> np.ndarray:
    """
    Return pseudo-random Gaussian noise smoothed by a comb filter (count, H, n).

    e'_t = b0 e_t + b1 e_{t-1} + b2 e_{t-2}, then scaled to unit standard deviation.
    """
    raw = np.random.default_rng(seed).standard_normal((count, horizon + 2, dof))
    b0, b1, b2 = coefficients
    noise = b0 * raw[:, 2:] + b1 * raw[:, 1:-1] + b2 * raw[:, :-2]
    return noise / max(noise.std(), 1e-9)


class NoiseSampler:
    """
    Draw (K, H, n) unit noise from one of 'halton_bspline', 'random_comb', 'mixed'.

    'mixed' takes ``bspline_fraction`` of the sequences from the B-spline sampler
    and the rest from the comb filter. With ``fixed`` the samples are computed
    once per (K, H) and reused every iteration (released STORM); otherwise each
    call draws fresh ones (the seed advances). With ``flip_signs`` every call
    multiplies each sequence's noise on each joint by a random sign: fresh
    directions at no sampling cost, the same smoothness and distribution.
    """

    def __init__(self, settings, dof: int, device, dtype):
        """
        Take the sampler's fields of ``settings`` (an MPPISettings: its SAMPLING group).

        sampler is the kind, fixed_samples the reuse; noise for ``dof`` joints.
        """
        self.kind = settings.sampler
        self.dof = dof
        self.knot_scale = settings.knot_scale
        self.comb_coefficients = tuple(settings.comb_coefficients)
        self.bspline_fraction = settings.bspline_fraction
        self.fixed = settings.fixed_samples
        self.flip_signs = settings.flip_signs
        self.seed = settings.seed
        self._signs = torch.Generator().manual_seed(self.seed)
        self.device, self.dtype = device, dtype
        self._cache: dict[tuple[int, int], torch.Tensor] = {}
        self._draws = 0

    def restart(self) -> None:
        """Draw from the beginning again: the first fresh set, the first signs."""
        self._signs.manual_seed(self.seed)
        self._draws = 0

    def _draw(self, count: int, horizon: int, seed: int) -> np.ndarray:
        if self.kind == 'halton_bspline':
            return halton_bspline(count, horizon, self.dof, self.knot_scale, seed)
        if self.kind == 'random_comb':
            return comb_filtered(count, horizon, self.dof, self.comb_coefficients, seed)
        splines = int(round(self.bspline_fraction * count))
        return np.concatenate([
            halton_bspline(splines, horizon, self.dof, self.knot_scale, seed),
            comb_filtered(count - splines, horizon, self.dof, self.comb_coefficients, seed)])

    def sample(self, count: int, horizon: int) -> torch.Tensor:
        """Return unit noise (count, horizon, n)."""
        key = (count, horizon)
        if self.fixed and key in self._cache:
            noise = self._cache[key]
        else:
            seed = self.seed if self.fixed else self.seed + self._draws
            self._draws += 1
            noise = torch.as_tensor(self._draw(count, horizon, seed), dtype=self.dtype,
                                    device=self.device)
            if self.fixed:
                self._cache = {key: noise}
        if not self.flip_signs:
            return noise
        signs = torch.randint(0, 2, (count, 1, self.dof), generator=self._signs) * 2 - 1
        return noise * signs.to(self.device, self.dtype)
