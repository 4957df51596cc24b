// Reads the run.mcap of a tandem-sim lockstep run with the real reader, @mcap/core's McapIndexedReader (the
// indexed path Foxglove takes to seek), and checks it against the run's CSV files:
// - the channels and schemas of live_channels.hpp, every message valid against its channel's JSON schema (ajv);
// - one message per step per stream, sequence numbers 0, 1, ..., log times strictly increasing and equal to
//   round(t_s * 1e9) of the CSV's t_s;
// - every value equal to the CSV's, exactly: both are printed from the same doubles in shortest round-trip form;
//   only the quaternions are compared to 1e-15, because they are sin/cos of the pitch, computed here by V8's Math
//   and there by the C library, which may differ in the last bit;
// - the data-section CRC equal to Node's own zlib.crc32 of those bytes (the reader checks chunk and summary CRCs).
// A dimension: 3 run (tool.csv has z_m) is checked against the channels' 3-D schemas by mcap_space.mjs.
//
// usage: node tests/live/mcap_check.mjs TANDEM_SIM SOURCE_DIR [SCENARIO [sf|ehgo|both]]
//          runs tandem-sim on SCENARIO (default deploy/scenarios/paper.yaml, EHGO); both: checks DIR/sf and DIR/ehgo
//        node tests/live/mcap_check.mjs --dir RUN_DIR SOURCE_DIR   (a run folder written by any run, events allowed)
// Needs web/node_modules (deploy/bootstrap.sh runs `npm ci` in web/).
import { execFileSync } from "node:child_process";
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import zlib from "node:zlib";

import { frameIdsEq, sceneHeaderEq } from "./mcap_shared.mjs";
import { compareSpace, spaceSchemas } from "./mcap_space.mjs";

const given = process.argv[2] === "--dir" ? process.argv.slice(3) : null;
const [sim, sourceArg, scenarioArg, controllerArg] = given ? [null, given[1]] : process.argv.slice(2);
const sourceDir = sourceArg && path.resolve(sourceArg);
if ((!sim && !(given && given[0])) || !sourceDir) {
  console.error("usage: node mcap_check.mjs TANDEM_SIM|--dir RUN_DIR SOURCE_DIR");
  process.exit(2);
}
const web = path.join(sourceDir, "web");
if (!fs.existsSync(path.join(web, "node_modules", "@mcap", "core")) || !fs.existsSync(path.join(web, "node_modules", "ajv"))) {
  console.error(`mcap_check: ${web}/node_modules lacks @mcap/core or ajv: run 'npm ci' in web/ (deploy/bootstrap.sh does)`);
  process.exit(1);
}
const require = createRequire(path.join(web, "package.json"));
const { McapIndexedReader } = require("@mcap/core");
const Ajv = require("ajv");

const failures = [];
let checks = 0;
function fail(msg) {
  if (failures.length < 30) console.error("FAIL " + msg);
  failures.push(msg);
}
function eq(what, got, want) {
  ++checks;
  if (!Object.is(got, want)) fail(`${what}: ${got} != ${want}`);
}
function near(what, got, want, tol) {
  ++checks;
  if (!(Math.abs(got - want) <= tol)) fail(`${what}: ${got} != ${want} (tolerance ${tol})`);
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trimEnd().split("\n");
  const head = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const f = l.split(",");
    const row = {};
    head.forEach((h, i) => {
      row[h] = f[i];
    });
    return row;
  });
}
const num = (s) => Number(s);  // the shortest round-trip text reads back as the recorded double

async function check(dir) {
  const tool = readCsv(path.join(dir, "tool.csv"));
  const base = readCsv(path.join(dir, "base.csv"));
  const cable = readCsv(path.join(dir, "cable.csv"));
  const steps = tool.length;
  if (steps < 1000 || base.length !== steps || cable.length !== steps) throw new Error(`CSV rows: ${steps} ${base.length} ${cable.length}`);
  const space = tool[0].z_m !== undefined;  // a dimension: 3 run

  const bytes = fs.readFileSync(path.join(dir, "run.mcap"));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });

  // Channels and schemas: a 3-D run's step streams have their 3-D schemas.
  const expected = [
    [1, "/tool/state", "tandem.ToolState"],
    [2, "/tool/telemetry", "tandem.ToolTelemetry"],
    [3, "/base/state", "tandem.BaseState"],
    [4, "/cable", "tandem.CableState"],
    [5, "/scene", "foxglove.SceneUpdate"],
    [6, "/tf/base", "foxglove.FrameTransform"],
    [7, "/tf/tool", "foxglove.FrameTransform"],
    [8, "/events", "tandem.Event"],
  ];
  if (space) spaceSchemas.forEach((name, i) => (expected[i][2] = name));
  eq("channel count", reader.channelsById.size, expected.length);
  const ajv = new Ajv({ allErrors: false, strict: true });
  const validators = new Map();
  const topicOf = new Map();
  for (const [id, topic, schemaName] of expected) {
    const ch = reader.channelsById.get(id);
    if (!ch) {
      fail(`no channel ${id} ${topic}`);
      continue;
    }
    eq(`channel ${id} topic`, ch.topic, topic);
    eq(`channel ${id} encoding`, ch.messageEncoding, "json");
    const schema = reader.schemasById.get(ch.schemaId);
    eq(`channel ${id} schema name`, schema.name, schemaName);
    eq(`channel ${id} schema encoding`, schema.encoding, "jsonschema");
    const text = new TextDecoder().decode(schema.data);
    const parsed = JSON.parse(text);
    eq(`schema ${schemaName} root type`, parsed.type, "object");
    const cached = [...validators.values()].find((v) => v.name === schemaName);
    validators.set(id, cached ?? { name: schemaName, validate: ajv.compile(parsed) });
    topicOf.set(id, topic);
  }
  eq("summary: chunks indexed", reader.chunkIndexes.length > 1, true);
  const stepChannels = [1, 2, 3, 4, 5, 6, 7];
  for (const id of stepChannels) eq(`statistics: messages on ${topicOf.get(id)}`, reader.statistics.channelMessageCounts.get(id), BigInt(steps));
  const events = Number(reader.statistics.channelMessageCounts.get(8) ?? 0n);
  if (!given) eq("statistics: events (tandem-sim has no commands)", events, 0);
  eq("data section CRC (zlib.crc32)", reader.dataSectionCrc, zlib.crc32(bytes.subarray(0, Number(reader.dataEndOffset))));

  // Every message, through the index, in log-time order.
  const count = new Map(), lastTime = new Map();
  let total = 0, invalid = 0;
  for await (const m of reader.readMessages()) {
    ++total;
    const id = m.channelId;
    const k = count.get(id) ?? 0;
    count.set(id, k + 1);
    eq(`${topicOf.get(id)} sequence`, m.sequence, k);
    // Step streams: strictly increasing; events: in order (a command and its acknowledgement may share a step).
    if (lastTime.has(id) && !(m.logTime > lastTime.get(id) || (id === 8 && m.logTime === lastTime.get(id)))) fail(`${topicOf.get(id)}: log time ${m.logTime} not after ${lastTime.get(id)}`);
    lastTime.set(id, m.logTime);
    eq(`${topicOf.get(id)} publish time`, m.publishTime, m.logTime);
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    const v = validators.get(id);
    if (!v.validate(msg)) {
      if (++invalid <= 5) fail(`${topicOf.get(id)} message ${k} invalid against ${v.name}: ${ajv.errorsText(v.validate.errors)}`);
    }
    if (id === 8) {
      eq(`event ${k} kind`, ["alarm", "alarm_cleared", "command", "ack", "refused"].includes(msg.kind), true);
      eq(`event ${k} log time`, m.logTime, BigInt(Math.round(msg.t_s * 1e9)));
      continue;
    }
    if (k >= steps) {
      fail(`${topicOf.get(id)}: more messages than steps`);
      continue;
    }
    const t = tool[k], b = base[k], c = cable[k];
    eq(`${topicOf.get(id)}[${k}] log time`, m.logTime, BigInt(Math.round(num(t.t_s) * 1e9)));
    if (space) compareSpace({ eq, fail, num }, id, msg, t, b, c, tool[0], k);
    else compare(id, msg, t, b, c, k);
  }
  eq("messages read", total, steps * stepChannels.length + events);
  for (const id of stepChannels) eq(`messages on ${topicOf.get(id)}`, count.get(id), steps);
  eq("invalid messages", invalid, 0);

  console.log(`mcap_check: ${dir}: ${space ? "3-D" : "planar"} run, ${bytes.length} bytes, ${total} messages on ${reader.channelsById.size} channels, ${steps} steps, ${checks} checks so far`);
}

// The verdict of every run checked; a failure sets the exit status (the run folder is still removed).
function report() {
  if (failures.length) {
    console.log(`${checks - failures.length} passed, ${failures.length} failed`);
    process.exitCode = 1;
  } else {
    console.log(`${checks} passed, 0 failed`);
  }
}

function xyEq(what, v, x, y) {
  eq(what + ".x", v.x, num(x));
  eq(what + ".y", v.y, num(y));
}
function sceneEq(what, v, x, y) {  // planar (x, y) is scene (x, 0, y)
  eq(what + ".x", v.x, num(x));
  eq(what + ".y", v.y, 0);
  eq(what + ".z", v.z, num(y));
}
function rotationNear(what, q, beta) {  // a rotation of -beta about the scene's y axis
  near(what + ".x", q.x, 0, 0);
  near(what + ".y", q.y, Math.sin(-beta / 2), 1e-15);
  near(what + ".z", q.z, 0, 0);
  near(what + ".w", q.w, Math.cos(beta / 2), 1e-15);
}

function compare(id, msg, t, b, c, k) {
  const at = (s) => `${s}[${k}]`;
  switch (id) {
    case 1:
      eq(at("tool.step"), msg.step, num(t.step));
      eq(at("tool.t_s"), msg.t_s, num(t.t_s));
      xyEq(at("tool.p_m"), msg.p_m, t.x_m, t.y_m);
      xyEq(at("tool.p_desired_m"), msg.p_desired_m, t.xd_m, t.yd_m);
      eq(at("tool.beta_rad"), msg.beta_rad, num(t.beta_rad));
      break;
    case 2:
      eq(at("telemetry.step"), msg.step, num(t.step));
      xyEq(at("telemetry.error_m"), msg.error_m, t.ex_m, t.ey_m);
      eq(at("telemetry.error_norm_m"), msg.error_norm_m, num(t.error_m));
      eq(at("telemetry.beta_c_rad"), msg.beta_c_rad, num(t.beta_c_rad));
      eq(at("telemetry.thrust_n"), msg.thrust_n, num(t.thrust_n));
      eq(at("telemetry.torque_nm"), msg.torque_nm, num(t.torque_nm));
      xyEq(at("telemetry.sigma_true"), msg.sigma_true_mps2, t.sigma_x_true_mps2, t.sigma_y_true_mps2);
      xyEq(at("telemetry.sigma_hat"), msg.sigma_hat_mps2, t.sigma_x_hat_mps2, t.sigma_y_hat_mps2);
      eq(at("telemetry.sigma_beta_hat"), msg.sigma_beta_hat_radps2, num(t.sigma_beta_hat_radps2));
      xyEq(at("telemetry.catenary_tension_n"), msg.catenary_tension_n, t.catenary_tx_n, t.catenary_ty_n);
      xyEq(at("telemetry.base_position_used_m"), msg.base_position_used_m, t.base_x_m, t.base_y_m);
      eq(at("telemetry.catenary_status"), msg.catenary_status, t.catenary_status);
      break;
    case 3:
      eq(at("base.step"), msg.step, num(b.step));
      eq(at("base.t_s"), msg.t_s, num(b.t_s));
      xyEq(at("base.p_m"), msg.p_m, b.x_m, b.y_m);
      xyEq(at("base.v_mps"), msg.v_mps, b.vx_mps, b.vy_mps);
      eq(at("base.beta_rad"), msg.beta_rad, num(b.beta_rad));
      eq(at("base.omega_radps"), msg.omega_radps, num(b.omega_radps));
      break;
    case 4: {
      eq(at("cable.step"), msg.step, num(c.step));
      xyEq(at("cable.force_on_base_n"), msg.force_on_base_n, c.fx_on_base_n, c.fy_on_base_n);
      xyEq(at("cable.force_on_tool_n"), msg.force_on_tool_n, c.fx_on_tool_n, c.fy_on_tool_n);
      eq(at("cable.status"), msg.status, c.status);
      const nodes = Object.keys(c).filter((h) => /^node\d+_x_m$/.test(h)).length;
      eq(at("cable.nodes"), msg.nodes_m.length, nodes);
      msg.nodes_m.forEach((p, i) => xyEq(at(`cable.node${i}`), p, c[`node${i}_x_m`], c[`node${i}_y_m`]));
      // the tool-side force also in tool.csv
      eq(at("cable.fx_on_tool = tool.csv"), msg.force_on_tool_n.x, num(t.cable_fx_on_tool_n));
      break;
    }
    case 5: {
      const byId = Object.fromEntries(msg.entities.map((e) => [e.id, e]));
      sceneHeaderEq(eq, at, msg, t.t_s);
      const bc = byId.base.cubes[0], tc = byId.tool.cubes[0];
      sceneEq(at("scene base"), bc.pose.position, b.x_m, b.y_m);
      rotationNear(at("scene base rotation"), bc.pose.orientation, num(b.beta_rad));
      sceneEq(at("scene tool"), tc.pose.position, t.x_m, t.y_m);
      rotationNear(at("scene tool rotation"), tc.pose.orientation, num(t.beta_rad));
      const line = byId.cable.lines[0];
      eq(at("scene cable type"), line.type, 0);  // LINE_STRIP
      line.points.forEach((p, i) => sceneEq(at(`scene cable point ${i}`), p, c[`node${i}_x_m`], c[`node${i}_y_m`]));
      sceneEq(at("scene desired"), byId.desired.spheres[0].pose.position, t.xd_m, t.yd_m);
      eq(at("scene desired path"), byId.desired_path.lines[0].points.length >= 2, true);
      break;
    }
    case 6:
    case 7: {
      const v = id === 6 ? b : t;
      frameIdsEq(eq, at, msg, id);
      sceneEq(at(`tf ${msg.child_frame_id}`), msg.translation, v.x_m, v.y_m);
      rotationNear(at(`tf ${msg.child_frame_id} rotation`), msg.rotation, num(v.beta_rad));
      break;
    }
    default:
      fail(`message on unexpected channel ${id}`);
  }
}

// --- the run ------------------------------------------------------------------------------------------------
if (given) {
  await check(path.resolve(given[0]));
  report();
} else {
  const scenario = path.resolve(sourceDir, scenarioArg ?? path.join("deploy", "scenarios", "paper.yaml"));
  const controller = controllerArg ?? "ehgo";
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "tandem-mcap-check-"));
  try {
    execFileSync(sim, [scenario, "--controller", controller, "--out", dir], { stdio: ["ignore", "ignore", "inherit"] });
    for (const sub of controller === "both" ? ["sf", "ehgo"] : ["."]) await check(path.join(dir, sub));
    report();
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}
