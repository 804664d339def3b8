"""Thread settings for latency-bound torch code."""

import contextlib

import torch


@contextlib.contextmanager
def single_threaded():
    """Run tiny-tensor torch code on one intra-op thread: for (B<100, 16×3×3) work, thread hand-offs cost
    more than they save, and on a busy 2-core machine they cost 10× (measured: 20 ms vs 1.3 ms)."""
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(previous)
