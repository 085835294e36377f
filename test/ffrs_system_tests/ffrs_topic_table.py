"""The ffrs topic table for the Python tests.

Read from `ffrs_topics --json`, which prints ffrs_interfaces/topics.hpp, so that the tests use
the names, types and QoS of the code rather than copies of them. Attributes are the table's keys:
a topic's name without the "ffrs/" namespace, "/" as "_" (T.plan_status == "ffrs/plan_status",
T.shooter_plan == "shooter/plan").
"""
import json
import os
import subprocess
from types import SimpleNamespace


def load(dds_bin):
    """The table from DDS_BIN/ffrs_topics: a namespace of key -> name, with `.all` (every entry
    as a dict) and `.by_name` (name -> entry)."""
    out = subprocess.run([os.path.join(dds_bin, "ffrs_topics"), "--json"], check=True,
                         capture_output=True, text=True, timeout=30).stdout
    entries = json.loads(out)
    table = SimpleNamespace(**{e["key"]: e["name"] for e in entries})
    table.all = entries
    table.by_name = {e["name"]: e for e in entries}
    return table
