"""Simulated tactile devices: pressure at the sensors -> raw device counts (see :mod:`params`)."""

import numpy as np

from lerobot_unitachand.sim.params import GloveSensorParams, InspireSensorParams


class GloveDevice:
    """One glove instance: per-sensor baseline, span, sensitivity, dead sensors drawn from ``seed``."""

    def __init__(self, corners: np.ndarray, params: GloveSensorParams = GloveSensorParams(), seed: int = 0):
        rng = np.random.default_rng(seed)
        n = len(corners)
        self.params = params
        self.baseline = np.clip(rng.normal(params.baseline_mean, params.baseline_spread, n), 0, None)
        self.span = rng.normal(params.span_mean, params.span_spread, n)
        self.sensitivity = np.clip(rng.normal(1.0, params.sensitivity_spread, n), 0.3, None)
        self.dead = rng.random(n) < params.dead_fraction
        self.adjacency = _adjacency(corners)

    def read(self, pressure: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """(..., N) Pa -> (..., N) raw counts (float, integer-valued, in [0, adc_max])."""
        p = self.params
        response = 1.0 - np.exp(-pressure * self.sensitivity / p.saturation_pressure)
        response = response + p.crosstalk * (response @ self.adjacency.T)
        counts = self.baseline + self.span * np.clip(response, 0.0, 1.0)
        counts = np.where(self.dead, self.baseline, counts + rng.normal(0.0, p.noise, counts.shape))
        return np.round(np.clip(counts, 0, p.adc_max))


class InspireDevice:
    """One Inspire hand: per-taxel gain, dead taxels drawn from ``seed``."""

    def __init__(self, n_taxels: int, params: InspireSensorParams = InspireSensorParams(), seed: int = 0):
        rng = np.random.default_rng(seed)
        self.params = params
        self.gain = params.gain_mean * np.clip(rng.normal(1.0, params.gain_spread, n_taxels), 0.3, None)
        self.dead = rng.random(n_taxels) < params.dead_fraction

    def read(self, pressure: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        p = self.params
        counts = p.offset + self.gain * pressure + rng.normal(0.0, p.noise, pressure.shape) * (pressure > 0)
        counts = np.where(self.dead, 0.0, counts)
        return np.round(np.clip(counts, 0, p.adc_max))


def _adjacency(corners: np.ndarray) -> np.ndarray:
    """Row-normalised adjacency of sensors sharing a corner vertex (crosstalk runs along shared edges)."""
    n = len(corners)
    shared = np.zeros((n, n))
    for i in range(n):
        shared[i] = np.isin(corners, corners[i]).any(1)
    np.fill_diagonal(shared, 0.0)
    degree = shared.sum(1, keepdims=True)
    return np.divide(shared, degree, out=np.zeros_like(shared), where=degree > 0)
