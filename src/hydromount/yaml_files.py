"""Read a YAML file safely (nothing in it is evaluated), refusing duplicate keys, with errors that
name the file and the line. Light (yaml only), for the command and the paper's results."""

from __future__ import annotations

from pathlib import Path

import yaml

from hydromount.errors import ParameterError, ParameterErrors


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """A safe loader that refuses duplicate keys (the plain one keeps the last silently); libyaml's
    parser where PyYAML has it (about 10 times faster than the pure-Python one)."""


def _construct_unique_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False):
    seen: set = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping)


def read_yaml_mapping(path: Path | str) -> dict:
    """Read a YAML file whose top level is a mapping; raise :class:`ParameterErrors` otherwise."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterErrors([ParameterError(path, "", f"cannot read file: {exc.strerror}")]) from None
    except UnicodeDecodeError:
        raise ParameterErrors([ParameterError(path, "", "is not UTF-8 text")]) from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ParameterErrors([ParameterError(path, "", f"malformed YAML{where}: {problem}")]) from None
    if not isinstance(data, dict):
        raise ParameterErrors(
            [ParameterError(path, "", f"top level must be a mapping of keys, got {type(data).__name__}")]
        )
    return data
