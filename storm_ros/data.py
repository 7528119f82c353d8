"""
Locate the package's data files (URDF, config, trained weights) at run time.

The same relative path (for example ``urdf/panda.urdf``) resolves whether the
package was built with colcon, installed with pip, or installed editable from a
checkout:

1. the ament index (a colcon/ROS workspace that has been sourced);
2. the source checkout this module lives in (editable install, tests);
3. the ``share/storm_ros`` files recorded in the installed distribution.
"""

from importlib import metadata
from pathlib import Path

import yaml

PACKAGE_NAME = 'storm_ros'


class DataFileError(FileNotFoundError):
    """A data file of the package could not be found."""


def _ament_share() -> Path | None:
    try:
        from ament_index_python.packages import (
            get_package_share_directory, PackageNotFoundError)
    except ImportError:
        return None
    try:
        return Path(get_package_share_directory(PACKAGE_NAME))  # OSError: no AMENT_PREFIX_PATH
    except (PackageNotFoundError, LookupError, OSError, ValueError):
        return None


def _source_share() -> Path | None:
    root = Path(__file__).resolve().parent.parent
    return root if (root / 'package.xml').is_file() else None


def _distribution_share() -> Path | None:
    try:
        dist = metadata.distribution(PACKAGE_NAME)
    except metadata.PackageNotFoundError:
        return None
    marker = f'share/{PACKAGE_NAME}/package.xml'
    for file in dist.files or ():
        if file.as_posix().endswith(marker):
            return Path(dist.locate_file(file)).resolve().parent
    return None


def share_directories() -> list[Path]:
    """Candidate share directories, most specific first."""
    found = (_ament_share(), _source_share(), _distribution_share())
    return [path for path in found if path is not None]


def data_path(relative: str) -> Path:
    """
    Absolute path of a package data file given relative to the share directory.

    Raises DataFileError naming every place that was searched.
    """
    candidates = share_directories()
    for share in candidates:
        path = share / relative
        if path.exists():
            return path
    searched = ', '.join(str(share) for share in candidates) or 'no share directory found'
    raise DataFileError(f'{PACKAGE_NAME} data file {relative!r} not found (searched: {searched})')


def load_yaml(relative: str):
    """Read a YAML data file of the package (path relative to the share directory)."""
    with open(data_path(relative)) as stream:
        return yaml.safe_load(stream)
