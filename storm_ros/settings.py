"""
Typed settings of the core objects, with the metadata that ROS parameters need.

A settings class is a frozen dataclass whose fields are declared with
``setting(...)``: type (from the annotation), description, range, read-only.
A field whose type is itself a settings class is a section: its fields are
named ``<section>.<field>`` (nested mappings in YAML, dotted ROS parameters).
The *values* live in one place, the node's parameter file under ``config/``
(``<node>: ros__parameters: {...}``); ``load_settings`` reads them. The nodes map
fields one-to-one onto ROS parameters (storm_ros.nodes.parameters), so the
YAML, the dataclass and ``ros2 param`` never disagree.
"""

import dataclasses
import math
from pathlib import Path
import typing

from storm_ros.data import data_path
import yaml

SCALAR_TYPES = (bool, int, float, str)


def setting(description: str, low: float | None = None, high: float | None = None,
            choices: tuple | None = None, read_only: bool = False,
            group: str | None = None) -> dataclasses.Field:
    """
    Declare a settings field (no default: values come from the parameter file).

    low/high bound numbers (and every element of numeric lists), inclusive;
    choices restricts strings; read_only settings cannot change after start-up;
    group names the fields a core object builds one part from (``settings_group``).
    """
    return dataclasses.field(metadata={
        'description': description, 'low': low, 'high': high, 'choices': choices,
        'read_only': read_only, 'group': group})


def leaf_fields(cls, prefix: str = ''):
    """Yield (dotted name, owning class, field) of every setting of ``cls``, sections opened."""
    hints = typing.get_type_hints(cls)
    for field in dataclasses.fields(cls):
        if dataclasses.is_dataclass(hints[field.name]):
            yield from leaf_fields(hints[field.name], f'{prefix}{field.name}.')
        else:
            yield prefix + field.name, cls, field


def leaf_values(instance) -> dict:
    """Return {dotted name: value} of every setting of a settings instance."""
    return _flatten(dataclasses.asdict(instance))


def nested(values: dict) -> dict:
    """Turn {dotted name: value} into nested mappings, one level per dot."""
    mapping = {}
    for name, value in values.items():
        *sections, last = name.split('.')
        node = mapping
        for section in sections:
            node = node.setdefault(section, {})
        node[last] = value
    return mapping


def settings_group(instance, group: str) -> dict:
    """Return {name: value} of the fields of a settings instance declared in ``group``."""
    return {field.name: getattr(instance, field.name) for field in dataclasses.fields(instance)
            if field.metadata.get('group') == group}


def changed_read_only(old, new) -> list[str]:
    """Return the names of the read-only fields whose values differ between two instances."""
    old_values, new_values = leaf_values(old), leaf_values(new)
    return [name for name, _, field in leaf_fields(type(old)) if field.metadata['read_only']
            and old_values[name] != new_values[name]]


def field_type(cls, field: dataclasses.Field):
    """Return (base type, is_list) of a settings field, e.g. (float, True) for list[float]."""
    annotation = typing.get_type_hints(cls)[field.name]
    if typing.get_origin(annotation) is list:
        return typing.get_args(annotation)[0], True
    return annotation, False


def _coerce(cls, field, value, name: str):
    base, is_list = field_type(cls, field)
    if is_list and (isinstance(value, (str, bytes)) or not hasattr(value, '__iter__')):
        raise ValueError(f'{name} must be a list of {base.__name__}')
    values = list(value) if is_list else [value]
    out = []
    for item in values:
        if hasattr(item, 'item'):  # numpy scalars
            item = item.item()
        if base is float and isinstance(item, (int, float)) and not isinstance(item, bool):
            item = float(item)
        if not isinstance(item, base) or (base is int and isinstance(item, bool)):
            raise ValueError(f'{name} must be {base.__name__}, got {item!r}')
        out.append(item)
    return out if is_list else out[0]


def check_field(cls, field: dataclasses.Field, value, name: str):
    """Coerce and range-check one value; raise ValueError naming the setting (``name``)."""
    value = _coerce(cls, field, value, name)
    meta = field.metadata
    items = value if isinstance(value, list) else [value]
    for item in items:
        if isinstance(item, float) and not math.isfinite(item):
            raise ValueError(f'{name} must be finite, got {item}')
        if meta['low'] is not None and item < meta['low']:
            raise ValueError(f'{name} must be >= {meta["low"]}, got {item}')
        if meta['high'] is not None and item > meta['high']:
            raise ValueError(f'{name} must be <= {meta["high"]}, got {item}')
        if meta['choices'] is not None and item not in meta['choices']:
            raise ValueError(f'{name} must be one of {meta["choices"]}, got {item!r}')
    return value


def settings_from_mapping(cls, mapping: dict, source: str = 'settings', prefix: str = ''):
    """
    Build and validate ``cls`` from a mapping; every field must be present, no extras.

    A section's value is a nested mapping; ``prefix`` names the section being built.
    """
    fields = {field.name: field for field in dataclasses.fields(cls)}
    missing = sorted(prefix + name for name in set(fields) - set(mapping))
    extra = sorted(prefix + name for name in set(mapping) - set(fields))
    if missing or extra:
        raise ValueError(f'{source}: missing {missing}, unknown {extra}')
    hints = typing.get_type_hints(cls)
    values = {}
    for name, field in fields.items():
        if not dataclasses.is_dataclass(hints[name]):
            values[name] = check_field(cls, field, mapping[name], prefix + name)
        elif isinstance(mapping[name], dict):
            values[name] = settings_from_mapping(hints[name], mapping[name], source,
                                                 f'{prefix}{name}.')
        else:
            raise ValueError(f'{source}: {prefix}{name} must be a mapping of settings')
    instance = cls(**values)
    check = getattr(instance, 'check', None)
    if check is not None:
        check()
    return instance


def updated(instance, changes: dict, start_up: bool = False):
    """
    Return a copy of a settings instance with ``changes`` {dotted name: value} applied.

    Read-only settings may change only with ``start_up`` (settings for a new object).
    """
    fields = {name: field for name, _, field in leaf_fields(type(instance))}
    unknown = sorted(set(changes) - set(fields))
    if unknown:
        raise ValueError(f'unknown settings {unknown}')
    for name in changes:
        if fields[name].metadata['read_only'] and not start_up:
            raise ValueError(f'{name} is read-only')
    values = leaf_values(instance)
    values.update(changes)
    return settings_from_mapping(type(instance), nested(values))


def parameter_file_values(relative_path: str, node_name: str) -> dict:
    """Read the ``ros__parameters`` of ``node_name`` from a package parameter file."""
    path = Path(data_path(relative_path))
    with open(path) as stream:
        content = yaml.safe_load(stream) or {}
    try:
        return _flatten(content[node_name]['ros__parameters'])
    except (KeyError, TypeError) as exc:
        raise ValueError(f'{path} has no {node_name}: ros__parameters section') from exc


def _flatten(mapping: dict, prefix: str = '') -> dict:
    """Nested parameter dicts to dotted names, as ROS reads parameter files."""
    flat = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f'{prefix}{key}.'))
        else:
            flat[f'{prefix}{key}'] = value
    return flat


def load_settings(cls, relative_path: str, node_name: str, prefix: str = ''):
    """Build settings ``cls`` from a package parameter file (fields named ``prefix + name``)."""
    values = parameter_file_values(relative_path, node_name)
    mapping = {name: values[prefix + name] for name, _, _ in leaf_fields(cls)
               if prefix + name in values}
    return settings_from_mapping(cls, nested(mapping), f'{relative_path} [{node_name}]')
