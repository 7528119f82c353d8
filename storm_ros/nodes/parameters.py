"""Map settings dataclasses (storm_ros.settings) one-to-one onto ROS parameters."""

import dataclasses

from rcl_interfaces.msg import (
    FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult)
from rclpy.node import Node
from rclpy.parameter import Parameter

from storm_ros.settings import (
    field_type, leaf_fields, leaf_values, nested, settings_from_mapping, updated)

_ROS_TYPES = {
    (bool, False): Parameter.Type.BOOL, (int, False): Parameter.Type.INTEGER,
    (float, False): Parameter.Type.DOUBLE, (str, False): Parameter.Type.STRING,
    (bool, True): Parameter.Type.BOOL_ARRAY, (int, True): Parameter.Type.INTEGER_ARRAY,
    (float, True): Parameter.Type.DOUBLE_ARRAY, (str, True): Parameter.Type.STRING_ARRAY,
}


def descriptor(cls, field: dataclasses.Field, name: str) -> ParameterDescriptor:
    """Build the ParameterDescriptor of a settings field, with a range where ROS has one."""
    meta = field.metadata
    base, is_list = field_type(cls, field)
    text = meta['description']
    if meta['choices']:
        text += f" (one of: {', '.join(map(str, meta['choices']))})"
    result = ParameterDescriptor(name=name, description=text, read_only=meta['read_only'],
                                 type=_ROS_TYPES[(base, is_list)].value)
    bounded = meta['low'] is not None and meta['high'] is not None
    if bounded and not is_list and base is float:
        result.floating_point_range = [FloatingPointRange(
            from_value=float(meta['low']), to_value=float(meta['high']), step=0.0)]
    elif bounded and not is_list and base is int:
        result.integer_range = [IntegerRange(
            from_value=int(meta['low']), to_value=int(meta['high']), step=1)]
    elif bounded and is_list:
        result.additional_constraints = f'every element in [{meta["low"]}, {meta["high"]}]'
    return result


class SettingsParameters:
    """
    Declares a settings dataclass as parameters and keeps the live, validated value.

    ``current`` always holds the last good settings. A ``ros2 param set`` that fails
    validation is refused with the reason, and ``current`` stays. ``on_change`` is
    called with the new settings after every accepted change. ``validate``, if
    given, checks what the dataclass alone cannot (e.g. against the robot model):
    it raises ValueError to refuse the start-up values or a change.
    """

    def __init__(self, node: Node, defaults, prefix: str = '', on_change=None, validate=None):
        self._node = node
        self._cls = type(defaults)
        # ROS parameter name -> dotted settings name (storm_ros.settings.leaf_fields).
        self._names = {}
        self.on_change = on_change
        self.validate = validate
        defaults_by_name = leaf_values(defaults)
        values = {}
        for name, owner, field in leaf_fields(self._cls):
            parameter = prefix + name
            self._names[parameter] = name
            param = node.declare_parameter(parameter, defaults_by_name[name],
                                           descriptor(owner, field, parameter))
            values[name] = param.value
        self.current = settings_from_mapping(self._cls, nested(values),
                                             f'{node.get_name()} parameters')
        if validate is not None:
            validate(self.current)
        node.add_on_set_parameters_callback(self._on_set)

    def _on_set(self, params: list[Parameter]) -> SetParametersResult:
        changes = {self._names[p.name]: p.value for p in params if p.name in self._names}
        if not changes:
            return SetParametersResult(successful=True)
        try:
            candidate = updated(self.current, changes)
            if self.validate is not None:
                self.validate(candidate)
        except ValueError as exc:
            self._node.get_logger().error(f'parameter change refused: {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        self.current = candidate
        if self.on_change is not None:
            self.on_change(candidate)
        return SetParametersResult(successful=True)
