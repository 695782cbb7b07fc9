#!/usr/bin/python3
"""Writes docs/api.md from the save.v1 protos: every service, RPC, message, field and
enum with the comments written beside them in the .proto files.

usage: scripts/gen_api_doc.py [--check]   (--check: exit 1 if docs/api.md is out of date)

Runs with Debian's python3 (python3-protobuf) and protoc, both from scripts/bootstrap.
"""
import os
import subprocess
import sys
import tempfile

from google.protobuf import descriptor_pb2

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = ["save/v1/common.proto", "save/v1/planner.proto", "save/v1/simulator.proto"]
TYPE_NAMES = {1: "double", 2: "float", 3: "int64", 4: "uint64", 5: "int32", 8: "bool", 9: "string",
              12: "bytes", 13: "uint32", 17: "sint32", 18: "sint64"}


def load():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "api.desc")
        subprocess.run(["protoc", "-I", os.path.join(ROOT, "proto"), "--include_source_info",
                        "--descriptor_set_out=" + out] + FILES, check=True)
        with open(out, "rb") as f:
            return descriptor_pb2.FileDescriptorSet.FromString(f.read())


def comments_of(proto_file):
    found = {}
    for location in proto_file.source_code_info.location:
        text = (location.leading_comments + location.trailing_comments).strip()
        # (the comment joined to one line, the raw comment blocks for file headers)
        found[tuple(location.path)] = (" ".join(line.strip() for line in text.splitlines()),
                                       list(location.leading_detached_comments) +
                                       ([location.leading_comments] if location.leading_comments else []))
    return found


def type_of(field, map_entries):
    if field.type_name:
        name = field.type_name.split(".")[-1]
        if field.type_name in map_entries:
            key, value = map_entries[field.type_name]
            return "map<%s, %s>" % (key, value)
        text = "[%s](#%s)" % (name, name.lower())
    else:
        text = TYPE_NAMES.get(field.type, str(field.type))
    if field.label == 3:
        text = "repeated " + text
    return text


def message_section(lines, message, path, comments, prefix, map_entries):
    full = prefix + message.name
    comment = comments.get(path, ("", []))[0]
    lines.append("### %s" % full)
    lines.append("")
    if comment:
        lines.extend([comment, ""])
    if message.field:
        lines.append("| field | type | meaning |")
        lines.append("|---|---|---|")
        for j, field in enumerate(message.field):
            text = comments.get(path + (2, j), ("", []))[0].replace("|", "\\|")
            oneof = ""
            if field.HasField("oneof_index") and not field.proto3_optional:
                oneof = " (oneof %s)" % message.oneof_decl[field.oneof_index].name
            lines.append("| `%s` | %s | %s%s |" % (field.name, type_of(field, map_entries), text, oneof))
        lines.append("")
    else:
        lines.extend(["(no fields)", ""])
    for k, nested in enumerate(message.nested_type):
        if not nested.options.map_entry:
            message_section(lines, nested, path + (3, k), comments, full + ".", map_entries)
    for k, enum in enumerate(message.enum_type):
        enum_section(lines, enum, path + (4, k), comments, full + ".")


def enum_section(lines, enum, path, comments, prefix=""):
    lines.append("### %s%s" % (prefix, enum.name))
    lines.append("")
    comment = comments.get(path, ("", []))[0]
    if comment:
        lines.extend([comment, ""])
    lines.append("| value | number | meaning |")
    lines.append("|---|---|---|")
    for j, value in enumerate(enum.value):
        text = comments.get(path + (2, j), ("", []))[0].replace("|", "\\|")
        lines.append("| `%s` | %d | %s |" % (value.name, value.number, text))
    lines.append("")


def header_markdown(block):
    """A file's opening comment as markdown: its paragraphs and '*' lists kept."""
    out = []
    for raw in block.splitlines():
        line = raw.strip()
        if line.startswith("* ") and out and out[-1] and not out[-1].startswith(("* ", "  ")):
            out.append("")
        if not line.startswith("* ") and raw.startswith("   ") and out and out[-1].startswith("* "):
            out[-1] += " " + line
            continue
        out.append(line)
    return out + [""]


def render(descriptors):
    lines = ["# The save.v1 API", "",
             "Generated from `proto/save/v1/*.proto` by `scripts/gen_api_doc.py`; do not edit by hand "
             "(a test checks that it is current).", ""]
    map_entries = {}
    for proto_file in descriptors.file:
        def collect(messages, scope):
            for message in messages:
                name = scope + "." + message.name
                if message.options.map_entry:
                    key = TYPE_NAMES.get(message.field[0].type, "?")
                    value = message.field[1].type_name.split(".")[-1] or TYPE_NAMES.get(message.field[1].type, "?")
                    map_entries[name] = (key, value)
                collect(message.nested_type, name)
        collect(proto_file.message_type, "." + proto_file.package)

    for proto_file in descriptors.file:
        comments = comments_of(proto_file)
        blocks = comments.get((12,), ("", []))[1]
        lines.append("## %s" % proto_file.name)
        lines.append("")
        for block in blocks:
            lines.extend(header_markdown(block))
        for i, service in enumerate(proto_file.service):
            lines.append("### service %s.%s" % (proto_file.package, service.name))
            lines.append("")
            lines.append("| RPC | request | response | what it does |")
            lines.append("|---|---|---|---|")
            for j, method in enumerate(service.method):
                text = comments.get((6, i, 2, j), ("", []))[0]
                req = ("stream " if method.client_streaming else "") + method.input_type.split(".")[-1]
                resp = ("stream " if method.server_streaming else "") + method.output_type.split(".")[-1]
                lines.append("| `%s` | [%s](#%s) | [%s](#%s) | %s |" % (
                    method.name, req, req.split()[-1].lower(), resp, resp.split()[-1].lower(), text))
            lines.append("")
        for i, message in enumerate(proto_file.message_type):
            message_section(lines, message, (4, i), comments, "", map_entries)
        for i, enum in enumerate(proto_file.enum_type):
            enum_section(lines, enum, (5, i), comments)
    return "\n".join(lines).rstrip() + "\n"


def main():
    text = render(load())
    target = os.path.join(ROOT, "docs", "api.md")
    if "--check" in sys.argv[1:]:
        current = open(target).read() if os.path.exists(target) else ""
        if current != text:
            print("docs/api.md is out of date: run scripts/gen_api_doc.py")
            return 1
        print("docs/api.md is current")
        return 0
    os.makedirs(os.path.dirname(target), exist_ok=True)
    with open(target, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
