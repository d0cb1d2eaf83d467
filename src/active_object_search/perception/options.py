"""Options of the perception components from the YAML files plus a node's private
parameters (ROS-free: the node passes its private parameters in as a dict)."""
from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Optional, Type, TypeVar

from active_object_search.core.params import ParameterError, from_dict, load_yaml

T = TypeVar("T")


def options_from(cls: Type[T], yaml_path: str, section: str,
                 overrides: Optional[Mapping[str, Any]] = None) -> T:
    """Options ``cls`` from a YAML file's section, with a node's private parameters of
    the same names on top (other private names are left to the node)."""
    data = load_yaml(yaml_path).get(section) or {}
    if not isinstance(data, Mapping):
        raise ParameterError("%s: section %s must be a mapping, got %r"
                             % (yaml_path, section, data))
    data = dict(data)
    names = {f.name for f in dataclasses.fields(cls)}
    data.update({k: v for k, v in (overrides or {}).items() if k in names})
    return from_dict(cls, data, prefix="%s[%s]" % (cls.__name__, section))
