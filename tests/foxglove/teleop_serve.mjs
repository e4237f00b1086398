// Drives `sim serve --foxglove-teleop`'s robot 0 as Foxglove's Teleop panel does, with Foxglove's
// own WebSocket client (@foxglove/ws-protocol): a JSON geometry_msgs/Twist published on a client
// channel. Watches /robot/pose and /cmd_vel (decoded with their schemas) while it publishes a
// plain Twist, then a huge one (clamped to the robot's limits), then a garbage one (an error
// status), then nothing (the robot stops once the viewer's command has timed out).
// Usage: node teleop_serve.mjs URL. Prints one JSON object; exit 1 and a message on a problem.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import { decoderFor, plain } from "../mcap/check_messages.mjs";

const { FoxgloveClient } = wsProtocol;
const url = process.argv[2];
const fail = (msg) => {
  console.error(`teleop_serve: ${msg}`);
  process.exit(1);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(what, pred, ms) {
  const end = Date.now() + ms;
  while (!pred()) {
    if (Date.now() > end) fail(`timed out waiting for ${what}`);
    await sleep(20);
  }
}

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let info = null;
const channels = new Map();
const statuses = [];
client.on("serverInfo", (i) => (info = i));
client.on("status", (s) => statuses.push(s));
client.on("error", (e) => fail(`${url}: ${e?.message ?? e}`));
client.on("advertise", (list) => list.forEach((c) => channels.set(c.id, c)));

const watched = new Set(["/robot/pose", "/cmd_vel"]);
const subs = new Map(); // subscription id -> {topic, decode}
const subscribed = new Set();
let pose = null; // the latest {x, y, yaw}
const commands = []; // every /cmd_vel {forward_mps, turn_radps}
client.on("message", (m) => {
  const s = subs.get(m.subscriptionId);
  if (!s) return;
  const d = plain(s.decode(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength)));
  if (s.topic === "/cmd_vel") {
    commands.push({ forward_mps: d.forward_mps, turn_radps: d.turn_radps });
  } else {
    const q = d.pose.orientation;
    pose = { x: d.pose.position.x, y: d.pose.position.y, yaw: 2 * Math.atan2(q.z, q.w) };
  }
});
const subscribeNew = () => {
  for (const c of channels.values()) {
    if (!watched.has(c.topic) || subscribed.has(c.id)) continue;
    subscribed.add(c.id);
    const schema = { name: c.schemaName, encoding: c.schemaEncoding, data: new TextEncoder().encode(c.schema) };
    const decode = decoderFor(schema, { topic: c.topic, messageEncoding: c.encoding });
    subs.set(client.subscribe(c.id), { topic: c.topic, decode });
  }
};
const timer = setInterval(subscribeNew, 20);

await until("serverInfo", () => info, 5000);
if (!info.capabilities.includes("clientPublish")) fail("serverInfo: no clientPublish");
await until("a pose", () => pose, 5000);
const before = { ...pose };

const ch = client.advertise({ topic: "/cmd_vel", encoding: "json", schemaName: "geometry_msgs/Twist" });
const publish = async (twist, ms) => {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(50))
    client.sendMessage(ch, new TextEncoder().encode(typeof twist === "string" ? twist : JSON.stringify(twist)));
};
await publish({ linear: { x: 0.3, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0.5 } }, 1500);
const driven = { ...pose };
const plainCommands = commands.length;
await publish({ linear: { x: 1e300 }, angular: { z: -1e300 } }, 600);
const errorsBefore = statuses.filter((s) => s.level === 2).length;
await publish('{"linear": {"x": "fast"}}', 150);
await sleep(300);
const garbageErrors = statuses.filter((s) => s.level === 2).slice(errorsBefore).map((s) => s.message);
// The viewer's command times out 0.5 s after its last message; the robot then slows to a stop.
await sleep(2500);
const stopped = { ...pose };
await sleep(600);
const later = { ...pose };
clearInterval(timer);
client.close();

const summary = {
  capabilities: info.capabilities,
  before,
  driven,
  stopped,
  later,
  plain_commands: commands.slice(0, plainCommands),
  huge_commands: commands.slice(plainCommands),
  garbage_errors: garbageErrors,
};
console.log(JSON.stringify(summary));
process.exit(0);
