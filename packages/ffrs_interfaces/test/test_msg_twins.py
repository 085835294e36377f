#!/usr/bin/env python3
"""Checks, for every package of idl/ with a ros2/msg folder of ROS 2 .msg twins (ffrs_msgs, and
the standard packages whose definitions ffrs_bridge embeds from there), that every .msg twin has
the fields of its IDL struct, in the same order and with matching types (constants are not
fields), and that every IDL struct of the package has a twin (so a ROS 2 workspace built from the
.msg files talks to ffrs on the wire)."""
import os
import re
import sys

IDL_TO_MSG = {"string": "string", "double": "float64", "float": "float32", "boolean": "bool",
              "uint8": "uint8", "int8": "int8", "uint16": "uint16", "int16": "int16",
              "uint32": "uint32", "int32": "int32", "uint64": "uint64", "int64": "int64",
              "octet": "byte"}


def msg_type(idl_type, pkg):
    m = re.fullmatch(r"sequence<\s*(.+?)\s*>", idl_type)
    if m:
        return msg_type(m.group(1), pkg) + "[]"
    if idl_type in IDL_TO_MSG:
        return IDL_TO_MSG[idl_type]
    # pkg::msg::dds_::Name_ -> pkg/Name, or Name within the same package
    parts = idl_type.split("::")
    name = parts[-1].rstrip("_")
    return name if parts[0] == pkg else f"{parts[0]}/{name}"


def idl_structs(text, pkg):
    text = re.sub(r"//.*", "", text)
    out = {}
    for m in re.finditer(r"struct\s+(\w+)_\s*\{(.*?)\};", text, re.S):
        fields = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            typ, name = decl.rsplit(" ", 1)
            fields.append((msg_type(typ, pkg), name))
        out[m.group(1)] = fields
    return out


def msg_fields(path):
    fields = []
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line:
            typ, name = line.split()[:2]
            if "=" in name:  # a constant: TYPE NAME=VALUE
                continue
            fields.append((typ, name))
    return fields


def main():
    root = sys.argv[1]  # the repo's idl/ folder
    failures = []
    packages = [p for p in sorted(os.listdir(root))
                if os.path.isdir(os.path.join(root, p, "ros2", "msg"))]
    if "ffrs_msgs" not in packages:
        failures.append(f"no ffrs_msgs/ros2/msg under {root}")
    checked = 0
    for pkg in packages:
        idl_dir = os.path.join(root, pkg, "msg")
        msg_dir = os.path.join(root, pkg, "ros2", "msg")
        structs = {}
        for f in sorted(os.listdir(idl_dir)) if os.path.isdir(idl_dir) else []:
            if f.endswith(".idl"):
                structs.update(idl_structs(open(os.path.join(idl_dir, f)).read(), pkg))
        if not structs:
            failures.append(f"{pkg}: .msg twins but no IDL structs in {idl_dir}")
        for name, fields in sorted(structs.items()):
            path = os.path.join(msg_dir, name + ".msg")
            if not os.path.exists(path):
                failures.append(f"{pkg}/{name}: no ROS 2 twin {path}")
                continue
            twin = msg_fields(path)
            checked += 1
            if twin != fields:
                failures.append(f"{pkg}/{name}: IDL fields {fields} != .msg fields {twin}")
            else:
                print(f"ok: {pkg}/{name} ({len(fields)} fields)")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures or not checked else 0


if __name__ == "__main__":
    sys.exit(main())
