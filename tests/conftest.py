import numpy as np
import pytest

from biped_gaits import load_robot

SEED = 20261213


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(SEED)


@pytest.fixture(scope="session")
def table3():
    return load_robot("table3")


@pytest.fixture(scope="session")
def rabbit():
    return load_robot("rabbit")
