"""Fingers close until contact, then squeeze to a grip force: one solver for both hands.

A hand is sampled at K closure levels per finger (0 = open .. 1 = fully closed); at each level every finger's
normal load (Σ pressure × area over its own skin) is measured. Each finger's load is interpolated between
its levels; its first-contact level is where that load becomes positive; a common squeeze s ∈ [0, 1] then
advances every touching finger from its contact level towards full closure until the total load (fingers +
fixed contributions such as the palm) reaches the target. Fingers that never touch stay fully closed (an
operator closes them as far as they go).

Contact loads grow steeply, so :func:`close_fingers` samples twice: coarsely over the whole range to find
each finger's contact, then finely just past it, where the solution lies.
"""

import numpy as np

COARSE = np.linspace(0.0, 1.0, 17)
FINE_SPAN = 0.15  # closure range sampled finely after each finger's first contact
FINE_STEPS = 16
SQUEEZE_STEPS = 101


def finger_loads(pressure: np.ndarray, areas: np.ndarray, finger_of_point: np.ndarray, n_fingers: int) -> np.ndarray:
    """(K, P) pressures and areas at K levels -> (K, n_fingers) normal loads in N (finger -1 points ignored)."""
    own = finger_of_point >= 0
    one_hot = np.eye(n_fingers)[finger_of_point[own]]  # (P_own, F)
    return (pressure[:, own] * areas[:, own]) @ one_hot


def contact_levels(levels: np.ndarray, loads: np.ndarray) -> np.ndarray:
    """Per finger, the last sampled level before its load turns positive (1.0 if it never does)."""
    out = np.ones(loads.shape[1])
    for f in range(loads.shape[1]):
        touching = np.flatnonzero(loads[:, f] > 0)
        if len(touching):
            out[f] = levels[max(touching[0] - 1, 0), f]
    return out


def solve_closure(levels: np.ndarray, loads: np.ndarray, target: float, fixed_load: float = 0.0):
    """Closure per finger (F,) and the total load reached (N); ``levels`` and ``loads`` are (K, F)."""
    n_fingers = loads.shape[1]
    contact = contact_levels(levels, loads)
    touching = contact < 1.0

    def total(s):
        c = np.where(touching, contact + s * (1.0 - contact), 1.0)
        c = np.clip(c, levels[0], levels[-1])
        return c, fixed_load + sum(np.interp(c[f], levels[:, f], loads[:, f]) for f in range(n_fingers))

    # loads need not grow monotonically (a finger can slide past a small object), so take the first squeeze
    # that reaches the target on a fine grid, or the one carrying the most load if none does
    squeeze = np.linspace(0.0, 1.0, SQUEEZE_STEPS)
    totals = np.array([total(s)[1] for s in squeeze])
    reached = np.flatnonzero(totals >= target)
    return total(squeeze[reached[0]] if len(reached) else squeeze[totals.argmax()])


def close_fingers(evaluate, n_fingers: int, target: float):
    """Coarse-then-fine closure. ``evaluate(levels (K, F)) -> (loads (K, F), fixed_load)``; returns (closure, load)."""
    coarse = np.repeat(COARSE[:, None], n_fingers, 1)
    loads, _ = evaluate(coarse)
    start = contact_levels(coarse, loads)
    start = np.where(start < 1.0, start, 1.0 - FINE_SPAN)
    fine = start[None] + np.linspace(0.0, 1.0, FINE_STEPS)[:, None] * np.minimum(FINE_SPAN, 1.0 - start)[None]
    fine_loads, fixed = evaluate(fine)
    return solve_closure(fine, fine_loads, target, fixed)
