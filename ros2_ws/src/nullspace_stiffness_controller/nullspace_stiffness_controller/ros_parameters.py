"""rclpy glue for controller_params: declare every ParamSpec with a descriptor, read them back.

Descriptors carry the description with its unit, the read-only flag and, for scalars, a
FloatingPointRange (rclpy then refuses out-of-range values itself; controller_params.check_value
applies the same ranges to number lists and to choices).
"""
from __future__ import annotations

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType)
from rclpy.node import Node

from .controller_params import SPECS, ParamSpec

_TYPES = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
          float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}
_ARRAY_TYPES = {float: ParameterType.PARAMETER_DOUBLE_ARRAY,
                str: ParameterType.PARAMETER_STRING_ARRAY}


def descriptor(spec: ParamSpec) -> ParameterDescriptor:
    d = ParameterDescriptor(name=spec.name, description=spec.full_description,
                            read_only=spec.read_only)
    if isinstance(spec.default, list):
        d.type = _ARRAY_TYPES[type(spec.default[0])]
    else:
        d.type = _TYPES[type(spec.default)]
    if d.type == ParameterType.PARAMETER_DOUBLE and spec.low is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.low),
                                                     to_value=float(spec.high), step=0.0)]
    if d.type == ParameterType.PARAMETER_INTEGER and spec.low is not None:
        d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    if spec.choices:
        d.additional_constraints = f"one of {list(spec.choices)}"
    return d


def declare_all(node: Node) -> dict[str, object]:
    """Declare every parameter of the controller; returns {name: value} as read back."""
    for spec in SPECS:
        node.declare_parameter(spec.name, spec.default, descriptor(spec))
    return {spec.name: node.get_parameter(spec.name).value for spec in SPECS}
