"""
The layers of the package, checked on its source.

The ROS-free core imports neither rclpy nor ROS messages, the nodes or the
tooling; no module name is used twice.
"""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / 'storm_ros'
CORE_PACKAGES = ('bag', 'collision', 'control', 'estimation', 'mpc', 'perception', 'robot',
                 'sim', 'world')
CORE_MODULES = ('camera_settings', 'cpu_affinity', 'data', 'gc_freeze', 'runtime', 'settings',
                'status_keys', 'topics')
"""The core: unit-tested without ROS; what the nodes and the tooling build on."""
TOOLING = ('storm_ros.tooling',)
ROS = ('rclpy', 'rosidl_runtime_py', 'builtin_interfaces', 'diagnostic_msgs', 'geometry_msgs',
       'rcl_interfaces', 'rosgraph_msgs', 'sensor_msgs', 'std_msgs', 'std_srvs',
       'trajectory_msgs', 'visualization_msgs', 'storm_ros.nodes')


def core_files() -> list[Path]:
    files = [PACKAGE / f'{name}.py' for name in CORE_MODULES]
    for package in CORE_PACKAGES:
        files += sorted((PACKAGE / package).rglob('*.py'))
    return files


def imported(path: Path) -> set[str]:
    """Return every module an ``import`` or ``from ... import`` in the file names."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def within(module: str, roots) -> bool:
    return any(module == root or module.startswith(root + '.') for root in roots)


def test_every_module_is_core_nodes_or_tooling():
    """A new module must be placed: otherwise the check below would skip it."""
    core = set(core_files())
    unplaced = []
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = path.relative_to(PACKAGE).with_suffix('').parts
        module = '.'.join(('storm_ros', *parts))
        if (path not in core and parts[-1] != '__init__'
                and not within(module, TOOLING + ('storm_ros.nodes',))):
            unplaced.append(module)
    assert not unplaced, unplaced


def test_the_core_imports_no_ros_and_no_tooling():
    wrong = {f'{path.relative_to(PACKAGE)}: {module}'
             for path in core_files() for module in imported(path)
             if within(module, ROS) or within(module, TOOLING)}
    assert not wrong, sorted(wrong)


def test_no_two_modules_share_a_name():
    """
    A module's name says which one it is, in a traceback or a grep.

    Exempt: package files, and benchmarks named after their ``scripts/bench``
    subcommand (which says what they measure).
    """
    exempt = ('__init__', '__main__')
    owners = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = path.relative_to(PACKAGE).parts
        if path.stem not in exempt and parts[:2] != ('tooling', 'bench'):
            owners.setdefault(path.stem, []).append('/'.join(parts))
    assert not {name: paths for name, paths in owners.items() if len(paths) > 1}
