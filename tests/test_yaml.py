"""Reading YAML files (fingerflow/_yaml.py): numbers as YAML 1.2 reads them, duplicate keys
refused, and every unreadable file named."""

from __future__ import annotations

from pathlib import Path

import pytest

from fingerflow._yaml import ConfigError, check_number, load_mapping, parse_yaml


def test_exponent_numbers_without_a_dot_are_numbers() -> None:
    """Issue 16, item 4: ``duration: 1e12`` was read as the text '1e12'."""
    data = parse_yaml("a: 1e12\nb: -2E-3\nc: 1.0e+12\nd: 3\ne: .5\nf: 1e12x\ng: .inf\nh: 1_000")
    assert data == {"a": 1e12, "b": -2e-3, "c": 1e12, "d": 3, "e": 0.5, "f": "1e12x", "g": float("inf"), "h": 1000}
    assert isinstance(data["a"], float) and isinstance(data["d"], int)


def test_a_key_given_twice_is_an_error_naming_it(tmp_path: Path) -> None:
    path = tmp_path / "twice.yaml"
    path.write_text("kind: roly_poly\ntrials: 2\nsetup:\n  side: dorsal\n  side: palmar\n")
    with pytest.raises(
        ConfigError, match=r"twice.yaml, line 5: not valid YAML: key 'side' given twice \(first on line 4\)"
    ):
        load_mapping(path)
    assert parse_yaml("a: {b: 1}\nc: {b: 2}") == {"a": {"b": 1}, "c": {"b": 2}}  # the same key in two mappings
    assert parse_yaml("x: &x {p: 1}\ny: {<<: *x, q: 2}")["y"] == {"p": 1, "q": 2}  # merge keys still work


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("kind: roly_poly\n".encode("utf-16"), "not a UTF-8 text file"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", "not a UTF-8 text file"),
        (b"kind: roly_poly\x00\n", "not a text file"),
        (b"kind: [1\n", "line 2: not valid YAML"),
        (b"- 1\n- 2\n", "the top level must be a mapping"),
    ],
)
def test_an_unreadable_file_is_named(tmp_path: Path, content: bytes, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_bytes(content)
    with pytest.raises(ConfigError, match=rf"bad.yaml.*{message}"):
        load_mapping(path)


def test_a_folder_or_a_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="is a folder, not a YAML file"):
        load_mapping(tmp_path)
    with pytest.raises(ConfigError, match="does not exist"):
        load_mapping(tmp_path / "none.yaml")


def test_an_integer_beyond_the_float_range_is_not_an_overflow() -> None:
    with pytest.raises(ConfigError, match="trials: must be finite, got an integer of 401 digits"):
        check_number("trials", 10**400)
