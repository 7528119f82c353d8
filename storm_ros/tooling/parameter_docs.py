"""
Generate the README's parameter tables from the settings declarations.

Each node's parameters are the fields of its settings dataclasses; their
defaults are read from the node's parameter file. ``python -m
storm_ros.tooling.parameter_docs --write README.md`` rewrites the tables between the
``<!-- parameters:<node> -->`` and ``<!-- /parameters:<node> -->`` markers;
test_parameter_docs.py fails when the README is out of date.
"""

import argparse
import importlib
from pathlib import Path
import re

from storm_ros.settings import field_type, leaf_fields, parameter_file_values

CAMERA = ('storm_ros.camera_settings:CameraSettings', 'camera.', 'config/camera.yaml', '/**')

# node -> [(settings class, parameter prefix, parameter file, section in the file)]
NODES = {
    'mppi_planner': [
        ('storm_ros.nodes.mppi_planner:PlannerNodeSettings', '', 'config/planner.yaml',
         'mppi_planner'),
        ('storm_ros.mpc.mppi_settings:MPPISettings', '', 'config/planner.yaml', 'mppi_planner'),
        ('storm_ros.mpc.mppi_settings:CollisionSettings', '', 'config/planner.yaml',
         'mppi_planner')],
    'torque_controller': [
        ('storm_ros.nodes.torque_controller:TorqueControllerSettings', '',
         'config/torque_controller.yaml', 'torque_controller'),
        ('storm_ros.control.torque_law:ControllerSettings', 'controller.',
         'config/torque_controller.yaml', 'torque_controller'),
        ('storm_ros.sim.simulator:SimulatorSettings', 'sim.', 'config/torque_controller.yaml',
         'torque_controller'),
        ('storm_ros.sim.depth_camera:DepthNoiseSettings', 'depth.',
         'config/torque_controller.yaml', 'torque_controller'),
        CAMERA],
    'joint_state_filter': [
        ('storm_ros.estimation.predictive_ema:JointStateFilterSettings', '',
         'config/joint_state_filter.yaml', 'joint_state_filter')],
    'pointcloud_filter': [
        ('storm_ros.perception.cloud_filter:PointCloudFilterSettings', '',
         'config/pointcloud_filter.yaml', 'pointcloud_filter'),
        CAMERA],
    'bag_recorder': [
        ('storm_ros.nodes.bag_recorder:BagRecorderSettings', '', 'config/bag_recorder.yaml',
         'bag_recorder')],
}


def _load_class(path: str):
    module, name = path.split(':')
    return getattr(importlib.import_module(module), name)


def _format(value) -> str:
    if isinstance(value, list):
        return '[' + ', '.join(_format(v) for v in value) + ']'
    if isinstance(value, bool):
        return str(value).lower()
    return f'{value:g}' if isinstance(value, float) else str(value)


def parameter_table(node: str) -> str:
    """Return the markdown table of one node's parameters."""
    rows = ['| parameter | type | default | range | description |',
            '|---|---|---|---|---|']
    for class_path, prefix, file, section in NODES[node]:
        cls = _load_class(class_path)
        values = parameter_file_values(file, section)
        for name, owner, field in leaf_fields(cls, prefix):
            meta = field.metadata
            base, is_list = field_type(owner, field)
            kind = f'{base.__name__}[]' if is_list else base.__name__
            if meta['choices']:
                bounds = ', '.join(meta['choices'])
            elif meta['low'] is not None:
                bounds = f'{_format(meta["low"])} .. {_format(meta["high"])}'
            else:
                bounds = ''
            description = meta['description'] + (' (read-only)' if meta['read_only'] else '')
            rows.append(f'| `{name}` | {kind} | {_format(values.get(name))} | {bounds} | '
                        f'{description} |')
    return '\n'.join(rows)


def _pattern(node: str):
    return re.compile(rf'(<!-- parameters:{node} -->\n).*?(\n<!-- /parameters:{node} -->)',
                      re.DOTALL)


def render(text: str) -> str:
    """Return ``text`` with every marked parameter table regenerated."""
    for node in NODES:
        text = _pattern(node).sub(lambda m: m.group(1) + parameter_table(node) + m.group(2),
                                  text)
    return text


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--write', type=Path, help='README to update in place')
    args = parser.parse_args(argv)
    if args.write:
        args.write.write_text(render(args.write.read_text()))
    else:
        for node in NODES:
            print(f'### {node}\n\n{parameter_table(node)}\n')


if __name__ == '__main__':
    main()
