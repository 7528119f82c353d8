"""The package builds as a ROS workspace would (colcon), installing executables and data."""

from importlib import metadata
import os
from pathlib import Path
import shutil
import subprocess
import sys

ROOT = Path(__file__).resolve().parent.parent
SKIP = shutil.ignore_patterns('.venv', '.git', 'build', 'install', 'log', '__pycache__',
                              '*.egg-info', '.pytest_cache', 'runs')


def colcon(workspace: Path, *args: str) -> subprocess.CompletedProcess:
    bin_dir = Path(sys.executable).parent
    env = dict(os.environ, PATH=f'{bin_dir}{os.pathsep}{os.environ["PATH"]}')
    return subprocess.run([str(bin_dir / 'colcon'), *args], cwd=workspace, env=env,
                          capture_output=True, text=True, timeout=600)


def test_colcon_builds_an_ament_python_package(tmp_path):
    shutil.copytree(ROOT, tmp_path / 'src' / 'storm_ros', ignore=SKIP)
    listed = colcon(tmp_path, 'list')
    assert listed.returncode == 0, listed.stderr
    assert 'storm_ros' in listed.stdout and '(ros.ament_python)' in listed.stdout, listed.stdout

    built = colcon(tmp_path, 'build', '--base-paths', 'src')
    assert built.returncode == 0, built.stdout + built.stderr

    prefix = tmp_path / 'install' / 'storm_ros'
    declared = [ep.name for ep in metadata.distribution('storm_ros').entry_points
                if ep.group == 'console_scripts']
    for name in declared:
        executable = prefix / 'lib' / 'storm_ros' / name
        assert executable.is_file() and os.access(executable, os.X_OK), name

    share = prefix / 'share' / 'storm_ros'
    assert (share / 'package.xml').is_file()
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' /
            'storm_ros').is_file()
    for folder in ('urdf', 'config'):
        expected = sorted(p.relative_to(ROOT) for p in (ROOT / folder).rglob('*') if p.is_file())
        installed = sorted(p.relative_to(share) for p in (share / folder).rglob('*')
                           if p.is_file())
        assert installed == expected, folder

    # The installed package finds its data through the ament index, not the checkout.
    site = next((prefix / 'lib').glob('python*/site-packages'))
    env = dict(os.environ, AMENT_PREFIX_PATH=str(prefix), PYTHONPATH=str(site))
    script = 'import storm_ros.data as d; print(d.data_path("urdf/panda.urdf"))'
    found = subprocess.run(
        [sys.executable, '-c', script],
        env=env, capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert found.returncode == 0, found.stderr
    assert Path(found.stdout.strip()) == share / 'urdf' / 'panda.urdf'
