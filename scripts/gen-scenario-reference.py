#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
#
# Sample runs:
#   scripts/gen-scenario-reference.py            # rewrites docs/scenario-reference.md
#   scripts/gen-scenario-reference.py --check    # exit 1 with a diff if it is stale (ctest)
#
# Description: the scenario field reference, generated from the comments of
# proto/ldem/v1/scenario.proto so that it cannot drift from the schema. The
# parser knows this proto's style only (top-level messages and enums, oneofs,
# `// ` comments before a declaration or after it on the same line, a trailing
# comment continued on the next lines at the same column) and stops with an
# error on anything else rather than leave it out. Standard library only.
import argparse
import difflib
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROTO = ROOT / "proto/ldem/v1/scenario.proto"
OUTPUT = ROOT / "docs/scenario-reference.md"

SCALARS = {"double", "float", "int32", "int64", "uint32", "uint64", "sint32", "sint64",
           "fixed32", "fixed64", "bool", "string", "bytes"}
# The units the comments open with ("m: ...", "s, >= 0."), longest first so
# that "m/s" is not read as "m".
UNITS = sorted(["m", "s", "Hz", "Pa", "N", "J", "kg/m^3", "1/s", "m/s", "N/m (J/m^2)"],
               key=len, reverse=True)
UNIT_RE = re.compile(r"^(" + "|".join(re.escape(u) for u in UNITS) + r")(?:[:,]\s*|\.?$)")

FIELD_RE = re.compile(r"^(?:(repeated|optional)\s+)?([A-Za-z_][\w.]*)\s+(\w+)\s*=\s*(\d+)\s*;$")
ENUM_VALUE_RE = re.compile(r"^(\w+)\s*=\s*(-?\d+)\s*;$")
OPEN_RE = re.compile(r"^(message|enum|oneof)\s+(\w+)\s*\{$")


class ProtoError(Exception):
    pass


def parse(text):
    """Returns (file comment, [declaration]), each declaration a dict with
    kind (message/enum), name, comment and items (fields, enum values, oneofs
    as {"kind": "oneof", name, comment, fields})."""
    decls, stack = [], []
    header, pending = None, []  # pending: the comment lines before the next declaration
    last = None  # the item whose trailing comment the next aligned comment line continues
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        code, _, comment = raw.partition("//")
        code = code.strip()
        comment = comment.strip()
        column = raw.find("//")
        if not line:
            # A blank line detaches a comment, as protoc's leading comments.
            if header is None and pending:
                header = pending
            pending, last = [], None
            continue
        if not code:
            if last is not None and column == last["column"]:
                last["trailing"].append(comment)
            else:
                pending.append(comment)
                last = None
            continue
        last = None
        if code.startswith(("syntax ", "package ", "option ", "import ", "reserved ")):
            if header is None and code.startswith("syntax "):
                header = pending
            pending = []
            continue
        if code == "}":
            if not stack:
                raise ProtoError(f"line {number}: unmatched '}}'")
            stack.pop()
            pending = []
            continue
        opened = OPEN_RE.match(code)
        if opened:
            kind, name = opened.groups()
            node = {"kind": kind, "name": name, "comment": pending, "items": []}
            if kind == "oneof":
                if not stack or stack[-1]["kind"] != "message":
                    raise ProtoError(f"line {number}: oneof {name} outside a message")
                node["fields"] = []
                stack[-1]["items"].append(node)
            elif stack:
                raise ProtoError(f"line {number}: nested {kind} {name} is not supported")
            else:
                decls.append(node)
            stack.append(node)
            pending = []
            continue
        if not stack:
            raise ProtoError(f"line {number}: unexpected {code!r}")
        parent = stack[-1]
        pattern = ENUM_VALUE_RE if parent["kind"] == "enum" else FIELD_RE
        match = pattern.match(code)
        if not match:
            raise ProtoError(f"line {number}: cannot read {code!r} in {parent['kind']} {parent['name']}")
        item = {"comment": pending, "trailing": [comment] if comment else [], "column": column}
        if parent["kind"] == "enum":
            item.update(name=match.group(1), number=int(match.group(2)))
        else:
            label, type_, name, _ = match.groups()
            item.update(label=label, type=type_, name=name, oneof=None)
        if parent["kind"] == "oneof":
            item["oneof"] = parent["name"]
            parent["fields"].append(item)
            stack[-2]["items"].append(item)
        else:
            parent["items"].append(item)
        pending = []
        if comment:
            last = item
    if stack:
        raise ProtoError(f"{stack[-1]['kind']} {stack[-1]['name']} is not closed")
    return header or [], decls


def escape(text):
    """Markdown-safe text: code spans kept, docs/ paths linked, the rest with
    the characters that would start emphasis, HTML or a table cell escaped."""
    parts = text.split("`")
    for i in range(0, len(parts), 2):
        s = parts[i].replace("\\", "\\\\").replace("*", "\\*").replace("|", "\\|").replace("<", "&lt;")
        s = re.sub(r"(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])", r"\\_", s)
        parts[i] = re.sub(r"\bdocs/([\w-]+\.md)\b", r"[docs/\1](\1)", s)
    return "`".join(parts)


def paragraphs(lines):
    """Comment lines joined into paragraphs; an empty `//` line separates them."""
    out, current = [], []
    for line in lines + [""]:
        if line:
            current.append(line)
        elif current:
            out.append(escape(" ".join(current)))
            current = []
    return out


def split_units(text):
    match = UNIT_RE.match(text)
    if not match:
        return "", text
    return match.group(1), text[match.end():]


def anchor(name):
    return name.lower()


def render(header, decls):
    by_name = {d["name"]: d for d in decls}
    for d in decls:
        for item in d["items"]:
            t = item.get("type")
            if t and t not in SCALARS and t not in by_name:
                raise ProtoError(f"{d['name']}.{item['name']}: unknown type {t}")

    # Top-down from Scenario, each declaration after the first one that uses
    # it; any that nothing reaches come last, in the proto's order.
    order, seen = [], set()

    def visit(name):
        if name in seen:
            return
        seen.add(name)
        order.append(by_name[name])
        for item in by_name[name]["items"]:
            if item.get("type") in by_name:
                visit(item["type"])

    if "Scenario" in by_name:
        visit("Scenario")
    for d in decls:
        visit(d["name"])

    used_by = {d["name"]: [] for d in decls}
    for d in order:
        for item in d["items"]:
            if item.get("type") in by_name:
                used_by[item["type"]].append(f"[{d['name']}](#{anchor(d['name'])}).{item['name']}")

    def type_text(item):
        t = item["type"]
        text = f"[{t}](#{anchor(t)})" if t in by_name else t
        return f"{item['label']} {text}" if item["label"] else text

    out = [
        "# Scenario field reference",
        "",
        "<!-- Generated by scripts/gen-scenario-reference.py from proto/ldem/v1/scenario.proto:"
        " do not edit; run the script after changing the proto. -->",
        "",
        "Every message, field and enum of `ldem.v1.Scenario`, with the units, defaults and limits",
        "that the proto's comments state. [scenarios.md](scenarios.md) is the guide: how the parts",
        "fit together and what the schema cannot say. Field names are those of the text format",
        "(`.textproto`); protobuf's JSON mapping also accepts them (or their lowerCamelCase form).",
        "",
    ]
    out += [p + "\n" for p in paragraphs([line for line in header if not line.startswith("SPDX")])]
    out.append("Contents: " + ", ".join(f"[{d['name']}](#{anchor(d['name'])})" for d in order) + ".")
    for d in order:
        out += ["", f"## {d['name']}", ""]
        kind = "Enum" if d["kind"] == "enum" else "Message"
        users = used_by[d["name"]]
        out.append(f"{kind}" + (f", used by {', '.join(users)}." if users else "."))
        for p in paragraphs(d["comment"]):
            out += ["", p]
        if d["kind"] == "enum":
            out += ["", "| value | number | meaning |", "|---|---|---|"]
            for v in d["items"]:
                meaning = " ".join(paragraphs(v["comment"] + [""] + v["trailing"]))
                out.append(f"| `{v['name']}` | {v['number']} | {meaning} |")
            continue
        oneofs = [i for i in d["items"] if i.get("kind") == "oneof"]
        fields = [i for i in d["items"] if i.get("kind") != "oneof"]
        if fields:
            out += ["", "| field | type | units | meaning, default, limits |", "|---|---|---|---|"]
            for f in fields:
                units, rest = split_units(" ".join(f["trailing"]))
                # Units may open the comment above the field instead.
                above = " ".join(f["comment"])
                if not units:
                    units, above = split_units(above)
                meaning = " ".join(p for p in paragraphs([above, rest]) if p)
                name = f"`{f['name']}`"
                if f["oneof"]:
                    name += f" (oneof `{f['oneof']}`)"
                out.append(f"| {name} | {type_text(f)} | {escape(units)} | {meaning} |")
        for o in oneofs:
            names = ", ".join(f"`{f['name']}`" for f in o["fields"])
            text = " ".join(paragraphs(o["comment"]))
            out += ["", f"oneof `{o['name']}`: one of {names}." + (f" {text}" if text else "")]
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description="generate docs/scenario-reference.md from scenario.proto")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 with a diff if the reference is not what it would be")
    parser.add_argument("--proto", type=Path, default=PROTO)
    parser.add_argument("--output", type=Path, default=OUTPUT)
    args = parser.parse_args()
    try:
        text = render(*parse(args.proto.read_text()))
    except ProtoError as e:
        sys.exit(f"gen-scenario-reference: {args.proto}: {e}")
    if not args.check:
        args.output.write_text(text)
        return 0
    current = args.output.read_text() if args.output.exists() else ""
    if current == text:
        return 0
    sys.stdout.writelines(difflib.unified_diff(
        current.splitlines(keepends=True), text.splitlines(keepends=True),
        str(args.output), "generated from " + str(args.proto)))
    print(f"{args.output} is stale: run scripts/gen-scenario-reference.py", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
