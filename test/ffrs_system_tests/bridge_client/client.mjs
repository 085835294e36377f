// System test client of ffrs_bridge, built on Foxglove's own protocol client
// (@foxglove/ws-protocol) and ROS 2 CDR decoder (@foxglove/rosmsg2-serialization,
// @foxglove/rosmsg). Modes (--mode):
//   observe    subscribes to every advertised channel, decodes every message with the channel's
//              ros2msg schema, waits for the map, a plan, the markers drawing that plan and the
//              static map frame; writes them to --out as JSON.
//   publish    advertises /initialpose and /goal_pose (geometry_msgs/msg/PoseStamped, cdr),
//              publishes --start then --goal until a plan ending at the goal arrives on the
//              plan channel; writes it to --out.
//   bad        malformed and unknown input: each must get an error status naming the problem;
//              a frame over 1 MiB must close the connection with code 1009; a new client is
//              then served.
//   nopublish  against a server without --allow-publish: no clientPublish capability, and an
//              advertise or message data gets an error status.
//   nofire     against a server with --allow-publish but no --water-source: advertising
//              /clicked_point gets an error status naming the missing water source.
//   fire       advertises /clicked_point (geometry_msgs/msg/PointStamped, cdr), publishes --fire
//              x,y and waits for the bridge's info status naming the mission, that mission's
//              final status (planned or rejected), its routes and the markers drawing them;
//              writes them to --out.
// Exit code 0 when every check passed; each check prints "ok: ..." or "FAIL: ...".
import fs from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";

const { FoxgloveClient } = wsProtocol;
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
const url = args.url;
const prefix = args.prefix ?? "";
const timeoutMs = Number(args.timeout ?? 60) * 1000;
let failures = 0;
function check(cond, msg) {
  console.log((cond ? "ok: " : "FAIL: ") + msg);
  if (!cond) failures++;
  return cond;
}
function finish(out) {
  if (args.out && out !== undefined) fs.writeFileSync(args.out, JSON.stringify(out, null, 1));
  console.log(failures === 0 ? "client: passed" : `client: ${failures} failed`);
  process.exit(failures === 0 ? 0 : 1);
}
setTimeout(() => {
  check(false, `finished within ${timeoutMs / 1000} s`);
  finish(state.out);
}, timeoutMs).unref();
const state = { out: undefined };

function connect() {
  return new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
}
const yawOf = (q) => Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
const poses = (path) => path.poses.map((p) => [p.pose.position.x, p.pose.position.y, yawOf(p.pose.orientation)]);
// A MarkerArray as plain JSON: the fields the test checks.
const markerJson = (arr) => arr.markers.map((m) => ({
  ns: m.ns, id: m.id, type: m.type, action: m.action, frame: m.header.frame_id, text: m.text,
  position: [m.pose.position.x, m.pose.position.y, m.pose.position.z], yaw: yawOf(m.pose.orientation),
  scale: [m.scale.x, m.scale.y, m.scale.z], color: [m.color.r, m.color.g, m.color.b, m.color.a],
  points: m.points.map((p) => [p.x, p.y, p.z]),
}));
const findMarker = (ms, ns, id) => ms.find((m) => m.ns === ns && m.id === id && m.action === 0);
// The marker draws the path: the same points (x, y) in the same order.
const drawsPath = (m, path) => m !== undefined && m.points.length === path.length &&
  m.points.every((p, i) => Math.abs(p[0] - path[i][0]) < 1e-9 && Math.abs(p[1] - path[i][1]) < 1e-9);

function readers(channels, bad) {
  const out = new Map();
  for (const ch of channels) {
    try {
      out.set(ch.id, new MessageReader(parse(ch.schema, { ros2: true })));
    } catch (e) {
      bad.push(`${ch.topic}: schema does not parse: ${e.message}`);
    }
  }
  return out;
}

async function observe() {
  const client = connect();
  const out = { serverInfo: null, channels: [], counts: {}, decodeErrors: [], map: null, plan: null, markers: null, tf: null };
  state.out = out;
  const byId = new Map();
  const subs = new Map();
  let rd;
  client.on("serverInfo", (i) => (out.serverInfo = i));
  client.on("status", (s) => console.log(`status ${s.level}: ${s.message}`));
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      byId.set(ch.id, ch);
      out.channels.push({ id: ch.id, topic: ch.topic, encoding: ch.encoding, schemaName: ch.schemaName, schemaEncoding: ch.schemaEncoding });
    }
    rd = readers(channels, out.decodeErrors);
    for (const ch of channels) subs.set(client.subscribe(ch.id), ch);
    console.log(`subscribed to ${channels.length} channels`);
  });
  client.on("message", ({ subscriptionId, data }) => {
    const ch = subs.get(subscriptionId);
    if (!ch) {
      out.decodeErrors.push(`message for unknown subscription ${subscriptionId}`);
      return;
    }
    out.counts[ch.topic] = (out.counts[ch.topic] ?? 0) + 1;
    let msg;
    try {
      msg = rd.get(ch.id).readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    } catch (e) {
      out.decodeErrors.push(`${ch.topic}: ${e.message}`);
      return;
    }
    if (ch.topic === `/${prefix}map`) {
      out.map = {
        frame: msg.header.frame_id, width: msg.info.width, height: msg.info.height,
        resolution: msg.info.resolution, origin: [msg.info.origin.position.x, msg.info.origin.position.y],
        data: Array.from(msg.data), bytes: data.byteLength,
      };
    } else if (ch.topic === `/${prefix}plan` && msg.poses.length > 0) {
      out.plan = { frame: msg.header.frame_id, poses: poses(msg), bytes: data.byteLength };
    } else if (ch.topic === `/${prefix}markers`) {
      out.lastMarkers = markerJson(msg);
    } else if (ch.topic === `/${prefix}tf_static`) {
      out.tf = msg.transforms.map((t) => ({
        frame: t.header.frame_id, child: t.child_frame_id,
        translation: [t.transform.translation.x, t.transform.translation.y, t.transform.translation.z],
        rotation: [t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w],
      }));
    }
    // The markers that draw the plan received (routes id 0).
    if (out.plan && out.lastMarkers && drawsPath(findMarker(out.lastMarkers, "routes", 0), out.plan.poses))
      out.markers = out.lastMarkers;
    if (out.map && out.plan && out.markers && out.tf) {
      delete out.lastMarkers;
      finish(out);
    }
  });
  client.on("close", (e) => check(false, `connection stayed open (closed: ${e.code})`));
}

async function publish() {
  const start = args.start.split(",").map(Number);
  const goal = args.goal.split(",").map(Number);
  const client = connect();
  const out = { plan: null, statuses: [] };
  state.out = out;
  let planSub, statusSub, statusReader, planReader;
  client.on("status", (s) => console.log(`status ${s.level}: ${s.message}`));
  client.on("serverInfo", (i) => {
    check(i.capabilities.includes("clientPublish"), "the server offers clientPublish");
    check((i.supportedEncodings ?? []).includes("cdr"), "the server accepts cdr from clients");
  });
  client.on("advertise", (channels) => {
    const plan = channels.find((c) => c.topic === `/${prefix}plan`);
    const st = channels.find((c) => c.topic === `/${prefix}ffrs/plan_status`);
    const goalCh = channels.find((c) => c.topic === `/${prefix}goal_pose`);
    if (!check(plan && st && goalCh, "plan, plan_status and goal_pose channels advertised")) finish(out);
    planReader = new MessageReader(parse(plan.schema, { ros2: true }));
    statusReader = new MessageReader(parse(st.schema, { ros2: true }));
    planSub = client.subscribe(plan.id);
    statusSub = client.subscribe(st.id);
    // The schema of PoseStamped comes from the server's own goal_pose channel.
    const writer = new MessageWriter(parse(goalCh.schema, { ros2: true }));
    const pose = (p) => ({
      header: { stamp: { sec: 0, nanosec: 0 }, frame_id: "map" },
      pose: { position: { x: p[0], y: p[1], z: 0 },
              orientation: { x: 0, y: 0, z: Math.sin((p[2] * Math.PI) / 360), w: Math.cos((p[2] * Math.PI) / 360) } },
    });
    const adv = (topic) => client.advertise({ topic, encoding: "cdr", schemaName: "geometry_msgs/msg/PoseStamped", schema: goalCh.schema, schemaEncoding: "ros2msg" });
    const initCh = adv("/initialpose");
    const goalOut = adv("/goal_pose");
    let tries = 0;
    const send = () => {
      if (out.plan || tries++ >= 4) return;
      client.sendMessage(initCh, writer.writeMessage(pose(start)));
      setTimeout(() => client.sendMessage(goalOut, writer.writeMessage(pose(goal))), 700);
      setTimeout(send, 8000);
    };
    setTimeout(send, 500);
  });
  client.on("message", ({ subscriptionId, data }) => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    if (subscriptionId === statusSub) {
      const s = statusReader.readMessage(bytes);
      out.statuses.push(`${s.request_id} ${s.status_name} ${s.reason}`);
      console.log(`plan status: ${s.request_id} ${s.status_name} ${s.reason}`);
    } else if (subscriptionId === planSub) {
      const p = poses(planReader.readMessage(bytes));
      const last = p[p.length - 1];
      if (last && Math.hypot(last[0] - goal[0], last[1] - goal[1]) < 1e-6) {
        out.plan = { poses: p };
        check(true, `a plan to the published goal arrived (${p.length} poses)`);
        finish(out);
      }
    }
  });
}

function rawClient() {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const queue = [];
    let waiter = null;
    ws.on("message", (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      queue.push(m);
      if (waiter) waiter();
    });
    ws.next = async (op, ms = 5000) => {
      const end = Date.now() + ms;
      while (Date.now() < end) {
        const i = queue.findIndex((m) => m.op === op);
        if (i >= 0) return queue.splice(i, 1)[0];
        await new Promise((r) => { waiter = r; setTimeout(r, 100); });
      }
      return null;
    };
    ws.on("open", () => resolve(ws));
    ws.on("error", reject);
  });
}

async function expectStatus(ws, send, text, what) {
  send();
  const s = await ws.next("status");
  check(s && s.level === 2 && s.message.includes(text), `${what}: error status '${s ? s.message : "(none)"}'`);
}

async function bad() {
  const ws = await rawClient();
  const info = await ws.next("serverInfo");
  const adv = await ws.next("advertise");
  check(info && adv && adv.channels.length > 0, "serverInfo and advertise sent first");
  const txt = (o) => () => ws.send(typeof o === "string" ? o : JSON.stringify(o));
  const bin = (a) => () => ws.send(Buffer.from(a));
  await expectStatus(ws, txt("{not json"), "not valid JSON", "malformed JSON");
  await expectStatus(ws, txt("[1,2,3]"), "not a JSON object", "a JSON array");
  await expectStatus(ws, txt({ op: "fly" }), "unknown op 'fly'", "unknown op");
  await expectStatus(ws, txt({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99999 }] }), "no channel 99999", "unknown channel id");
  await expectStatus(ws, txt({ op: "subscribe", subscriptions: [{ id: -1, channelId: 1 }] }), "not an integer", "negative subscription id");
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 4, channelId: adv.channels[0].id }] }));
  await expectStatus(ws, txt({ op: "subscribe", subscriptions: [{ id: 4, channelId: adv.channels[1].id }] }), "is in use", "subscription id reused");
  await expectStatus(ws, txt({ op: "unsubscribe", subscriptionIds: [77] }), "no subscription 77", "unknown subscription");
  await expectStatus(ws, txt({ op: "getParameters", parameterNames: [] }), "not offered", "parameters");
  await expectStatus(ws, bin([0x01, 0x02]), "shorter than its 5-byte header", "truncated binary frame");
  await expectStatus(ws, bin([0x09, 0, 0, 0, 0]), "unknown binary opcode 9", "unknown binary opcode");
  await expectStatus(ws, bin([0x01, 42, 0, 0, 0, 0, 1, 0, 0]), "has not advertised", "data on an unadvertised channel");
  await expectStatus(ws, txt({ op: "advertise", channels: [{ id: 3, topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" }] }), "is not accepted", "an unaccepted client topic");
  await expectStatus(ws, txt({ op: "advertise", channels: [{ id: 3, topic: "/clicked_point", encoding: "cdr", schemaName: "geometry_msgs/msg/PoseStamped" }] }), "is not accepted", "a pose on /clicked_point");
  ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 6, topic: "/clicked_point", encoding: "cdr", schemaName: "geometry_msgs/msg/PointStamped" }] }));
  // PointStamped, little-endian CDR, frame "odom", point (1, 2, 3): refused (not the map frame).
  const pt = Buffer.alloc(4 + 48);  // header, then (after the string) padding to 8-byte alignment
  pt.set([0, 1, 0, 0], 0);
  pt.writeUInt32LE(5, 12);
  pt.write("odom\0", 16, "latin1");
  pt.writeDoubleLE(1, 28); pt.writeDoubleLE(2, 36); pt.writeDoubleLE(3, 44);
  const fireFrame = (b) => () => ws.send(Buffer.concat([Buffer.from([0x01, 6, 0, 0, 0]), b]));
  await expectStatus(ws, fireFrame(pt), "is not the map frame", "a fire in another frame");
  pt.write("map\0\0", 16, "latin1");
  pt.writeUInt32LE(4, 12);
  pt.writeDoubleLE(NaN, 36);
  await expectStatus(ws, fireFrame(pt), "point is not finite", "a fire at NaN");
  await expectStatus(ws, fireFrame(pt.subarray(0, 40)), "truncated payload", "a truncated fire");
  await expectStatus(ws, txt({ op: "advertise", channels: [{ id: 3, topic: "/goal_pose", encoding: "json", schemaName: "geometry_msgs/msg/PoseStamped" }] }), "encoding 'json' is not supported", "json encoding");
  ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 5, topic: "/goal_pose", encoding: "cdr", schemaName: "geometry_msgs/msg/PoseStamped" }] }));
  await expectStatus(ws, bin([0x01, 5, 0, 0, 0, 0x00, 0x01, 0, 0, 1, 0, 0, 0, 2, 0]), "refused: truncated payload", "a truncated CDR goal");
  await expectStatus(ws, bin([0x01, 5, 0, 0, 0, 0x00, 0x01, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f]), "string longer than 256 bytes", "a goal with a huge string length");
  // A frame over 1 MiB closes the connection: 1009 (message too big), or 1006 when the server's
  // close frame arrives while the client is still sending the frame and the socket is reset.
  const closed = new Promise((r) => ws.on("close", (code) => r(code)));
  ws.send(Buffer.alloc((1 << 20) + 16, 0x01));
  const code = await Promise.race([closed, new Promise((r) => setTimeout(() => r(null), 5000))]);
  check(code === 1009 || code === 1006, `an oversized frame closes the connection (code ${code})`);
  const again = await rawClient();
  check((await again.next("serverInfo")) !== null, "the server serves a new client afterwards");
  again.close();
  finish({});
}

async function nopublish() {
  const ws = await rawClient();
  const info = await ws.next("serverInfo");
  check(info && !info.capabilities.includes("clientPublish"), `no clientPublish capability (${JSON.stringify(info?.capabilities)})`);
  await ws.next("advertise");
  await expectStatus(ws, () => ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "/goal_pose", encoding: "cdr", schemaName: "geometry_msgs/msg/PoseStamped" }] })), "client publishing is off", "advertise without the capability");
  await expectStatus(ws, () => ws.send(Buffer.from([0x01, 1, 0, 0, 0, 0, 1, 0, 0])), "client publishing is off", "message data without the capability");
  ws.close();
  finish({});
}

// geometry_msgs/msg/PointStamped as ROS 2 defines it (the bridge advertises no channel of it).
const POINT_STAMPED = "std_msgs/Header header\ngeometry_msgs/Point point\n" +
  "================================================================================\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
  "================================================================================\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" +
  "================================================================================\nMSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n";

async function fire() {
  const [fx, fy] = args.fire.split(",").map(Number);
  const client = connect();
  const out = { info: null, missionId: null, status: null, routes: {}, markers: null, statuses: [] };
  state.out = out;
  const subs = new Map();
  const rd = new Map();
  let lastMarkers = null;
  client.on("status", (s) => {
    console.log(`status ${s.level}: ${s.message}`);
    const m = /mission (bridge-fire-\S+)/.exec(s.message);
    if (s.level === 0 && m) {
      out.info = s.message;
      out.missionId = m[1];
    } else if (s.level === 2) {
      check(false, `no error status (${s.message})`);
    }
  });
  client.on("advertise", (channels) => {
    const want = ["ffrs/mission_status", "shooter/plan", "hose/plan", "hose/rollback_plan", "hose/laid_hose", "markers"];
    for (const name of want) {
      const ch = channels.find((c) => c.topic === `/${prefix}${name}`);
      if (!check(ch !== undefined, `channel /${prefix}${name} advertised`)) finish(out);
      rd.set(name, new MessageReader(parse(ch.schema, { ros2: true })));
      subs.set(client.subscribe(ch.id), name);
    }
    const writer = new MessageWriter(parse(POINT_STAMPED, { ros2: true }));
    const chan = client.advertise({ topic: "/clicked_point", encoding: "cdr", schemaName: "geometry_msgs/msg/PointStamped", schema: POINT_STAMPED, schemaEncoding: "ros2msg" });
    setTimeout(() => client.sendMessage(chan, writer.writeMessage({
      header: { stamp: { sec: 0, nanosec: 0 }, frame_id: "map" }, point: { x: fx, y: fy, z: 0 } })), 500);
  });
  const done = () => {
    const st = out.status;
    if (!st || !lastMarkers) return;
    const sh = out.routes["shooter/plan"];
    const fireM = findMarker(lastMarkers, "fire", 0);
    if (!fireM || Math.hypot(fireM.position[0] - st.fire[0], fireM.position[1] - st.fire[1]) > 1e-9) return;
    if (st.state === 2 && !(sh && drawsPath(findMarker(lastMarkers, "routes", 1), sh))) return;
    out.markers = lastMarkers;
    finish(out);
  };
  client.on("message", ({ subscriptionId, data }) => {
    const name = subs.get(subscriptionId);
    const msg = rd.get(name).readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    if (name === "ffrs/mission_status") {
      out.statuses.push(`${msg.mission_id} ${msg.state_name} ${msg.reason}`);
      console.log(`mission status: ${msg.mission_id} ${msg.state_name} ${msg.reason}`);
      if (out.missionId && msg.mission_id === out.missionId && (msg.state === 2 || msg.state === 3)) {
        out.status = {
          id: msg.mission_id, state: msg.state, stateName: msg.state_name, reason: msg.reason,
          hasFire: msg.has_fire, fire: [msg.fire.position.x, msg.fire.position.y, msg.fire.radius],
          robotZone: msg.robot_zone_radius, hoseZone: msg.hose_zone_radius,
          hasShootingPose: msg.has_shooting_pose,
          shootingPose: [msg.shooting_pose.position.x, msg.shooting_pose.position.y, yawOf(msg.shooting_pose.orientation)],
        };
      }
    } else if (name === "markers") {
      lastMarkers = markerJson(msg);
    } else {
      out.routes[name] = poses(msg);
    }
    done();
  });
}

async function nofire() {
  const ws = await rawClient();
  const info = await ws.next("serverInfo");
  check(info && info.capabilities.includes("clientPublish"), "the server offers clientPublish");
  await ws.next("advertise");
  await expectStatus(ws, () => ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "/clicked_point", encoding: "cdr", schemaName: "geometry_msgs/msg/PointStamped" }] })), "fires need a water source", "a fire without a water source");
  ws.close();
  finish({});
}

const modes = { observe, publish, bad, nopublish, fire, nofire };
if (!modes[args.mode]) {
  console.error(`unknown --mode ${args.mode}`);
  process.exit(2);
}
modes[args.mode]().catch((e) => {
  check(false, `no exception (${e.stack ?? e})`);
  finish(state.out);
});
