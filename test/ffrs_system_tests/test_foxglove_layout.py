#!/usr/bin/env python3
"""config/foxglove/ffrs_layout.json: valid JSON in Foxglove's layout form; every panel of the
layout tree has a configuration; every topic it shows is a channel of ffrs_bridge (the topic
table, test_bridge.EXPECTED_TOPICS); its 3D panel publishes on the topics the bridge accepts
(/goal_pose, /initialpose, /clicked_point), follows the bridge's static frame `map` and shows the
map and the markers; a status table shows the mission statuses."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_bridge import EXPECTED_TOPICS  # noqa: E402
from test_faults import FAILURES, check  # noqa: E402


def panels(node):
    if isinstance(node, str):
        return [node]
    return panels(node["first"]) + panels(node["second"])


def main():
    path = sys.argv[1]
    try:
        lay = json.load(open(path))
    except (OSError, ValueError) as e:
        check(False, f"{path} is JSON ({e})")
        return 1
    conf = lay.get("configById", {})
    ids = panels(lay["layout"])
    check(ids and all(i in conf for i in ids), f"every panel of the layout configured ({ids})")
    channels = {"/" + t for t in EXPECTED_TOPICS}
    three = [conf[i] for i in ids if i.startswith("3D!")]
    check(len(three) == 1, "one 3D panel")
    if three:
        p = three[0]
        shown = [t for t, s in p.get("topics", {}).items() if s.get("visible")]
        check(set(p.get("topics", {})) <= channels,
              f"the 3D panel's topics are bridge channels ({sorted(set(p['topics']) - channels)})")
        check({"/map", "/markers", "/shooter/plan", "/hose/plan", "/plan"} <= set(shown),
              f"the 3D panel shows the map, the markers and the routes ({shown})")
        pub = p.get("publish", {})
        check(pub.get("poseTopic") == "/goal_pose" and pub.get("pointTopic") == "/clicked_point"
              and pub.get("poseEstimateTopic") == "/initialpose",
              f"clicks publish goals, fires and robot poses where the bridge takes them ({pub})")
        check(p.get("followTf") == "map", "the 3D panel follows the static frame map")
    tables = [conf[i].get("topicPath") for i in ids if i.startswith("Table!")]
    check("/ffrs/mission_status" in tables and all(t in channels for t in tables),
          f"status tables of bridge channels, the mission statuses among them ({tables})")
    print(f"{len(FAILURES)} failed" if FAILURES else "layout checks passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
