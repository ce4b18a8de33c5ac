"""The ``openfoam`` fixture of the tests that run OpenFOAM: its install, or a skip naming the
install command (a failure instead when HPBUFFER_REQUIRE_OPENFOAM=1, as in CI)."""
import os

import pytest

from flow2d.openfoam import INSTALL_COMMAND, OpenFOAMError, find_openfoam


@pytest.fixture(scope="module")
def openfoam():
    try:
        return find_openfoam()
    except OpenFOAMError as error:
        if os.environ.get("HPBUFFER_REQUIRE_OPENFOAM") == "1":
            pytest.fail(f"HPBUFFER_REQUIRE_OPENFOAM=1 but OpenFOAM is missing: {error}")
        pytest.skip(f"OpenFOAM is not installed (`{INSTALL_COMMAND}`): {error}")
