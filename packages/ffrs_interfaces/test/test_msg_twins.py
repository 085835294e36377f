#!/usr/bin/env python3
"""Checks that every ROS 2 .msg twin in idl/ffrs_msgs/ros2/msg has the fields of its IDL struct,
in the same order and with matching types, and that every ffrs_msgs IDL struct has a twin (so a
ROS 2 workspace built from the .msg files talks to ffrs on the wire)."""
import os
import re
import sys

IDL_TO_MSG = {"string": "string", "double": "float64", "float": "float32", "boolean": "bool",
              "uint8": "uint8", "int8": "int8", "uint16": "uint16", "int16": "int16",
              "uint32": "uint32", "int32": "int32", "uint64": "uint64", "int64": "int64",
              "octet": "byte"}


def msg_type(idl_type):
    m = re.fullmatch(r"sequence<\s*(.+?)\s*>", idl_type)
    if m:
        return msg_type(m.group(1)) + "[]"
    if idl_type in IDL_TO_MSG:
        return IDL_TO_MSG[idl_type]
    # pkg::msg::dds_::Name_ -> pkg/Name, or Name within ffrs_msgs
    parts = idl_type.split("::")
    name = parts[-1].rstrip("_")
    return name if parts[0] == "ffrs_msgs" else f"{parts[0]}/{name}"


def idl_structs(text):
    text = re.sub(r"//.*", "", text)
    out = {}
    for m in re.finditer(r"struct\s+(\w+)_\s*\{(.*?)\};", text, re.S):
        fields = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            typ, name = decl.rsplit(" ", 1)
            fields.append((msg_type(typ), name))
        out[m.group(1)] = fields
    return out


def msg_fields(path):
    fields = []
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line:
            typ, name = line.split()[:2]
            fields.append((typ, name))
    return fields


def main():
    root = sys.argv[1]  # the repo's idl/ folder
    idl_dir = os.path.join(root, "ffrs_msgs", "msg")
    msg_dir = os.path.join(root, "ffrs_msgs", "ros2", "msg")
    failures = []
    structs = {}
    for f in sorted(os.listdir(idl_dir)):
        if f.endswith(".idl"):
            structs.update(idl_structs(open(os.path.join(idl_dir, f)).read()))
    for name, fields in sorted(structs.items()):
        path = os.path.join(msg_dir, name + ".msg")
        if not os.path.exists(path):
            failures.append(f"{name}: no ROS 2 twin {path}")
            continue
        twin = msg_fields(path)
        if twin != fields:
            failures.append(f"{name}: IDL fields {fields} != .msg fields {twin}")
        else:
            print(f"ok: {name} ({len(fields)} fields)")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures or not structs else 0


if __name__ == "__main__":
    sys.exit(main())
