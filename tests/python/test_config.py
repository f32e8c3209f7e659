# SPDX-License-Identifier: Apache-2.0
"""ldem.resolve_connection against `ldemctl config -o json` in the same
environment and config file: the same values, from the same places, and the
same errors."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import ldem
from ldem.config import parse_duration
from fixture import LDEMCTL, clean_environment


class SameAsLdemctl(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="ldem_py_config_")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.home = os.path.join(self.dir, "home")
        os.makedirs(os.path.join(self.home, ".config", "ldem"))
        self.env = clean_environment(self.home)

    def write(self, relative, text, mode=0o600):
        path = os.path.join(self.home, relative)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(path, mode)
        return path

    def config(self, text):
        return self.write(".config/ldem/config", text)

    def ldemctl(self, env, *flags):
        done = subprocess.run([LDEMCTL, "-o", "json", *flags, "config"], env=env,
                              capture_output=True, text=True)
        return done.returncode, done.stdout, done.stderr

    def assert_same(self, env, flags=(), **kw):
        code, out, err = self.ldemctl(env, *flags)
        self.assertEqual(code, 0, err)
        want = json.loads(out)
        s = ldem.resolve_connection(env=env, **kw)
        self.assertEqual(s.config_file, want["config_file"])
        self.assertEqual(s.config_file_found, want["config_file_found"])
        self.assertEqual(s.server, want["server"])
        self.assertEqual(bool(s.token), want["token_set"])
        self.assertEqual(s.tls, want["tls"])
        self.assertEqual(s.ca_cert, want["ca_cert"])
        self.assertEqual(s.tls_server_name, want["tls_server_name"])
        self.assertAlmostEqual(s.timeout, want["timeout_seconds"], places=9)
        if not flags:  # arguments are named as arguments here, as flags there
            for key in ("server_from", "token_from", "tls_from", "timeout_from"):
                self.assertEqual(getattr(s, key), want[key], key)
        return s

    def test_defaults(self):
        s = self.assert_same(self.env)
        self.assertEqual((s.server, s.server_from, s.timeout), ("127.0.0.1:50551", "default", 30))

    def test_every_key_of_the_config_file(self):
        self.write("token", "  file-token \n")
        self.write("ca.pem", "not read by config")
        self.config("# the cluster\nserver = sim.example.org:50551  # comment\n\n"
                    "token_file = ~/token\ntls = yes\nca_cert = ~/ca.pem\n"
                    "tls_server_name = sim\ntimeout = 2m\n")
        s = self.assert_same(self.env)
        self.assertEqual(s.token, "file-token")
        self.assertTrue(s.server_from.endswith("config:2"))

    def test_environment_before_the_file_and_arguments_before_both(self):
        self.config("server = file:1\ntoken = file-token\ntimeout = 5s\n")
        env = dict(self.env, LDEM_SERVER="env:2", LDEM_TOKEN=" env-token ")
        s = self.assert_same(env)
        self.assertEqual((s.server, s.token), ("env:2", "env-token"))
        s = self.assert_same(env, ("--server", "flag:3", "--token", "t", "--timeout", "500ms"),
                             server="flag:3", token="t", timeout="500ms")
        self.assertEqual((s.server, s.token, s.timeout), ("flag:3", "t", 0.5))

    def test_a_ca_certificate_asks_for_tls(self):
        self.config("ca_cert = /etc/ca.pem\n")
        s = self.assert_same(self.env)
        self.assertTrue(s.tls)
        self.assert_same(self.env, ("--ca-cert", "/x.pem"), ca_cert="/x.pem")

    def test_xdg_config_home_empty_falls_back_to_home(self):
        self.config("server = from-home:1\n")
        env = dict(self.env, XDG_CONFIG_HOME="")
        self.assertEqual(self.assert_same(env).server, "from-home:1")

    def test_bad_files_are_refused_alike(self):
        for text, message in (("server = a:1\nbogus = 1\n", "config:2: unknown key `bogus`"),
                              ("just words\n", "config:1: expected `key = value`"),
                              ("tls = maybe\n", "config:1: tls must be true or false"),
                              ("timeout = soon\n", "config:1: `soon` is not a duration")):
            with self.subTest(text=text):
                self.config(text)
                code, out, err = self.ldemctl(self.env)
                self.assertEqual(code, 2)
                self.assertIn(message, out + err)
                with self.assertRaises(ldem.ConfigError) as caught:
                    ldem.resolve_connection(env=self.env)
                self.assertIn(message, str(caught.exception))

    def test_token_files(self):
        self.config("token_file = ~/missing\n")
        code, _, _ = self.ldemctl(self.env)
        self.assertEqual(code, 7)
        with self.assertRaises(ldem.NotFound):
            ldem.resolve_connection(env=self.env)
        self.write("empty", "  \n")
        self.config("token_file = ~/empty\n")
        self.assertEqual(self.ldemctl(self.env)[0], 2)
        with self.assertRaises(ldem.ConfigError):
            ldem.resolve_connection(env=self.env)
        self.write("loose", "t\n", mode=0o644)
        self.config("token_file = ~/loose\n")
        code, _, err = self.ldemctl(self.env)
        self.assertEqual(code, 0)
        self.assertIn("can be read by other users", err)
        s = ldem.resolve_connection(env=self.env)
        self.assertEqual(len(s.warnings), 1)
        self.assertIn("can be read by other users", s.warnings[0])
        with self.assertRaises(ldem.ConfigError):
            ldem.resolve_connection(token="a", token_file="b", env=self.env)

    def test_durations(self):
        for text, seconds in (("30s", 30), ("500ms", 0.5), ("2m", 120), ("1h", 3600),
                              ("12.5", 12.5), ("1.0004s", 1.001), (7, 7.0), ("1e1s", 10)):
            self.assertEqual(parse_duration(text), seconds, text)
        for bad in ("0", "-1s", "5 parsecs", "", "s", float("inf")):
            with self.assertRaises(ValueError, msg=bad):
                parse_duration(bad)


if __name__ == "__main__":
    unittest.main()
