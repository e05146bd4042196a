import pytest


@pytest.fixture(scope="session")
def toy_artifacts(tmp_path_factory):
    """Artifacts fitted to the analytic toy models (calibration.toy_models), built once."""
    from calibration.toy_models import build_toy_artifacts

    return build_toy_artifacts(tmp_path_factory.mktemp("toy-artifacts"))
