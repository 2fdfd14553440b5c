"""Loading YAML data files with errors that name the field and the value."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml


class ConfigError(ValueError):
    """A parameter file holds a missing, unknown or invalid field."""


def load_mapping(path: str | Path) -> dict[str, Any]:
    """Read a YAML file whose top level is a mapping."""
    file = Path(path)
    if not file.is_file():
        raise ConfigError(f"parameter file {str(file)!r} does not exist")
    try:
        data = yaml.safe_load(file.read_text())
    except yaml.YAMLError as error:
        raise ConfigError(f"{file}: not valid YAML: {error}") from error
    if not isinstance(data, dict):
        raise ConfigError(f"{file}: the top level must be a mapping, got {type(data).__name__}")
    return data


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
    number = float(value)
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
