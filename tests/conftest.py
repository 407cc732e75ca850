"""Shared fixtures: where the optional Hopkins 155 copy lives."""

import os
from pathlib import Path

import pytest

# The benchmark is not shipped with skchain. Point SKCHAIN_HOPKINS155 at an
# extracted copy; the tests that need it skip cleanly otherwise.
_DEFAULT = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "hopkins155"


@pytest.fixture(scope="session")
def hopkins_path():
    path = Path(os.environ.get("SKCHAIN_HOPKINS155", _DEFAULT))
    if not path.is_dir():
        pytest.skip(f"Hopkins 155 not found at {path}; set SKCHAIN_HOPKINS155")
    return path
