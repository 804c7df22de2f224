"""Fixtures shared by the vehicle tests: contact data built once per session."""

from __future__ import annotations

import pytest

from treadopt.profiles import library
from treadopt.vehicle import wagon_contact


@pytest.fixture(scope="session")
def lm_cn60():
    """Contact data of LM wheels on CN60 rails for the 4 wheelsets."""
    return wagon_contact(library.get("LM"), library.get("CN60"))
