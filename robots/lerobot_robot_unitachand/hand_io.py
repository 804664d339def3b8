"""The Inspire hand's I/O cycle, run by a :class:`Poller`: one socket, one thread, no waiting in the control loop.

Each cycle writes the newest joint target if it moved past a dead band (the hand takes 30–60 Hz writes,
each with its ACK), then reads the status (angles, forces, errors) and the full tactile sweep. After the
driver reconnected (a power-cycled hand forgets its set-points) it writes speed, force limit and target again.
"""

import logging
from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.drivers.inspire_modbus import InspireHand
from lerobot_unitachand.drivers.inspire_protocol import N_DOF

log = logging.getLogger(__name__)

DEAD_BAND_RAD = 0.004  # about 3 raw steps of a finger: smaller changes are not written


@dataclass(frozen=True)
class HandReading:
    q: np.ndarray  # (6,) rad
    force_n: np.ndarray  # (6,) N
    taxels: np.ndarray  # (1062,) counts


class HandIO:
    def __init__(self, hand: InspireHand, speed: float, force_limit_n: float):
        self.hand, self.speed, self.force_limit_n = hand, speed, force_limit_n
        self.open_q = hand.model.q_ranges[:, 0].copy()  # raw 1000 end of every DoF: fingers extended
        self.target: np.ndarray | None = None  # set by the robot; written by the next cycle
        self._written: np.ndarray | None = None
        self._reconnects = -1  # forces the set-up writes on the first cycle
        self._errors: dict = {}

    def command(self, q6: np.ndarray) -> None:
        self.target = np.clip(q6, *self.hand.model.q_ranges.T)

    def step(self) -> HandReading:
        if self.hand.link.reconnects != self._reconnects:
            self._reconnects = self.hand.link.reconnects
            self.hand.set_speeds([self.speed] * N_DOF)
            self.hand.set_forces([self.force_limit_n] * N_DOF)
            self._written = None
        target = self.target
        if target is not None and (self._written is None or np.abs(target - self._written).max() > DEAD_BAND_RAD):
            self.hand.set_angles(target)
            self._written = target
        status = self.hand.status()
        faults = {dof: bits for dof, bits in status.errors.items() if bits}
        if faults != self._errors:
            log.warning("%s: hand errors %s", self.hand.link.device, faults or "cleared")
            self._errors = faults
        return HandReading(status.q, status.force_n, self.hand.read_tactile())
