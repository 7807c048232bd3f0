import pytest

from asymdyn import preset


@pytest.fixture(scope="session")
def coach():
    """The paper's symmetric 9-DOF vehicle."""
    return preset("paper-9dof")


@pytest.fixture(scope="session")
def asym():
    """The asymmetric 9-DOF coach (off-centre CoG, Dxy, unequal springs)."""
    return preset("paper-9dof-asymmetric")


@pytest.fixture(scope="session")
def road():
    return preset("road-2axle")
