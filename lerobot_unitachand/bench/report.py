"""Printing benchmark results: a readable table by default, one JSON object with ``--json``."""

import json
import os
import platform
import sys


def machine() -> dict:
    return {"python": platform.python_version(), "cpu_threads": len(os.sched_getaffinity(0)), "platform": platform.platform()}


def emit(name: str, rows: list[dict], as_json: bool, extra: dict | None = None) -> None:
    """Print ``rows`` (dicts with the same keys) under benchmark ``name``."""
    if as_json:
        json.dump({"benchmark": name, "machine": machine(), "results": rows, **(extra or {})}, sys.stdout, indent=2)
        print()
        return
    print(f"# {name}  ({machine()['cpu_threads']} threads, Python {machine()['python']})")
    if rows:
        keys = list(rows[0])
        widths = [max(len(k), *(len(_fmt(r[k])) for r in rows)) for k in keys]
        print("  ".join(k.ljust(w) for k, w in zip(keys, widths)))
        for r in rows:
            print("  ".join(_fmt(r[k]).ljust(w) for k, w in zip(keys, widths)))
    for key, value in (extra or {}).items():
        print(f"{key}: {_fmt(value)}")


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:,.1f}" if abs(value) >= 100 else f"{value:.3g}"
    return str(value)
