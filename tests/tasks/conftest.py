"""Fixtures of the task-environment tests."""

import pytest
from task_helpers import CASES


@pytest.fixture(params=CASES, ids=[f"{t.removeprefix('unitachand_')}-{d}" for t, d in CASES])
def case(request):
    """A (task, domain) pair: every test using it runs for the five tasks in both domains."""
    return request.param
