"""Build script of the storm_ros ament_python package."""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = 'storm_ros'
NODES = {
    'bag_recorder': 'storm_ros.nodes.bag_recorder:main',
    'joint_state_filter': 'storm_ros.nodes.joint_state_filter:main',
    'mppi_planner': 'storm_ros.nodes.mppi_planner:main',
    'pointcloud_filter': 'storm_ros.nodes.pointcloud_filter:main',
    'torque_controller': 'storm_ros.nodes.torque_controller:main',
}


def share_files(folder):
    """data_files entries installing every file under ``folder`` into share/storm_ros."""
    groups = {}
    for path in sorted(Path(folder).rglob('*')):
        if path.is_file():
            groups.setdefault(str(Path('share', PACKAGE, path.parent)), []).append(str(path))
    return list(groups.items())


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        *share_files('config'),
        *share_files('urdf'),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='storm_ros maintainers',
    maintainer_email='maintainers@storm-ros.org',
    description='STORM MPPI joint-space MPC for the Franka Panda as ROS 2 nodes',
    license='Apache-2.0',
    entry_points={'console_scripts': [f'{name} = {target}' for name, target in NODES.items()]},
)
