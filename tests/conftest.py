import numpy as np
import pytest

from biped_gaits import load_robot
from biped_gaits.motion import compiled

SEED = 20261213


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(SEED)


@pytest.fixture(params=compiled.CHOICES)
def both_evaluations(request):
    """Run a test with the compiled core, then with the Python reference (``compiled.use``)."""
    compiled.use(request.param)
    yield request.param
    compiled.use("compiled")


@pytest.fixture(scope="session")
def table3():
    return load_robot("table3")


@pytest.fixture(scope="session")
def rabbit():
    return load_robot("rabbit")


def pytest_addoption(parser):
    parser.addoption("--run-install", action="store_true",
                     help="also run the tests marked 'install' (a wheel built and installed into a fresh venv: "
                          "minutes; .ci/run runs them)")


def pytest_configure(config):
    config.addinivalue_line("markers", "install: builds the wheel and installs it into a fresh virtual environment "
                                       "(minutes); run with --run-install, as .ci/run does")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--run-install"):
        return
    skip = pytest.mark.skip(reason="builds and installs the wheel (minutes): run with --run-install, as .ci/run does")
    for item in items:
        if "install" in item.keywords:
            item.add_marker(skip)
