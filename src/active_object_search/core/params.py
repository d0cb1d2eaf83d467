"""Typed, range-checked options filled from YAML (Cartographer's ``*Options`` pattern).

Each component declares one frozen dataclass whose fields carry their unit, valid range
and thesis section in ``field(metadata=...)``, built with :func:`param`::

    @dataclasses.dataclass(frozen=True)
    class GatingOptions:
        min_translation: float = param(0.3, "m", lo=0.0, section="6.4")

:func:`from_dict` builds an instance from a mapping (a YAML section or a rosparam
namespace), rejecting unknown keys, wrong types and out-of-range values with a message
that names the field, what was expected and what arrived. Cores receive the instance;
nothing below a node reads rosparam or files.
"""
from __future__ import annotations

import dataclasses
import math
import typing
from typing import Any, Dict, Mapping, Optional, Type, TypeVar

import yaml

T = TypeVar("T")


class ParameterError(ValueError):
    """A parameter file or mapping that does not fit its options type."""


def param(default: Any, unit: str = "", *, lo: Optional[float] = None,
          hi: Optional[float] = None, lo_open: bool = False, hi_open: bool = False,
          section: str = "", doc: str = "") -> Any:
    """A dataclass field with a default, a unit, an optional [lo, hi] range and the
    thesis section that gives the value ("" when the value is this package's choice)."""
    meta = {"unit": unit, "lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open,
            "section": section, "doc": doc}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: typing.cast(Any, default).copy(),
                                 metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _check_range(cls_name: str, f: dataclasses.Field, value: Any) -> None:
    meta = f.metadata
    values = value if isinstance(value, (list, tuple)) else [value]
    for v in values:
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            continue
        if isinstance(v, float) and math.isnan(v):
            raise ParameterError("%s.%s: NaN is not a valid value" % (cls_name, f.name))
        lo, hi = meta.get("lo"), meta.get("hi")
        if lo is not None and (v < lo or (meta.get("lo_open") and v == lo)):
            raise ParameterError("%s.%s: expected %s %s, got %r" % (
                cls_name, f.name, ">" if meta.get("lo_open") else ">=", lo, v))
        if hi is not None and (v > hi or (meta.get("hi_open") and v == hi)):
            raise ParameterError("%s.%s: expected %s %s, got %r" % (
                cls_name, f.name, "<" if meta.get("hi_open") else "<=", hi, v))


def _coerce(cls_name: str, f: dataclasses.Field, hint: Any, value: Any) -> Any:
    origin = typing.get_origin(hint)
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError("%s.%s: expected a number, got %r"
                                 % (cls_name, f.name, value))
        try:
            return float(value)
        except OverflowError:          # an integer beyond the float range (10 ** 400)
            raise ParameterError("%s.%s: %d is too large for a number"
                                 % (cls_name, f.name, value)) from None
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError("%s.%s: expected an integer, got %r"
                                 % (cls_name, f.name, value))
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise ParameterError("%s.%s: expected true or false, got %r"
                                 % (cls_name, f.name, value))
        return value
    if hint is str:
        if not isinstance(value, str):
            raise ParameterError("%s.%s: expected a string, got %r"
                                 % (cls_name, f.name, value))
        return value
    if origin in (list, tuple, typing.List, typing.Tuple):
        if not isinstance(value, (list, tuple)):
            raise ParameterError("%s.%s: expected a list, got %r"
                                 % (cls_name, f.name, value))
        args = typing.get_args(hint)
        item = args[0] if args else Any
        out = [_coerce(cls_name, f, item, v) if item in (float, int, bool, str) else v
               for v in value]
        return tuple(out) if origin in (tuple, typing.Tuple) else out
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, Mapping):
            raise ParameterError("%s.%s: expected a mapping, got %r"
                                 % (cls_name, f.name, value))
        return from_dict(hint, value, prefix="%s.%s" % (cls_name, f.name))
    return value


def from_dict(cls: Type[T], values: Optional[Mapping[str, Any]], *, prefix: str = "",
              allow_unknown: bool = False) -> T:
    """Build options ``cls`` from ``values``; missing keys keep their defaults."""
    name = prefix or cls.__name__
    if values is not None and not isinstance(values, Mapping):
        raise ParameterError("%s: expected a mapping of parameters, got %r"
                             % (name, values))
    values = dict(values or {})
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(map(str, set(values) - set(fields)))   # YAML keys can be 1, null ...
    if unknown and not allow_unknown:
        raise ParameterError("%s: unknown parameter(s) %s; known: %s"
                             % (name, ", ".join(unknown), ", ".join(sorted(fields))))
    kwargs: Dict[str, Any] = {}
    for key, f in fields.items():
        if key in values:
            kwargs[key] = _coerce(name, f, hints[key], values[key])
    obj = cls(**kwargs)
    for f in dataclasses.fields(cls):
        _check_range(name, f, getattr(obj, f.name))
    return obj


def load_yaml(path: str) -> Dict[str, Any]:
    """A YAML file as a dict, with a clear error when it is not a mapping."""
    try:
        with open(path, encoding="utf-8") as handle:
            data = yaml.safe_load(handle)
    except OSError as err:
        raise ParameterError("cannot read parameter file %s: %s" % (path, err)) from err
    except yaml.YAMLError as err:
        raise ParameterError("parameter file %s is not valid YAML: %s" % (path, err)) from err
    except UnicodeDecodeError as err:
        raise ParameterError("parameter file %s is not UTF-8 text: %s" % (path, err)) from err
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParameterError("parameter file %s: expected a mapping at the top level, "
                             "got %s" % (path, type(data).__name__))
    return data


def load_options(cls: Type[T], path: str, section: Optional[str] = None) -> T:
    """Options ``cls`` from YAML file ``path`` (optionally its top-level ``section``)."""
    data = load_yaml(path)
    if section is not None:
        if section not in data:
            raise ParameterError("parameter file %s has no section %r (sections: %s)"
                                 % (path, section, ", ".join(sorted(map(str, data)))))
        data = data[section]
    return from_dict(cls, data, prefix="%s[%s]" % (cls.__name__, section or path))


def to_dict(options: Any) -> Dict[str, Any]:
    """Plain dict of an options instance (for logging and rosparam)."""
    return dataclasses.asdict(options)


def markdown_table(cls: Type[Any]) -> str:
    """A Markdown table of an options class: name, default, unit, range, section, note
    (used to generate docs/parameters.md)."""
    lines = ["| parameter | default | unit | range | thesis | note |",
             "| --- | --- | --- | --- | --- | --- |"]
    for f in dataclasses.fields(cls):
        m = f.metadata
        lo, hi = m.get("lo"), m.get("hi")
        rng = ""
        if lo is not None or hi is not None:
            rng = "%s%s, %s%s" % ("(" if m.get("lo_open") else "[",
                                  "-inf" if lo is None else lo,
                                  "inf" if hi is None else hi,
                                  ")" if m.get("hi_open") else "]")
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        lines.append("| `%s` | %s | %s | %s | %s | %s |" % (
            f.name, default, m.get("unit", ""), rng, m.get("section", ""), m.get("doc", "")))
    return "\n".join(lines)
