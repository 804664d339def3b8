"""Wire-level device clients in SI units: Inspire RH56DFTP (Modbus TCP), RealMan arm (official SDK), glove streams.

They know nothing of the simulator; :mod:`lerobot_unitachand.emulators` speaks the same protocols on loopback.
"""
