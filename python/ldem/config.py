# SPDX-License-Identifier: Apache-2.0
"""Where the client finds the daemon and how it proves who it is, exactly as
ldemctl decides (client/remote/client_config.cpp, docs/ldemctl.md): each
setting from the argument, else the environment (LDEM_SERVER, LDEM_TOKEN),
else the config file ($XDG_CONFIG_HOME/ldem/config, else
~/.config/ldem/config), else the default."""
import math
import os
import re
import stat
from dataclasses import dataclass, field
from typing import List, Mapping, Optional, Union

from .errors import ConfigError, NotFound

DEFAULT_SERVER = "127.0.0.1:50551"
DEFAULT_TIMEOUT = 30.0  # s
_KEYS = ("server", "token", "token_file", "tls", "ca_cert", "tls_server_name", "timeout")
_NUMBER = re.compile(r"\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


@dataclass
class ConnectionSettings:
    """The settings in force; each `*_from` says where the value came from:
    an argument ("server="), "LDEM_SERVER", "<file>:<line>" or "default"."""

    server: str = DEFAULT_SERVER
    server_from: str = "default"
    token: str = field(default="", repr=False)  # empty: no authorization metadata
    token_from: str = "none"
    tls: bool = False
    tls_from: str = "default"
    ca_cert: str = ""  # PEM file; empty: the system's roots (with TLS)
    tls_server_name: str = ""
    timeout: float = DEFAULT_TIMEOUT  # s, the deadline of each request
    timeout_from: str = "default"
    config_file: str = ""  # the file consulted (it may not exist)
    config_file_found: bool = False
    warnings: List[str] = field(default_factory=list)  # e.g. a token file others can read

    def describe_server(self) -> str:
        return f"{self.server} (from {self.server_from})"


def default_config_path(env: Mapping[str, str]) -> str:
    xdg = env.get("XDG_CONFIG_HOME")
    if xdg:
        return os.path.join(xdg, "ldem", "config")
    return os.path.join(env.get("HOME", "."), ".config", "ldem", "config")


def parse_duration(text: Union[str, float, int]) -> float:
    """"30s", "500ms", "2m", "1h" or "12.5" (seconds), or a number of seconds,
    as seconds (rounded up to whole milliseconds, as ldemctl); ValueError for
    anything else or a value <= 0."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        number, scale = float(text), 1000.0
    else:
        t = str(text).strip()
        match = _NUMBER.match(t)
        unit = t[match.end():] if match else ""
        scale = {"": 1000.0, "s": 1000.0, "ms": 1.0, "m": 60000.0, "h": 3600000.0}.get(unit, 0)
        number = float(match.group(0)) if match else 0.0
        if not match or scale == 0:
            number = 0.0
    if not (math.isfinite(number) and number > 0):
        raise ValueError(f"`{text}` is not a duration (e.g. 30s, 500ms, 2m, 1h)")
    return math.ceil(number * scale) / 1000.0


def _read_config_file(path: str):
    """{key: (value, "<file>:<line>")}; a missing or unreadable file is no keys."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except OSError:
        return {}, False
    if lines and lines[-1] == "":
        lines.pop()
    values = {}
    for number, line in enumerate(lines, start=1):
        where = f"{path}:{number}"
        content = line.split("#", 1)[0].strip()
        if not content:
            continue
        if "=" not in content:
            raise ConfigError(f"{where}: expected `key = value`, got `{content}`",
                              reason="BAD_CONFIG")
        key, value = content.split("=", 1)
        key = key.strip()
        if key not in _KEYS:
            raise ConfigError(f"{where}: unknown key `{key}` (known: {', '.join(_KEYS)})",
                              reason="BAD_CONFIG")
        values[key] = (value.strip(), where)
    return values, True


def _expand_home(path: str, env: Mapping[str, str]) -> str:
    if path.startswith("~/") and "HOME" in env:
        return os.path.join(env["HOME"], path[2:])
    return path


def _read_token_file(path: str, where: str, warnings: List[str]) -> str:
    try:
        with open(path, encoding="utf-8") as f:
            token = f.read().strip()
    except FileNotFoundError as e:
        raise NotFound(f"{path} (token file, from {where}): cannot read: {e.strerror}") from e
    except OSError as e:
        raise ConfigError(f"{path} (token file, from {where}): cannot read: {e.strerror}") from e
    if not token:
        raise ConfigError(f"{path} (token file, from {where}): is empty", reason="BAD_CONFIG")
    if os.stat(path).st_mode & (stat.S_IRGRP | stat.S_IROTH):
        warnings.append(f"token file {path} can be read by other users (chmod 600 it)")
    return token


def _parse_bool(text: str, where: str) -> bool:
    if text in ("true", "yes", "1"):
        return True
    if text in ("false", "no", "0"):
        return False
    raise ConfigError(f"{where}: tls must be true or false, got `{text}`", reason="BAD_CONFIG")


def resolve_connection(server: Optional[str] = None, token: Optional[str] = None,
                       token_file: Optional[str] = None, tls: Optional[bool] = None,
                       ca_cert: Optional[str] = None, tls_server_name: Optional[str] = None,
                       timeout: Union[None, str, float] = None,
                       env: Optional[Mapping[str, str]] = None) -> ConnectionSettings:
    """Every setting by precedence: the arguments (None or "": not given), then
    LDEM_SERVER / LDEM_TOKEN, then the config file, then the defaults. A token
    file is read here. ConfigError names the argument or the file and line of a
    bad value or unknown key; NotFound a missing token file."""
    env = os.environ if env is None else env
    s = ConnectionSettings(config_file=default_config_path(env))
    config, s.config_file_found = _read_config_file(s.config_file)

    if server:
        s.server, s.server_from = server, "server="
    elif env.get("LDEM_SERVER"):
        s.server, s.server_from = env["LDEM_SERVER"], "LDEM_SERVER"
    elif "server" in config:
        s.server, s.server_from = config["server"]

    if token and token_file:
        raise ConfigError("give token= or token_file=, not both", reason="BAD_FLAGS")
    if token:
        s.token, s.token_from = token, "token="
    elif token_file:
        s.token = _read_token_file(os.fspath(token_file), "token_file=", s.warnings)
        s.token_from = f"token_file= {token_file}"
    elif env.get("LDEM_TOKEN"):
        s.token, s.token_from = env["LDEM_TOKEN"].strip(), "LDEM_TOKEN"
    elif "token_file" in config:
        value, where = config["token_file"]
        path = _expand_home(value, env)
        s.token = _read_token_file(path, where, s.warnings)
        s.token_from = f"{where} (token_file {path})"
    elif "token" in config:
        s.token, s.token_from = config["token"]

    if tls is not None:
        s.tls, s.tls_from = bool(tls), "tls="
    elif "tls" in config:
        value, where = config["tls"]
        s.tls, s.tls_from = _parse_bool(value, where), where
    if ca_cert:
        s.ca_cert = os.fspath(ca_cert)
    elif "ca_cert" in config:
        s.ca_cert = _expand_home(config["ca_cert"][0], env)
    if s.ca_cert and not s.tls:
        # A CA certificate only makes sense with TLS: asking for one asks for TLS.
        s.tls, s.tls_from = True, "ca_cert=" if ca_cert else "ca_cert"
    if tls_server_name:
        s.tls_server_name = tls_server_name
    elif "tls_server_name" in config:
        s.tls_server_name = config["tls_server_name"][0]

    if timeout is not None and timeout != "":
        try:
            s.timeout, s.timeout_from = parse_duration(timeout), "timeout="
        except ValueError as e:
            raise ConfigError(f"timeout=: {e}", reason="BAD_FLAGS") from None
    elif "timeout" in config:
        value, where = config["timeout"]
        try:
            s.timeout, s.timeout_from = parse_duration(value), where
        except ValueError as e:
            raise ConfigError(f"{where}: {e}", reason="BAD_CONFIG") from None
    return s
