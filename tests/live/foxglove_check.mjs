// A real Foxglove WebSocket client (@foxglove/ws-protocol's FoxgloveClient over the npm package ws) on a
// running ground station's live server. It subscribes to every advertised channel, validates every message
// against its channel's advertised JSON schema (ajv), counts messages and their time stamps per channel, and,
// in mode "commands", publishes on /command: a reachable waypoint, a payload that is not JSON, a waypoint out
// of the cable's reach and an unknown command. It keeps every 10th /scene message's bodies and cable (at most
// 20: "scenes", with their time stamps) for the tests to compare with the run's CSV files. When the server
// closes (the run is over) it writes what it saw to OUT as JSON and exits 0; after TIMEOUT_S it writes it too
// and exits 1.
//
// usage: node foxglove_check.mjs WEB_DIR URL OUT MODE [TIMEOUT_S]
//   WEB_DIR  the repository's web/ (its node_modules holds the clients)
//   MODE     watch: subscribe and count | commands: also publish the commands above once the run streams |
//            stuck: subscribe, then never read again (a stuck client; killed by the test)
// It prints "subscribed N channels" once its subscriptions are sent (the tests wait for that line).
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const [webDir, url, outFile, mode = "watch", timeoutArg = "120"] = process.argv.slice(2);
if (!webDir || !url || !outFile) {
  console.error("usage: node foxglove_check.mjs WEB_DIR URL OUT MODE [TIMEOUT_S]");
  process.exit(2);
}
const require = createRequire(`${webDir}/package.json`);
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const Ajv = require("ajv");

const ajv = new Ajv({ strict: false });
const decoder = new TextDecoder();
const result = { url, mode, serverInfo: null, channels: {}, statuses: [], events: [], timeFrames: 0,
                 lastTimeNs: null, commandsSent: [], desiredPaths: [], scenes: [], errors: [], closed: false };
const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const bySubscription = new Map();

function finish(code) {
  writeFileSync(outFile, JSON.stringify(result, (_k, v) => (typeof v === "bigint" ? v.toString() : v), 1));
  process.exit(code);
}
setTimeout(() => { result.errors.push(`timed out after ${timeoutArg} s`); finish(1); }, Number(timeoutArg) * 1000);

client.on("serverInfo", (info) => { result.serverInfo = info; });
client.on("advertise", (channels) => {
  for (const c of channels) {
    let validate = null;
    try {
      validate = ajv.compile(JSON.parse(c.schema));
    } catch (e) {
      result.errors.push(`schema of ${c.topic} does not compile: ${e.message}`);
    }
    const stats = { id: c.id, schemaName: c.schemaName, encoding: c.encoding, count: 0, invalid: 0, invalidExamples: [],
                    firstNs: null, lastNs: null, minGapNs: null, outOfOrder: 0 };
    result.channels[c.topic] = stats;
    bySubscription.set(client.subscribe(c.id), { topic: c.topic, validate, stats });
  }
  console.log(`subscribed ${channels.length} channels`);
  if (mode === "stuck") ws._socket.pause();  // never read again: the server's frames pile up for this client
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const s = bySubscription.get(subscriptionId);
  if (!s) { result.errors.push(`message on unknown subscription ${subscriptionId}`); return; }
  const st = s.stats;
  ++st.count;
  let msg;
  try {
    msg = JSON.parse(decoder.decode(data));
  } catch (e) {
    ++st.invalid;
    if (st.invalidExamples.length < 3) st.invalidExamples.push(`not JSON: ${e.message}`);
    return;
  }
  if (s.validate && !s.validate(msg)) {
    ++st.invalid;
    if (st.invalidExamples.length < 3) st.invalidExamples.push(ajv.errorsText(s.validate.errors));
  }
  if (s.topic === "/events") result.events.push(msg);
  if (s.topic === "/scene") {  // the desired path drawn, each time it changes: [t_ns, [[x, z], ...]]
    const e = (msg.entities || []).find((x) => x.id === "desired_path");
    const pts = e && e.lines && e.lines.length ? e.lines[0].points.map((p) => [p.x, p.z]) : [];
    const last = result.desiredPaths[result.desiredPaths.length - 1];
    if (!last || JSON.stringify(last[1]) !== JSON.stringify(pts)) result.desiredPaths.push([timestamp, pts]);
    if (st.count % 10 === 1 && result.scenes.length < 20) {  // the poses drawn: [t_ns, {id: pose or points}]
      const drawn = {};
      for (const e of msg.entities || []) {
        if (e.cubes && e.cubes.length) drawn[e.id] = e.cubes[0].pose;
        else if (e.lines && e.lines.length) drawn[e.id] = e.lines[0].points;
      }
      result.scenes.push([timestamp, drawn]);
    }
  }
  const t = timestamp;
  if (st.lastNs !== null) {
    if (t < st.lastNs) ++st.outOfOrder;
    else if (st.minGapNs === null || t - st.lastNs < st.minGapNs) st.minGapNs = t - st.lastNs;
  }
  if (st.firstNs === null) st.firstNs = t;
  st.lastNs = t;
  if (mode === "commands" && s.topic === "/tool/state" && st.count === 25) publishCommands();
});
client.on("time", ({ timestamp }) => { ++result.timeFrames; result.lastTimeNs = timestamp; });
client.on("status", (s) => { result.statuses.push(s); });
client.on("error", (e) => { result.errors.push(String(e && e.message ? e.message : e)); });
client.on("close", () => { result.closed = true; if (mode !== "stuck") finish(0); });

function publishCommands() {
  const channel = client.advertise({ topic: "/command", encoding: "json", schemaName: "tandem.Command" });
  const send = (label, bytes) => { result.commandsSent.push(label); client.sendMessage(channel, bytes); };
  const json = (line) => new TextEncoder().encode(JSON.stringify({ command: line }));
  // After paper.yaml's own waypoint (7, 2) at 5 s: 2 s on to (6, 1), held from 7 s to the end (10 s).
  send("waypoint 6 1 2", json("waypoint 6 1 2"));
  send("malformed", new TextEncoder().encode("waypoint 6 1 2"));
  send("waypoint 50 0 2", json("waypoint 50 0 2"));  // beyond the 10 m cable: the tool's guard refuses it
  send("fly away", json("fly away"));
}
