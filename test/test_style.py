"""ament flake8 and pep257 checks over the package, tests and setup.py."""

from pathlib import Path

from ament_flake8.main import main_with_errors as flake8_main
from ament_pep257.main import main as pep257_main
import pytest

ROOT = Path(__file__).resolve().parent.parent
PATHS = [str(ROOT / 'storm_ros'), str(ROOT / 'test'), str(ROOT / 'setup.py')]


@pytest.mark.linter
@pytest.mark.flake8
def test_flake8():
    code, errors = flake8_main(argv=PATHS)
    assert code == 0, f'{len(errors)} flake8 errors:\n' + '\n'.join(errors)


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    assert pep257_main(argv=PATHS) == 0, 'pep257 errors (see output)'
