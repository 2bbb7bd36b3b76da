"""Shared settings of the pytest suite.

NUSSELT_CASES sets the number of cases per predicate and class (default 100000, the issue's
size; scripts/test.sh uses the default). NUSSELT_SEED sets the seed (default 20261217); a
failing case is printed with its arguments as hex floats, so it reproduces without the seed.
"""

import os

import numpy as np
import pytest


def pytest_report_header(config):
    return f"nusselt: {cases()} cases per predicate and class, seed {seed()}"


def cases() -> int:
    return int(os.environ.get("NUSSELT_CASES", "100000"))


def seed() -> int:
    return int(os.environ.get("NUSSELT_SEED", "20261217"))


@pytest.fixture
def rng():
    return np.random.default_rng(seed())
