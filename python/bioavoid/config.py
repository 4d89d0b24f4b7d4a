"""Typed configs with their defaults in one place, as TOML recipes and as CLI options.

A system's ``Config`` is a frozen dataclass whose fields are declared with
:func:`option`: the field's default, its help text and, where it has them, its
choices and metavar. From that one declaration come

- the TOML recipe: :func:`load_config` reads a system's table (``[hexapod]``) of a
  TOML file, :func:`dump_config` writes one back (``None`` is left out: TOML has no
  null, and every field that may be ``None`` defaults to it);
- the command line: :func:`add_options` adds ``--field-name`` for each field (a
  boolean that defaults to true becomes ``--no-field-name``), :func:`apply_options`
  takes the options the user gave over a config.

Precedence: a field's default < the recipe file < an option on the command line.
A bad value raises :class:`~bioavoid.errors.ConfigError` naming the field (and the
file), never a guess: unknown keys, a string where a number belongs, an int where a
float belongs is converted (1 → 1.0), nothing else is.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from bioavoid.errors import ConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "add_options",
    "apply_options",
    "config_from_mapping",
    "config_to_mapping",
    "dump_config",
    "load_config",
    "option",
    "option_name",
    "subconfig",
]

C = TypeVar("C")


def option(
    default: Any,
    help: str,
    *,
    choices: Sequence[Any] | None = None,
    metavar: str | None = None,
    cli: bool = True,
) -> Any:
    """A config field with its default and help text (``cli=False``: recipe only)."""
    meta: dict[str, Any] = {
        "help": help,
        "choices": tuple(choices) if choices else None,
        "metavar": metavar,
    }
    meta["cli"] = cli
    if isinstance(default, list | dict | set):
        raise TypeError("option: a mutable default must be a tuple")
    return dataclasses.field(default=default, metadata=meta)


def subconfig(
    name: str,
    source: type,
    keep: Callable[[str], bool],
    *,
    module: str,
    doc: str,
    check: Callable[[Any], object],
    before: Sequence[tuple[str, Any, Any]] = (),
    after: Sequence[tuple[str, Any, Any]] = (),
) -> type:
    """A frozen config class of the fields of ``source`` that ``keep`` accepts (their
    defaults, help and choices), between the fields ``before`` and ``after`` (``(name,
    type, option(...))``), checked by ``check(self)`` after construction."""
    fields = [(f.name, f.type, dataclasses.field(default=f.default, metadata=f.metadata))
              for f in dataclasses.fields(source) if keep(f.name)]  # fmt: skip
    cls: type = dataclasses.make_dataclass(
        name, [*before, *fields, *after], frozen=True,
        namespace={"__post_init__": check, "__module__": module, "__doc__": doc},
    )  # fmt: skip
    return cls


def option_name(name: str) -> str:
    """The command-line spelling of field ``name``: ``crawl_m`` → ``--crawl-m``."""
    return "--" + name.replace("_", "-")


def _fields(cls: type) -> dict[str, dataclasses.Field[Any]]:
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"{cls!r}: expected a dataclass type")
    return {f.name: f for f in dataclasses.fields(cls)}


def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _base_types(hint: Any) -> tuple[tuple[Any, ...], bool, Any]:
    """(accepted base types, None allowed, element type for tuples)."""
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        nullable = type(None) in args
        rest = [a for a in args if a is not type(None)]
        if len(rest) != 1:
            raise TypeError(f"unsupported config type {hint!r}")
        base, _, elem = _base_types(rest[0])
        return base, nullable, elem
    if origin is tuple:
        return (tuple,), False, args[0] if args else Any
    return (hint,), False, None


def _convert(name: str, hint: Any, value: Any, source: str) -> Any:
    base, nullable, elem = _base_types(hint)
    if value is None:
        if nullable:
            return None
        raise ConfigError(name, "must not be empty", source)
    kind = base[0]
    if kind is tuple:
        if isinstance(value, str) or not isinstance(value, Sequence):
            raise ConfigError(name, f"expected a list, got {value!r}", source)
        return tuple(_convert(name, elem, v, source) for v in value)
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(name, f"expected true or false, got {value!r}", source)
        return value
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(name, f"expected an integer, got {value!r}", source)
        return int(value)
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(name, f"expected a number, got {value!r}", source)
        out = float(value)
        if math.isnan(out):
            raise ConfigError(name, "must not be NaN", source)
        return out
    if kind is str:
        if not isinstance(value, str):
            raise ConfigError(name, f"expected a string, got {value!r}", source)
        return value
    raise TypeError(f"unsupported config type {hint!r} for {name}")


def config_from_mapping(cls: type[C], values: Mapping[str, Any], source: str = "") -> C:
    """A ``cls`` from ``values`` (missing keys keep their defaults); ConfigError for an
    unknown key or a value of the wrong type, naming it (and ``source``)."""
    fields, hints = _fields(cls), _hints(cls)
    unknown = sorted(set(values) - set(fields))
    if unknown:
        raise ConfigError(unknown[0], f"unknown key (expected one of {sorted(fields)})", source)
    kwargs = {k: _convert(k, hints[k], v, source) for k, v in values.items()}
    try:
        return cls(**kwargs)
    except ConfigError as exc:
        if source and not exc.source:
            raise ConfigError(exc.field, exc.reason, source) from None
        raise


def config_to_mapping(config: Any) -> dict[str, Any]:
    """The config's fields as plain values (tuples as lists), ``None`` left out."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(config):
        v = getattr(config, f.name)
        if v is None:
            continue
        out[f.name] = list(v) if isinstance(v, tuple) else v
    return out


def load_config(cls: type[C], path: str | os.PathLike[str], table: str) -> C:
    """The ``[table]`` of the TOML file at ``path`` as a ``cls``; a file without that
    table gives the defaults. ConfigError for a missing or unreadable file."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError("config", f"{p}: no such file") from None
    except OSError as exc:
        raise ConfigError("config", f"{p}: cannot read ({exc.strerror or exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("config", f"{p}: not valid TOML ({exc})") from None
    section = data.get(table, {})
    if not isinstance(section, dict):
        raise ConfigError("config", f"{p}: [{table}] must be a table")
    return config_from_mapping(cls, section, f"{p} [{table}]")


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return f'"{escaped}"'
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} to TOML")


def dump_config(config: Any, table: str, path: str | os.PathLike[str] | None = None) -> str:
    """``config`` as the TOML text of one ``[table]`` (written to ``path`` if given)."""
    lines = [f"[{table}]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in config_to_mapping(config).items()]
    text = "\n".join(lines) + "\n"
    if path is not None:
        Path(path).write_text(text)
    return text


def add_options(
    parser: argparse._ActionsContainer,
    cls: type,
    dest_prefix: str = "",
    skip: Sequence[str] = (),
) -> list[str]:
    """One option per field of ``cls`` declared with ``cli=True`` and not in ``skip``;
    every option defaults to ``None`` (not given), so :func:`apply_options` knows what
    the user set. Returns the names of the fields added."""
    hints = _hints(cls)
    added: list[str] = []
    for f in _fields(cls).values():
        meta = f.metadata
        if not meta.get("cli", False) or f.name in skip:
            continue
        added.append(f.name)
        base, _, elem = _base_types(hints[f.name])
        dest = dest_prefix + f.name
        default = f.default
        shown = "none" if default is None else default
        text = (
            f"{meta['help']} (default {shown})" if not isinstance(default, bool) else meta["help"]
        )
        if base[0] is bool:
            flag = option_name(("no_" if default else "") + f.name)
            parser.add_argument(
                flag, dest=dest, action="store_const", const=not default, default=None, help=text
            )
            continue
        kind = elem if base[0] is tuple else base[0]
        parser.add_argument(
            option_name(f.name),
            dest=dest,
            type=kind,
            nargs="+" if base[0] is tuple else None,
            choices=meta.get("choices"),
            metavar=meta.get("metavar"),
            default=None,
            help=text,
        )
    return added


def apply_options(config: C, args: argparse.Namespace, dest_prefix: str = "") -> C:
    """``config`` with the options of ``args`` that were given (not ``None``)."""
    fields, hints = _fields(type(config)), _hints(type(config))
    changes: dict[str, Any] = {}
    for name in fields:
        value = getattr(args, dest_prefix + name, None)
        if value is not None:
            changes[name] = _convert(name, hints[name], value, "")
    if not changes:
        return config
    return dataclasses.replace(config, **changes)  # type: ignore[type-var]
