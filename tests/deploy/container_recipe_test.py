"""Checks of deploy/Containerfile and deploy/ldemd.service that need no
container engine and no systemd: the recipe is read as a linter would.

Run: /usr/bin/python3 -m unittest tests/deploy/container_recipe_test.py
(from the repository root, or with LDEM_SOURCE_DIR set).
"""
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ.get("LDEM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CONTAINERFILE = ROOT / "deploy" / "Containerfile"
UNIT = ROOT / "deploy" / "ldemd.service"


def instructions(path):
    """(KEYWORD, arguments) per instruction, continuation lines joined."""
    result, pending = [], ""
    for line in path.read_text().splitlines():
        if not pending and (not line.strip() or line.lstrip().startswith("#")):
            continue
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        keyword, _, args = (pending + line).strip().partition(" ")
        result.append((keyword.upper(), args.strip()))
        pending = ""
    return result


def stages(path):
    """One list of instructions per FROM, the FROM included."""
    result = []
    for keyword, args in instructions(path):
        if keyword == "FROM":
            result.append([])
        result[-1].append((keyword, args))
    return result


def apt_installed(run_args):
    """Package names of every `apt-get install` in a RUN command line."""
    names = []
    for command in re.split(r"&&|;|\|\|", run_args):
        words = shlex.split(command)
        if words[:2] == ["apt-get", "install"]:
            names += [w for w in words[2:] if not w.startswith("-")]
    return names


def build_set():
    """The packages of scripts/install-deps.sh --build-only."""
    out = subprocess.run(["bash", str(ROOT / "scripts" / "install-deps.sh"), "--build-only",
                          "--list"], check=True, capture_output=True, text=True).stdout
    return out.split()


def ignore_patterns(path):
    lines = [line.strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line and not line.startswith("#")]


def pattern_regex(pattern):
    """A .containerignore pattern as a regex over paths relative to the root."""
    out, i = "", 0
    pattern = pattern.strip("/")
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out, i = out + "(.*/)?", i + 3
        elif pattern.startswith("**", i):
            out, i = out + ".*", i + 2
        elif pattern[i] == "*":
            out, i = out + "[^/]*", i + 1
        elif pattern[i] == "?":
            out, i = out + "[^/]", i + 1
        else:
            out, i = out + re.escape(pattern[i]), i + 1
    return re.compile(out + r"\Z")


def excluded(relative, patterns):
    """Whether the engines leave `relative` out of the context: a pattern
    matching it or one of its parent directories excludes it, the last
    matching pattern wins and `!` re-includes."""
    parts = Path(relative).parts
    prefixes = ["/".join(parts[:n]) for n in range(1, len(parts) + 1)]
    result = False
    for pattern in patterns:
        negate = pattern.startswith("!")
        regex = pattern_regex(pattern[1:] if negate else pattern)
        if any(regex.match(p) for p in prefixes):
            result = not negate
    return result


def debian12():
    try:
        return 'VERSION_ID="12"' in Path("/etc/os-release").read_text()
    except OSError:
        return False


class ContainerRecipe(unittest.TestCase):
    def setUp(self):
        self.stages = stages(CONTAINERFILE)
        self.patterns = ignore_patterns(ROOT / ".containerignore")

    def test_base_images_are_debian_12(self):
        for stage in self.stages:
            image = stage[0][1].split()[0]
            self.assertEqual(image, "debian:12", f"FROM {stage[0][1]}")

    def test_build_stage_installs_the_build_set_only(self):
        runs = [args for keyword, args in self.stages[0] if keyword == "RUN"]
        self.assertIn("scripts/install-deps.sh --build-only", runs)
        packages = build_set()
        for unwanted in ("python3-paraview", "clang", "libgtest-dev", "libfuzzer-14-dev",
                         "xvfb", "python3-pip"):
            self.assertNotIn(unwanted, packages)

    def assert_in_debian(self, packages):
        if not shutil.which("apt-cache"):
            self.skipTest("apt-cache is missing: cannot look packages up")
        if not debian12():
            self.skipTest("not Debian 12: apt-cache would answer for another release")
        self.assertTrue(packages)
        for name in packages:
            show = subprocess.run(["apt-cache", "show", name], capture_output=True, text=True)
            self.assertEqual(show.returncode, 0, f"{name}: not a Debian 12 package")

    def test_runtime_packages_exist(self):
        runtime = [p for keyword, args in self.stages[-1] if keyword == "RUN"
                   for p in apt_installed(args)]
        self.assert_in_debian(runtime)

    def test_runtime_packages_hold_every_library_the_binaries_need(self):
        # What the built ldemd and ldemctl link (their NEEDED entries), each library's Debian
        # package, which the runtime stage must install or pull in as a dependency.
        binaries = [os.environ.get(name, "") for name in ("LDEMD", "LDEMCTL")]
        if not all(os.path.isfile(b) for b in binaries) or not shutil.which("dpkg"):
            self.skipTest("needs the built ldemd and ldemctl (LDEMD, LDEMCTL) and dpkg")
        runtime = [p for keyword, args in self.stages[-1] if keyword == "RUN"
                   for p in apt_installed(args)]
        self.assert_in_debian(runtime)  # skips off Debian 12
        closure = subprocess.run(
            ["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
             "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances", *runtime],
            check=True, capture_output=True, text=True).stdout
        provided = {line.strip() for line in closure.splitlines() if not line.startswith(" ")}
        provided |= set(runtime) | {"libc6", "libstdc++6", "libgcc-s1"}
        for binary in binaries:
            dump = subprocess.run(["objdump", "-p", binary], check=True, capture_output=True,
                                  text=True).stdout
            for library in re.findall(r"NEEDED\s+(\S+)", dump):
                if re.match(r"lib(a|ub|t)san", library):
                    continue  # a sanitizer build's runtime, not the image's
                found = subprocess.run(["dpkg", "-S", "*/" + library], capture_output=True,
                                       text=True).stdout.splitlines()
                # "libc6:amd64: /lib/x86_64-linux-gnu/libm.so.6": any owner will do.
                owners = {line.split(": ")[0].split(":")[0] for line in found}
                self.assertTrue(owners & provided,
                                f"{os.path.basename(binary)} needs {library} from "
                                f"{' or '.join(sorted(owners))}, which the runtime stage does not "
                                f"install")

    def test_build_set_exists(self):
        self.assert_in_debian(build_set())

    def test_copied_files_exist_and_are_not_ignored(self):
        tracked = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True,
                                 text=True).stdout.split()
        copies = [args.split() for stage in self.stages for keyword, args in stage
                  if keyword == "COPY" and not args.startswith("--from")]
        self.assertTrue(copies)
        for words in copies:
            for source in words[:-1]:
                self.assertTrue((ROOT / source).exists(), f"COPY {source}: no such path")
                if source == ".":
                    # The whole context: no source file may be left out.
                    lost = [f for f in tracked if excluded(f, self.patterns)]
                    self.assertEqual(lost, [], "tracked files .containerignore leaves out")
                else:
                    self.assertFalse(excluded(source, self.patterns),
                                     f"COPY {source}: excluded by .containerignore")

    def test_copied_binaries_are_built_targets(self):
        build = self.stages[0]
        workdir = next(args for keyword, args in build if keyword == "WORKDIR")
        command = " ".join(args for keyword, args in build if keyword == "RUN")
        build_dir = re.search(r"cmake -S \S+ -B (\S+)", command).group(1)
        targets = re.search(r"cmake --build \S+ --target ((?:[\w-]+ ?)+)", command).group(1)
        copies = [args.split() for keyword, args in self.stages[-1]
                  if keyword == "COPY" and args.startswith("--from=build")]
        self.assertTrue(copies)
        prefix = f"{workdir.rstrip('/')}/{build_dir}/"
        for source in (s for words in copies for s in words[1:-1]):
            self.assertTrue(source.startswith(prefix), f"{source}: not in {prefix}")
            folder, name = os.path.split(source[len(prefix):])
            self.assertIn(name, targets.split(), f"{source}: the build stage does not build it")
            cmake = (ROOT / folder / "CMakeLists.txt").read_text()
            self.assertRegex(cmake, rf"add_executable\({name}\b",
                             f"{source}: no executable {name} in {folder}/")

    def test_containerignore_excludes_builds_and_results(self):
        for path in ("build/release/server/ldemd", ".git/HEAD", "results/sim1.h5",
                     "python/ldem/__pycache__/client.cpython-311.pyc", "sim1.h5", "docs/a.xmf"):
            self.assertTrue(excluded(path, self.patterns), f"{path}: not excluded")

    def test_dockerignore_is_the_containerignore(self):
        docker = ROOT / ".dockerignore"
        self.assertTrue(docker.exists(), ".dockerignore missing")
        self.assertEqual(docker.read_text(), (ROOT / ".containerignore").read_text())


def unit_values(key):
    return [line.split("=", 1)[1] for line in UNIT.read_text().splitlines()
            if line.startswith(key + "=")]


def install_destinations():
    """Installed path (under the prefix) of every file install(FILES) or
    install(TARGETS) of the CMake project names."""
    top = (ROOT / "CMakeLists.txt").read_text()
    project = re.search(r"project\((\w+)", top).group(1)
    variables = {"CMAKE_INSTALL_DOCDIR": f"share/doc/{project}", "CMAKE_INSTALL_BINDIR": "bin"}
    installed = set()
    for cmake in ROOT.glob("**/CMakeLists.txt"):
        if "build" in cmake.relative_to(ROOT).parts[0]:
            continue
        for args in re.findall(r"^\s*install\(([^)]*)\)", cmake.read_text(), re.M):
            words = args.split()
            if words[0] == "TARGETS":
                installed.update(f"bin/{w}" for w in words[1:] if w.isidentifier())
            elif words[0] == "FILES" and "DESTINATION" in words:
                at = words.index("DESTINATION")
                destination = re.sub(r"\$\{(\w+)\}", lambda m: variables[m.group(1)],
                                     words[at + 1])
                if "RENAME" in words:
                    names = [words[words.index("RENAME") + 1]]
                else:
                    names = [os.path.basename(w) for w in words[1:at]]
                installed.update(f"{destination}/{n}" for n in names)
    return installed


class SystemdUnit(unittest.TestCase):
    PREFIX = "/usr/local/"

    def test_documentation_is_installed(self):
        installed = install_destinations()
        links = [link for value in unit_values("Documentation") for link in value.split()]
        self.assertTrue(links)
        for link in links:
            self.assertTrue(link.startswith("file://" + self.PREFIX),
                            f"{link}: not a file under {self.PREFIX}")
            self.assertIn(link[len("file://" + self.PREFIX):], installed,
                          f"{link}: cmake --install does not install it")

    def test_exec_start_is_installed(self):
        binary = unit_values("ExecStart")[0].split()[0]
        self.assertTrue(binary.startswith(self.PREFIX), binary)
        self.assertIn(binary[len(self.PREFIX):], install_destinations())

    def test_systemd_analyze_verify(self):
        if not shutil.which("systemd-analyze"):
            self.skipTest("systemd-analyze is missing")
        units = Path("/usr/lib/systemd/system")
        if not units.is_dir():
            self.skipTest(f"{units} is missing: no targets to verify against")
        with tempfile.TemporaryDirectory() as root:
            # A root with the system's units, this one, and a stand-in for
            # every binary it runs (verify checks that they are executable).
            shutil.copytree(units, f"{root}{units}", symlinks=True)
            (Path(root) / "etc/systemd/system").mkdir(parents=True)
            shutil.copy(UNIT, f"{root}/etc/systemd/system/")
            for value in unit_values("ExecStart") + unit_values("ExecReload"):
                binary = Path(root + value.split()[0])
                binary.parent.mkdir(parents=True, exist_ok=True)
                binary.write_text("#!/bin/sh\n")
                binary.chmod(0o755)
            verify = subprocess.run(["systemd-analyze", "verify", f"--root={root}", UNIT.name],
                                    capture_output=True, text=True)
        # verify warns about a bad key or value but still exits 0: any output fails.
        self.assertEqual((verify.returncode, verify.stdout + verify.stderr), (0, ""))


if __name__ == "__main__":
    unittest.main()
