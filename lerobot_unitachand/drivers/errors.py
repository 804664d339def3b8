"""Errors raised by the wire drivers.

Each names the device and its address so that a log line alone says which cable to check. They derive
from the builtin the caller would expect (``TimeoutError``, ``ConnectionError``), so generic handlers work.
"""


class DeviceError(Exception):
    """Base class: something went wrong talking to ``device``."""

    def __init__(self, device: str, message: str):
        super().__init__(f"{device}: {message}")
        self.device = device


class DeviceTimeoutError(DeviceError, TimeoutError):
    """The device accepted the connection but did not answer within the stated timeout (stalled)."""


class DeviceConnectionError(DeviceError, ConnectionError):
    """The device could not be reached, or the connection was lost and could not be re-established."""


class DeviceProtocolError(DeviceError):
    """The device answered something that does not parse as a reply to what was asked (malformed)."""


class ModbusExceptionError(DeviceProtocolError):
    """The device answered with a Modbus exception (function code | 0x80)."""

    def __init__(self, device: str, message: str, code: int):
        super().__init__(device, message)
        self.code = code
