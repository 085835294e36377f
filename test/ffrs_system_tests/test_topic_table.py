#!/usr/bin/env python3
"""The README's topic table against the code's (ffrs_topics, from ffrs_interfaces/topics.hpp):
every topic of the code is in the README with its DDS type and QoS, and the README names no
topic the code does not have."""
import argparse
import re
import sys

import ffrs_topic_table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--readme", required=True)
    a = ap.parse_args()
    table = ffrs_topic_table.load(a.dds_bin)
    rows = [line for line in open(a.readme).read().splitlines()
            if line.startswith("| `rt/")]
    failures = []
    named = set()
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        names = re.findall(r"`rt/([^`]+)`", cells[0])
        named.update(names)
        for name in names:
            e = table.by_name.get(name)
            if e is None:
                failures.append(f"README names rt/{name}, which is not in the code's table")
                continue
            qos = "{}, {}, KEEP_LAST {}".format(
                "RELIABLE" if e["reliable"] else "BEST_EFFORT",
                "TRANSIENT_LOCAL" if e["transient_local"] else "VOLATILE", e["depth"])
            if f"`{e['dds_type']}`" not in cells[1]:
                failures.append(f"rt/{name}: README type {cells[1]!r}, code {e['dds_type']}")
            if cells[2] != qos:
                failures.append(f"rt/{name}: README QoS {cells[2]!r}, code {qos}")
    for e in table.all:
        if e["name"] not in named:
            failures.append(f"rt/{e['name']} ({e['dds_type']}) is missing from the README")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(table.all)} topics in the code, {len(named)} in the README, "
          f"{len(failures)} differences")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
