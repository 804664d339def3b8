"""Loopback servers speaking each device's protocol (Inspire Modbus TCP, RealMan JSON/UDP, glove UDP-JSON),
for tests, benchmarks and demos; ``unitachand emulate <device>`` runs one."""
