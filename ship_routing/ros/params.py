# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Declaring node parameters with descriptors, and checking them when set (SPEC §6).

Each parameter is one :class:`Spec`: name, default, description, optional
numeric range, choices and read-only flag.  :func:`declare` declares a list
of them on a node; :func:`refusal` returns the reason a new value breaks a
spec's choices (ranges and read-only are enforced by rclpy itself).
"""

import dataclasses

from rcl_interfaces.msg import FloatingPointRange
from rcl_interfaces.msg import IntegerRange
from rcl_interfaces.msg import ParameterDescriptor


@dataclasses.dataclass(frozen=True)
class Spec:
    """One parameter: ``lo``/``hi`` give a range; ``choices`` the allowed strings."""

    name: str
    default: object
    description: str
    lo: float = None
    hi: float = None
    choices: tuple = ()
    read_only: bool = False

    def descriptor(self):
        """Return the ParameterDescriptor (description, range, read-only)."""
        text = self.description
        if self.choices:
            text += ' One of: ' + ', '.join(self.choices) + '.'
        desc = ParameterDescriptor(name=self.name, description=text, read_only=self.read_only)
        if self.choices:
            desc.additional_constraints = 'one of ' + ', '.join(self.choices)
        if self.lo is not None:
            if isinstance(self.default, bool) or not isinstance(self.default, (int, float)):
                raise ValueError(f'{self.name}: a range needs a numeric default, '
                                 f'got {self.default!r}')
            if isinstance(self.default, int):
                desc.integer_range = [IntegerRange(from_value=int(self.lo),
                                                   to_value=int(self.hi), step=1)]
            else:
                desc.floating_point_range = [FloatingPointRange(
                    from_value=float(self.lo), to_value=float(self.hi), step=0.0)]
        return desc


def declare(node, specs):
    """Declare every :class:`Spec` on ``node``; return a dict name -> spec."""
    for spec in specs:
        node.declare_parameter(spec.name, spec.default, spec.descriptor())
    return {spec.name: spec for spec in specs}


def declare_checked(node, specs, check):
    """
    Declare ``specs`` on ``node``; return ``(specs by name, values)`` once ``check`` passes them.

    ``check(values)`` returns why the combination is refused ('' when it is
    fine); a refusal at start-up is a ValueError (the node does not start).
    """
    declared = declare(node, specs)
    current = values(node, declared)
    reason = check(current)
    if reason:
        raise ValueError(f'invalid parameters: {reason}')
    return declared, current


def refusal(spec, value):
    """Return why ``value`` breaks ``spec``'s choices, or '' when it is fine."""
    if spec.choices and value not in spec.choices:
        return f'{spec.name} must be one of {list(spec.choices)}, got {value!r}'
    return ''


def values(node, specs):
    """Return a dict name -> current value of the declared ``specs``."""
    return {name: node.get_parameter(name).value for name in specs}
