"""Loading YAML data files with errors that name the field and the value."""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml


class ConfigError(ValueError):
    """A parameter file holds a missing, unknown or invalid field."""


class _Loader(yaml.SafeLoader):
    """YAML's safe loader with two of YAML 1.2's rules: a number in exponent form without a
    dot (``1e12``) is a number, not text; a key given twice in one mapping is an error."""


_Loader.yaml_implicit_resolvers = {k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
for _first in "-+0123456789.":
    _Loader.yaml_implicit_resolvers[_first] = [
        (tag, regexp)
        for tag, regexp in _Loader.yaml_implicit_resolvers.get(_first, [])
        if tag != "tag:yaml.org,2002:float"
    ]
    _Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, [_first])


def _mapping_without_duplicates(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
    loader.flatten_mapping(node)
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            first = seen.setdefault(key, key_node.start_mark.line + 1)
        except TypeError:
            continue  # an unhashable key: construct_mapping names it
        if first != key_node.start_mark.line + 1:
            raise yaml.constructor.ConstructorError(
                None, None, f"key {key!r} given twice (first on line {first})", key_node.start_mark
            )
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def parse_yaml(text: str) -> Any:
    """Parse YAML text with :class:`_Loader`'s rules (raises ``yaml.YAMLError``)."""
    return yaml.load(text, Loader=_Loader)


def load_mapping(path: str | Path) -> dict[str, Any]:
    """Read a YAML file whose top level is a mapping; every failure names the file."""
    file = Path(path)
    if file.is_dir():
        raise ConfigError(f"{file}: is a folder, not a YAML file")
    if not file.is_file():
        raise ConfigError(f"parameter file {str(file)!r} does not exist")
    try:
        text = file.read_bytes().decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(f"{file}: not a UTF-8 text file (byte {error.start}: {error.reason})") from error
    except OSError as error:
        raise ConfigError(f"{file}: cannot be read ({error.strerror})") from error
    if "\x00" in text:
        raise ConfigError(f"{file}: not a text file (it holds NUL bytes)")
    try:
        data = parse_yaml(text)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark
        line = f", line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{file}{line}: not valid YAML: {error.problem or error.context}") from error
    except yaml.YAMLError as error:
        raise ConfigError(f"{file}: not valid YAML: {' '.join(str(error).split())}") from error
    if not isinstance(data, dict):
        raise ConfigError(f"{file}: the top level must be a mapping, got {type(data).__name__}")
    return data


def deep_merge(base: Any, over: Any) -> Any:
    """``over`` laid on ``base``: mappings merged key by key, at every depth; anything else
    (a number, a list, a path) replaced by ``over``'s. The one merge of every layer (the
    parameter files over their defaults, a scenario's overrides, a study's cells), so
    ``desired_rotation: {angle_deg: 80}`` keeps the default's axis wherever it is given."""
    if isinstance(base, Mapping) and isinstance(over, Mapping):
        out = dict(base)
        for key, value in over.items():
            out[key] = deep_merge(base.get(key), value)
        return out
    return copy.deepcopy(over)


class Fields:
    """Reads the fields of one mapping, tracking their path for error messages.

    Every field must be read once; :meth:`done` then rejects the unknown ones.
    """

    def __init__(self, data: Any, path: str) -> None:
        if not isinstance(data, Mapping):
            raise ConfigError(f"{path}: must be a mapping, got {data!r}")
        self._data = dict(data)
        self._path = path
        self._seen: set[str] = set()

    def where(self, key: str) -> str:
        return f"{self._path}.{key}" if self._path else key

    def has(self, key: str) -> bool:
        return key in self._data

    def raw(self, key: str, default: Any = ...) -> Any:
        self._seen.add(key)
        if key not in self._data:
            if default is ...:
                raise ConfigError(f"{self.where(key)}: missing")
            return default
        return self._data[key]

    def number(
        self,
        key: str,
        default: Any = ...,
        *,
        minimum: float | None = None,
        exclusive: bool = False,
        maximum: float | None = None,
    ) -> float:
        value = self.raw(key, default)
        return check_number(self.where(key), value, minimum, exclusive, maximum)

    def vector(self, key: str, size: int | None, default: Any = ...) -> np.ndarray:
        value = self.raw(key, default)
        return check_vector(self.where(key), value, size)

    def flag(self, key: str, default: Any = ...) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise ConfigError(f"{self.where(key)}: must be true or false, got {value!r}")
        return value

    def text(self, key: str, choices: tuple[str, ...], default: Any = ...) -> str:
        value = self.raw(key, default)
        if value not in choices:
            raise ConfigError(f"{self.where(key)}: must be one of {list(choices)}, got {value!r}")
        return str(value)

    def done(self) -> None:
        unknown = sorted(set(self._data) - self._seen)
        if unknown:
            raise ConfigError(f"{self.where(unknown[0])}: unknown field (value {self._data[unknown[0]]!r})")


def check_number(
    where: str,
    value: Any,
    minimum: float | None = None,
    exclusive: bool = False,
    maximum: float | None = None,
) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{where}: must be a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise ConfigError(f"{where}: must be finite, got an integer of {len(str(abs(value)))} digits") from None
    if not np.isfinite(number):
        raise ConfigError(f"{where}: must be finite, got {value!r}")
    if minimum is not None and (number <= minimum if exclusive else number < minimum):
        sign = ">" if exclusive else ">="
        raise ConfigError(f"{where}: must be {sign} {minimum}, got {value!r}")
    if maximum is not None and number > maximum:
        raise ConfigError(f"{where}: must be <= {maximum}, got {value!r}")
    return number


def check_vector(where: str, value: Any, size: int | None) -> np.ndarray:
    if not isinstance(value, (list, tuple)):
        raise ConfigError(f"{where}: must be a list of numbers, got {value!r}")
    if size is not None and len(value) != size:
        raise ConfigError(f"{where}: must have {size} entries, got {len(value)} ({value!r})")
    return np.array([check_number(f"{where}[{i}]", v) for i, v in enumerate(value)])
