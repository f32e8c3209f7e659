# SPDX-License-Identifier: Apache-2.0
"""Scenarios (proto/ldem/v1/scenario.proto) from Python: read a .textproto or
.json file or string, build one from a dict, change it as a message, write it
back as text format. A syntax error names the file, line and column."""
import json
import os
from typing import Any, Mapping, Union

from google.protobuf import json_format, text_format

from .errors import NotFound, ScenarioInvalid
from .v1.scenario_pb2 import Scenario

ScenarioLike = Union[Scenario, Mapping[str, Any], str, "os.PathLike[str]"]
_FILE_SUFFIXES = (".textproto", ".txtpb", ".pbtxt", ".json")


def loads(text: str, source: str = "<string>") -> Scenario:
    """A scenario from protobuf text format or, when it starts with '{', JSON."""
    scenario = Scenario()
    try:
        if text.lstrip().startswith("{"):
            json_format.Parse(text, scenario)
        else:
            text_format.Parse(text, scenario)
    except (text_format.ParseError, json_format.ParseError) as e:
        raise ScenarioInvalid(f"{source}:{e}", reason="SYNTAX") from None
    return scenario


def load(path: Union[str, "os.PathLike[str]"]) -> Scenario:
    """The scenario in a .textproto (text format) or .json file."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise NotFound(f"{path}: no such scenario file", reason="FILE_NOT_FOUND") from None
    scenario = Scenario()
    try:
        if path.endswith(".json"):
            json_format.Parse(text, scenario)
        else:
            text_format.Parse(text, scenario)
    except (text_format.ParseError, json_format.ParseError) as e:
        raise ScenarioInvalid(f"{path}:{e}", reason="SYNTAX") from None
    return scenario


def from_dict(value: Mapping[str, Any]) -> Scenario:
    """A scenario from a dict of the JSON mapping (field names as in the
    .proto or in lowerCamelCase, enums by name)."""
    scenario = Scenario()
    try:
        json_format.ParseDict(value, scenario)
    except json_format.ParseError as e:
        raise ScenarioInvalid(f"<dict>: {e}", reason="SYNTAX") from None
    return scenario


def to_dict(scenario: Scenario) -> dict:
    """The scenario as a dict of the JSON mapping (proto field names)."""
    return json_format.MessageToDict(scenario, preserving_proto_field_name=True)


def dumps(scenario: Scenario, fmt: str = "textproto") -> str:
    """The scenario as protobuf text format ("textproto") or JSON ("json")."""
    if fmt == "json":
        return json.dumps(to_dict(scenario), indent=2) + "\n"
    if fmt != "textproto":
        raise ValueError(f"fmt must be 'textproto' or 'json', got {fmt!r}")
    header = "# proto-file: proto/ldem/v1/scenario.proto\n# proto-message: ldem.v1.Scenario\n"
    return header + text_format.MessageToString(scenario)


def save(scenario: Scenario, path: Union[str, "os.PathLike[str]"]) -> str:
    """Writes the scenario to `path`: JSON for a .json file, else text format.
    Returns the path."""
    path = os.fspath(path)
    text = dumps(scenario, "json" if path.endswith(".json") else "textproto")
    partial = path + ".partial"
    with open(partial, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(partial, path)
    return path


def as_scenario(value: ScenarioLike) -> Scenario:
    """A Scenario message from a message, a dict, a path or a text/JSON string.
    A string is a path when it names an existing file or, being one line,
    ends in .textproto, .txtpb, .pbtxt or .json."""
    if isinstance(value, Scenario):
        return value
    if isinstance(value, Mapping):
        return from_dict(value)
    if isinstance(value, os.PathLike):
        return load(value)
    if isinstance(value, str):
        one_line = "\n" not in value
        if one_line and (os.path.isfile(value) or value.endswith(_FILE_SUFFIXES)):
            return load(value)
        return loads(value)
    raise TypeError(f"a scenario is a Scenario, dict, path or text, not {type(value).__name__}")
