"""The alignment CLI tests' helpers: run ``unitachand`` in-process, and the small recipe they train with."""

import io
from contextlib import redirect_stdout

from lerobot_unitachand.cli.main import main

# A small, fast recipe for the 36-demonstration fixture: higher lr, small batches, 20 epochs (~220 steps).
TINY = ["--epochs", "20", "--batch_size", "64", "--lr", "1e-3", "--num_threads", "1", "--val_every", "5",
        "--checkpoint_every", "10"]


def cli(*args) -> tuple[int, str]:
    """Run ``unitachand ...`` in-process; (exit code, stdout)."""
    out = io.StringIO()
    with redirect_stdout(out):
        code = main([str(a) for a in args])
    return code, out.getvalue()
