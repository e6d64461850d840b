// uuv_bridge against a running sim stack (harness.mjs: lockstep or realtime), checked with clients the
// bridge did not write:
// Foxglove's own ws-protocol client (@foxglove/ws-protocol over the `ws` package) and
// Foxglove's OMG IDL parser + CDR decoder (@foxglove/omgidl-parser, -serialization).
//
//   node bridge_test.mjs --bin BUILD/bin --repo REPO --domain N --work DIR [--clock lockstep|realtime] [--secure]
//                   [--stall-seconds S]
//
// Every check prints "ok" or "FAIL"; the exit code is 1 when one failed, 0 otherwise.
import { spawnSync } from "node:child_process";
import { randomBytes } from "node:crypto";
import fs from "node:fs";
import { createRequire } from "node:module";
import net from "node:net";
import path from "node:path";

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import {
  BIN, CLOCK, CONTROL_TOKEN, DOMAIN, PORT, READ_TOKEN, REPO, VEHICLE, WORK, arg, check, freePort, killStack, recording,
  result, SECURE, show, sleep, spawnGroup, stopGroup, stopStack, tokenFile, until,
} from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
// The console's own decoder (services/bridge/www/cdr.js), checked against Foxglove's.
const consoleCdr = createRequire(import.meta.url)("../../../services/bridge/www/cdr.js");

const STALL_S = Number(arg("stall-seconds", "60"));

// ---- clients -----------------------------------------------------------------------------
const url = (token, extra = "") =>
  `ws://127.0.0.1:${PORT}/${token === undefined ? "" : `?token=${encodeURIComponent(token)}`}${extra}`;

/// A raw handshake: resolves {status} for a refused one, {ws, protocol} for an accepted one.
function rawConnect(token, protocols, headers = {}) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url(token), protocols, { headers });
    ws.binaryType = "nodebuffer";
    const early = [];
    ws.on("message", (data, isBinary) => early.push({ data, isBinary }));
    ws.on("unexpected-response", (_req, res) => {
      resolve({ status: res.statusCode });
      ws.terminate();
    });
    ws.on("open", () => resolve({ ws, protocol: ws.protocol, early }));
    ws.on("error", (e) => resolve({ status: -1, error: String(e) }));
  });
}

/// A FoxgloveClient (the library's own subprotocol) that records what it receives.
function foxglove(token) {
  const ws = new WebSocket(url(token), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const got = { order: [], channels: [], messages: [], statuses: [], times: [], open: false, closed: null };
  client.on("open", () => {
    got.open = true;
  });
  client.on("serverInfo", (i) => {
    got.order.push("serverInfo");
    got.serverInfo = i;
  });
  client.on("advertise", (c) => {
    got.order.push("advertise");
    got.channels.push(...c);
  });
  client.on("message", (m) => got.messages.push(m));
  client.on("status", (s) => got.statuses.push(s));
  client.on("time", (t) => got.times.push(t.timestamp));
  client.on("close", (e) => {
    got.closed = e.code;
  });
  client.on("error", () => {});
  return { client, ws, got };
}

function decoderFor(channel) {
  const defs = parseIDL(channel.schema);
  return new MessageReader(channel.schemaName, defs);
}

function exportCsv(topic) {
  const out = path.join(WORK, `${topic.replace(/\//g, "_")}.csv`);
  const r = spawnSync(path.join(BIN, "uuv_bag"), ["export", recording, "--topic", topic, "--csv", out], {
    encoding: "utf8",
  });
  if (r.status !== 0) throw new Error(`uuv_bag export ${topic}: ${r.stderr}`);
  const [head, ...rows] = fs.readFileSync(out, "utf8").trim().split("\n");
  const cols = head.split(",");
  return rows.map((line) => Object.fromEntries(line.split(",").map((v, i) => [cols[i], v])));
}

/// A client that subscribes to `subscriptions` and then never reads again: a plain TCP
/// socket with a hand-made handshake and one masked frame (a WebSocket library would resume
/// reading on its own).
function maskedTextFrame(text) {
  const payload = Buffer.from(text);
  const mask = randomBytes(4);
  const header = payload.length < 126 ? Buffer.from([0x81, 0x80 | payload.length])
    : Buffer.from([0x81, 0x80 | 126, payload.length >> 8, payload.length & 0xff]);
  return Buffer.concat([header, mask, Buffer.from(payload.map((b, k) => b ^ mask[k % 4]))]);
}

function stalledClient(subscriptions, extraFrames = 0) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(PORT, "127.0.0.1", () => {
      sock.write(`GET /?token=${READ_TOKEN} HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n` +
        "Connection: Upgrade\r\nSec-WebSocket-Version: 13\r\n" +
        `Sec-WebSocket-Key: ${randomBytes(16).toString("base64")}\r\nSec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n`);
    });
    let head = "";
    const onData = (d) => {
      head += d.toString("latin1");
      if (!head.includes("\r\n\r\n")) return;
      sock.off("data", onData);
      if (!head.startsWith("HTTP/1.1 101")) {
        reject(new Error(`stalled client handshake: ${head.split("\r\n")[0]}`));
        return;
      }
      sock.write(maskedTextFrame(JSON.stringify({ op: "subscribe", subscriptions })));
      // Bad frames, each answered by an error status (a control message, never dropped).
      if (extraFrames > 0) sock.write(Buffer.concat(Array.from({ length: extraFrames }, () => maskedTextFrame("x"))));
      sock.pause(); // never read again
      resolve(sock);
    };
    sock.on("data", onData);
    sock.on("error", reject);
  });
}

/// The bridge of this test's stack (its --port is unique on this host / namespace).
function findBridgePid() {
  for (const pid of fs.readdirSync("/proc").filter((d) => /^\d+$/.test(d))) {
    try {
      const cmd = fs.readFileSync(`/proc/${pid}/cmdline`, "utf8").split("\0");
      if (path.basename(cmd[0]) === "uuv_bridge" && cmd.includes(String(PORT))) return Number(pid);
    } catch {
      // gone meanwhile
    }
  }
  throw new Error("uuv_bridge process not found");
}
function rssBytes(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(fs.readFileSync(`/proc/${pid}/status`, "utf8"));
  return Number(m[1]) * 1024;
}

const statusText = (got) => got.statuses.map((s) => s.message);
const hasStatus = (got, re) => got.statuses.find((s) => re.test(s.message));

// ---- the checks -----------------------------------------------------------------------------
async function main() {
  await until(async () => {
    const r = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"]);
    if (r.ws) r.ws.close();
    return r.ws ? true : undefined;
  }, "the bridge to accept connections");

  // Subprotocols: sdk.v1 preferred, websocket.v1 echoed, 400 without a known one.
  {
    const both = await rawConnect(READ_TOKEN, ["foxglove.websocket.v1", "foxglove.sdk.v1"]);
    check(both.protocol === "foxglove.sdk.v1", "both offered: foxglove.sdk.v1 chosen", both.protocol);
    await until(() => (both.early.length >= 2 ? true : undefined), "serverInfo + advertise");
    const first = JSON.parse(both.early[0].data.toString());
    const second = JSON.parse(both.early[1].data.toString());
    check(first.op === "serverInfo" && !both.early[0].isBinary, "serverInfo is the first message", first.op);
    check(second.op === "advertise", "advertise follows serverInfo", second.op);
    check(first.capabilities.includes("time") && !first.capabilities.includes("clientPublish"),
      "read-only client: capabilities time, no clientPublish", JSON.stringify(first.capabilities));
    const again = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"]);
    await until(() => (again.early.length >= 1 ? true : undefined), "second serverInfo");
    const info2 = JSON.parse(again.early[0].data.toString());
    check(typeof first.sessionId === "string" && first.sessionId.length > 0 && first.sessionId !== info2.sessionId,
      "a fresh sessionId per connection");
    both.ws.close();
    again.ws.close();
    const legacy = await rawConnect(READ_TOKEN, ["foxglove.websocket.v1"]);
    check(legacy.protocol === "foxglove.websocket.v1", "foxglove.websocket.v1 echoed", legacy.protocol);
    legacy.ws?.close();
    const none = await rawConnect(READ_TOKEN, ["chat"]);
    check(none.status === 400, "unknown subprotocol: HTTP 400", String(none.status));
    const noProto = await rawConnect(READ_TOKEN, []);
    check(noProto.status === 400, "no subprotocol: HTTP 400", String(noProto.status));
  }

  // Tokens and Origin.
  {
    const noToken = await rawConnect(undefined, ["foxglove.sdk.v1"]);
    check(noToken.status === 401, "no token: HTTP 401", String(noToken.status));
    const badToken = await rawConnect(`${READ_TOKEN}x`, ["foxglove.sdk.v1"]);
    check(badToken.status === 401, "wrong token: HTTP 401", String(badToken.status));
    const evil = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"], { Origin: "http://evil.example" });
    check(evil.status === 403, "Origin not allowed: HTTP 403", String(evil.status));
    const good = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"], { Origin: "http://console.example" });
    check(good.ws !== undefined, "Origin on --allow-origin: accepted", String(good.status));
    good.ws?.close();
  }

  // The main client: Foxglove's own.
  const ctl = foxglove(CONTROL_TOKEN);
  await until(() => (ctl.got.channels.length >= 7 ? true : undefined), "7 channels advertised");
  check(ctl.got.order[0] === "serverInfo" && ctl.got.order[1] === "advertise", "FoxgloveClient: serverInfo then advertise",
    ctl.got.order.join(","));
  check(ctl.got.serverInfo.capabilities.includes("clientPublish"), "control client: clientPublish capability");
  const byTopic = Object.fromEntries(ctl.got.channels.map((c) => [c.topic, c]));
  const expected = {
    "uuv/depth_goal": "DepthGoal",
    "uuv/goal_status": "GoalStatus",
    "uuv/depth_plan": "DepthPlan",
    "uuv/depth_setpoint": "DepthSetpoint",
    "uuv/vehicle_state": "VehicleState",
    "uuv/thrust_command": "ThrustCommand",
    "uuv/thruster_status": "ThrusterStatus",
  };
  const readers = {};
  for (const [topic, type] of Object.entries(expected)) {
    const c = byTopic[topic];
    if (!check(c !== undefined, `channel ${topic} advertised`)) continue;
    check(c.encoding === "cdr" && c.schemaEncoding === "omgidl" && c.schemaName === `uuv::msg::${type}`,
      `${topic}: cdr, omgidl, uuv::msg::${type}`, JSON.stringify({ e: c.encoding, s: c.schemaEncoding, n: c.schemaName }));
    const idl = fs.readFileSync(path.join(REPO, "idl", `${type}.idl`), "utf8");
    check(!c.schema.includes("#include") && c.schema.includes("typedef string<32> VehicleId"),
      `${topic}: schema has its includes resolved`);
    const body = idl.slice(idl.indexOf("module uuv"));
    check(c.schema.includes(body.trim().split("\n").slice(0, 6).join("\n")), `${topic}: schema holds ${type}.idl`);
    try {
      readers[c.id] = decoderFor(c);
      check(true, `${topic}: schema parsed by @foxglove/omgidl-parser`);
    } catch (e) {
      check(false, `${topic}: schema parsed by @foxglove/omgidl-parser`, String(e));
    }
  }
  const subs = {};
  for (const c of ctl.got.channels) subs[ctl.client.subscribe(c.id)] = c;

  // Live data decoded by Foxglove's decoder; message timestamps and `time` = stack time.
  const decoded = (topic) =>
    ctl.got.messages
      .filter((m) => subs[m.subscriptionId]?.topic === topic)
      .map((m) => ({ ts: m.timestamp, v: readers[subs[m.subscriptionId].id].readMessage(m.data) }));
  await until(() => (decoded("uuv/vehicle_state").length >= 20 ? true : undefined), "20 vehicle states");
  const states = decoded("uuv/vehicle_state");
  const s0 = states[states.length - 1];
  check(s0.v.vehicle_id === VEHICLE, "VehicleState.vehicle_id decoded", s0.v.vehicle_id);
  check(states.every((s) => s.ts === BigInt(s.v.stamp_ns)), "messageData timestamp = the sample's stamp_ns");
  check(states.every((s) => Number.isFinite(s.v.depth_m) && s.v.has_six_dof === false || s.v.has_six_dof === true),
    "VehicleState fields decoded");
  await until(() => (ctl.got.times.length >= 5 ? true : undefined), "time messages");
  const lastTime = ctl.got.times[ctl.got.times.length - 1];
  if (CLOCK === "lockstep") {
    check(lastTime < 10n ** 15n, "time broadcasts the lockstep clock (sim time, not the wall clock)", String(lastTime));
  } else {
    const offS = Math.abs(Number(lastTime) / 1e9 - Date.now() / 1000);
    check(offS < 60, `time broadcasts the realtime stack clock (the wall clock, ${offS.toFixed(3)} s off)`);
  }
  check(states.some((s) => s.ts === lastTime) || ctl.got.times.some((t) => states.some((s) => s.ts === t)),
    "time values are VehicleState stamps");

  // clientPublish: a goal the planner accepts, one it rejects.
  const goalCh = ctl.client.advertise({ topic: "uuv/depth_goal", encoding: "json", schemaName: "uuv_bridge/Goal" });
  const abortCh = ctl.client.advertise({ topic: "uuv/abort", encoding: "json", schemaName: "uuv_bridge/Abort" });
  const send = (ch, obj) => ctl.client.sendMessage(ch, new TextEncoder().encode(JSON.stringify(obj)));
  await sleep(200);
  send(goalCh, { vehicle_id: VEHICLE, depth_m: 3, mode: "time-optimal", goal_id: 7001 });
  await until(() => hasStatus(ctl.got, /^goal 7001: (accepted|active|reached)/), "goal 7001 accepted", 60000);
  check(true, "goal 7001 accepted: the planner's status reached the client");
  await until(() => hasStatus(ctl.got, /^goal 7001: reached/), "goal 7001 reached", 120000);
  check(true, "goal 7001 REACHED (status)");
  // The console's HTTP side: files, the plan ahead, the preview (the generator's planner).
  {
    const get = async (p) => {
      const r = await fetch(`http://127.0.0.1:${PORT}${p}`);
      return { status: r.status, text: await r.text() };
    };
    const index = await get("/");
    check(index.status === 200 && index.text.includes("uuv console"), "GET / serves the console", String(index.status));
    const uplot = await get("/vendor/uPlot.iife.min.js");
    check(uplot.status === 200 && uplot.text.length > 1000, "the console's uPlot is served (no CDN)", String(uplot.status));
    check((await get("/../CMakeLists.txt")).status === 404 && (await get("/%2e%2e/etc/passwd")).status === 404,
      "no file outside the console's directory");
    check((await get("/api/plan")).status === 401, "api without a token: 401");
    const t = `token=${READ_TOKEN}&vehicle_id=${VEHICLE}`;
    const planned = JSON.parse((await get(`/api/plan?${t}`)).text);
    check(planned.ok && planned.pieces.at(-1).goal_id === 7001 && Math.abs(planned.pieces.at(-1).curve.at(-1)[1] - 3) < 1e-9,
      "api/plan: the newest plan (goal 7001) ends at 3 m", show(planned).slice(0, 200));
    const pv = JSON.parse((await get(`/api/preview?${t}&depth_m=20&mode=time-optimal`)).text);
    check(pv.ok && pv.arrival_s > 0 && pv.peak_thrust_n > 0 && pv.energy_j > 0 && pv.curve.length > 10,
      "api/preview: curve, arrival, peak thrust, energy", show(pv).slice(0, 200));
    const design = path.join(BIN, "uuv_design");
    if (fs.existsSync(design)) {
      const r = spawnSync(design, ["plan", "--vehicle", `${REPO}/configs/vehicles/seamor.yaml`, "--mode", "time-optimal",
        "--depth", "20", "--json", "--from-depth", String(pv.from.depth_m), "--from-velocity", String(pv.from.velocity_mps)], { encoding: "utf8" });
      let teS = NaN;
      try {
        teS = JSON.parse(r.stdout).te;
      } catch {
        // reported below with the output
      }
      check(Math.abs(teS - pv.arrival_s) < 1e-6, `preview arrival = uuv_design plan's (${pv.arrival_s} s vs ${teS} s)`, r.stdout.slice(0, 300));
    } else {
      console.log(`note: ${design} not built: the uuv_design comparison is skipped`);
    }
    const bad = JSON.parse((await get(`/api/preview?${t}&depth_m=40&mode=timed&arrival_time_s=0.5`)).text);
    check(bad.ok === false && bad.reason.length > 0, `api/preview: an infeasible goal's reason (${bad.reason})`);
    const nan = JSON.parse((await get(`/api/preview?${t}&depth_m=nan`)).text);
    check(nan.ok === false && /finite/.test(nan.reason), "api/preview: NaN refused with the generator's reason");
  }

  send(goalCh, { vehicle_id: VEHICLE, depth_m: 40, mode: "timed", arrival_time_s: 0.5, goal_id: 7002 });
  const rej = await until(() => hasStatus(ctl.got, /^goal 7002: (rejected|accepted|active)/), "goal 7002 answer", 60000);
  check(/^goal 7002: rejected: ./.test(rej.message) && rej.level === 2,
    "infeasible goal: the planner's rejection reaches the client as an error status", rej.message);
  await until(() => decoded("uuv/goal_status").find((m) => m.v.goal_id === 7002), "GoalStatus 7002 on its channel");
  const st = decoded("uuv/goal_status").find((m) => m.v.goal_id === 7002);
  check(st.v.state === 1 /* REJECTED */ && st.v.reason.length > 0, "GoalStatus REJECTED decoded with its reason", show(st.v));
  {
    const m = ctl.got.messages.find((x) => subs[x.subscriptionId]?.topic === "uuv/goal_status" &&
      readers[subs[x.subscriptionId].id].readMessage(x.data).goal_id === 7002);
    const c = subs[m.subscriptionId];
    const v = consoleCdr.makeDecoder(consoleCdr.parseIdl(c.schema), c.schemaName)(m.data);
    check(v.state === "REJECTED" && v.mode === "TIMED_ARRIVAL", "console decoder: enums by name", show(v));
  }

  // The console's decoder gives the same values as Foxglove's on every channel.
  {
    const mine = {};
    for (const c of ctl.got.channels) mine[c.id] = consoleCdr.makeDecoder(consoleCdr.parseIdl(c.schema), c.schemaName);
    let compared = 0;
    let diff = "";
    const same = (a, b, where) => {
      if (typeof a === "bigint") return Number(a) === b || (diff ||= `${where}: ${a} != ${b}`, false);
      if (typeof a === "number" && typeof b === "string") return true; // an enum: index vs name
      if (a !== null && typeof a === "object") {
        const keys = Object.keys(a);
        if (keys.length !== Object.keys(b ?? {}).length) return (diff ||= `${where}: fields differ`, false);
        return keys.every((k) => same(a[k], b[k], `${where}.${k}`));
      }
      return Object.is(a, b) || (diff ||= `${where}: ${a} != ${b}`, false);
    };
    const topics = new Set();
    for (const m of ctl.got.messages.slice(0, 3000)) {
      const ch = subs[m.subscriptionId];
      const a = readers[ch.id].readMessage(m.data);
      const b = mine[ch.id](m.data);
      same(a, b, ch.topic);
      compared += 1;
      topics.add(ch.topic);
    }
    check(topics.size === 7 && diff === "", `console decoder = Foxglove decoder (${compared} messages, ${[...topics].join(" ")})`, diff);
  }

  // Refused goals: nothing reaches DDS (no DepthGoal with these ids on uuv/depth_goal).
  const refusedIds = [];
  const expectRefusal = async (obj, what) => {
    const before = ctl.got.statuses.length;
    send(goalCh, obj);
    const s = await until(() => ctl.got.statuses.slice(before).find((x) => x.level === 2), `refusal of ${what}`);
    check(true, `${what}: refused (${s.message})`);
    if (obj.goal_id) refusedIds.push(obj.goal_id);
  };
  await sleep(1100); // a new rate-limit second: the refusals below are refused for themselves
  await expectRefusal({ depth_m: "nan", goal_id: 7101 }, "depth NaN");
  await expectRefusal({ depth_m: "inf", goal_id: 7102 }, "depth inf");
  await expectRefusal({ depth_m: 1e6, goal_id: 7103 }, "depth beyond the maximum");
  await expectRefusal({ depth_m: -1, goal_id: 7104 }, "negative depth");
  await sleep(1100);
  await expectRefusal({ depth_m: 2, mode: "timed", arrival_time_s: -1, goal_id: 7105 }, "negative arrival time");
  await expectRefusal({ depth_m: 2, mode: "warp", goal_id: 7106 }, "unknown mode");
  await expectRefusal({ depth_m: 2, arrival: 3, goal_id: 7107 }, "unknown field");
  await expectRefusal({ depth_m: 2, goal_id: 0 }, "goal id 0");

  // 100 goals in a burst (ids 7200..7299): at most 5 per second pass.
  await sleep(1100);
  const before = ctl.got.statuses.length;
  const burstStart = Date.now();
  for (let i = 0; i < 100; i += 1) send(goalCh, { depth_m: 2, goal_id: 7200 + i });
  await until(() => (ctl.got.statuses.slice(before).filter((s) => /rate limit|: sent/.test(s.message)).length >= 100 ? true : undefined),
    "answers to 100 goals");
  const burstSeconds = (Date.now() - burstStart) / 1000;
  const sent = ctl.got.statuses.slice(before).filter((s) => /^goal 72\d\d: sent/.test(s.message)).length;
  const limited = ctl.got.statuses.slice(before).filter((s) => /rate limit/.test(s.message)).length;
  check(sent >= 1 && sent <= 5 * Math.ceil(burstSeconds + 1) && limited >= 100 - sent && limited > 0,
    `100 goals/s: ${sent} sent, ${limited} refused by the rate limit`);
  const sentIds = new Set(
    ctl.got.statuses.slice(before).map((s) => /^goal (72\d\d): sent/.exec(s.message)?.[1]).filter(Boolean).map(Number));
  for (let i = 0; i < 100; i += 1) if (!sentIds.has(7200 + i)) refusedIds.push(7200 + i);

  // Read-only token: no clientPublish.
  const ro = foxglove(READ_TOKEN);
  await until(() => (ro.got.channels.length >= 7 ? true : undefined), "read-only client advertise");
  const roCh = ro.client.advertise({ topic: "uuv/depth_goal", encoding: "json", schemaName: "x" });
  ro.client.sendMessage(roCh, new TextEncoder().encode(JSON.stringify({ depth_m: 2, goal_id: 7301 })));
  refusedIds.push(7301);
  await until(() => (ro.got.statuses.length >= 2 ? true : undefined), "read-only refusals");
  check(ro.got.statuses.some((s) => /control token/.test(s.message)), "read-only advertise refused", statusText(ro.got).join(" | "));
  check(ro.got.statuses.some((s) => /not advertised/.test(s.message)), "read-only message data refused");

  // Whitelist: no other topic, no other encoding.
  {
    const n = ctl.got.statuses.length;
    ctl.client.advertise({ topic: "uuv/thrust_command", encoding: "json", schemaName: "x" });
    ctl.client.advertise({ topic: "uuv/depth_goal", encoding: "cdr", schemaName: "x" });
    await until(() => (ctl.got.statuses.length >= n + 2 ? true : undefined), "whitelist refusals");
    check(ctl.got.statuses.slice(n).some((s) => /not publishable/.test(s.message)), "advertise of uuv/thrust_command refused");
    check(ctl.got.statuses.slice(n).some((s) => /only json/.test(s.message)), "advertise with encoding cdr refused");
  }

  // Protocol errors: unknown op, unknown channel / subscription ids, duplicate subscription.
  {
    const raw = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"]);
    const texts = [];
    raw.ws.on("message", (d, isBinary) => {
      if (!isBinary) texts.push(JSON.parse(d.toString()));
    });
    raw.ws.send(JSON.stringify({ op: "launchTheMissiles" }));
    raw.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999 }] }));
    raw.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: 1 }, { id: 5, channelId: 2 }] }));
    raw.ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [77] }));
    raw.ws.send("not json");
    raw.ws.send(Buffer.from([0x09, 1, 2]));
    const statuses = () => texts.filter((t) => t.op === "status").map((t) => t.message);
    await until(() => (statuses().length >= 6 ? true : undefined), "6 protocol error statuses");
    const all = statuses().join(" | ");
    check(/unsupported op 'launchTheMissiles'/.test(all), "unknown op: status", all);
    check(/unknown channel id 999/.test(all), "unknown channel id: status");
    check(/subscription id 5 is already in use/.test(all), "duplicate subscription id: status");
    check(/unknown subscription id 77/.test(all), "unknown subscription id: status");
    check(/not a JSON object/.test(all), "not JSON: status");
    check(/unsupported binary opcode 9/.test(all), "unknown binary opcode: status");
    // Oversized message: closed with 1009.
    const code = await new Promise((resolve) => {
      raw.ws.on("close", (c) => resolve(c));
      raw.ws.send(Buffer.alloc(70 * 1024, 0x20), { binary: false });
    });
    check(code === 1009, "message beyond 64 KiB: closed with 1009", String(code));
  }

  // HTTP head beyond 8 KiB: 431.
  {
    const status = await new Promise((resolve) => {
      const sock = net.connect(PORT, "127.0.0.1", () => {
        sock.write(`GET / HTTP/1.1\r\nHost: x\r\nX-Big: ${"a".repeat(9000)}\r\n\r\n`);
      });
      let buf = "";
      sock.on("data", (d) => {
        buf += d.toString();
      });
      sock.on("close", () => resolve(Number(/^HTTP\/1\.1 (\d+)/.exec(buf)?.[1] ?? -1)));
      sock.on("error", () => resolve(-1));
    });
    check(status === 431, "HTTP head beyond 8 KiB: 431", String(status));
  }

  // 8 clients at most: ctl and ro are two; six more fit, the ninth gets 503.
  {
    const extra = [];
    for (let i = 0; i < 6; i += 1) extra.push(await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"]));
    check(extra.every((e) => e.ws), "clients 3..8 accepted", extra.map((e) => e.status).join(","));
    const ninth = await rawConnect(READ_TOKEN, ["foxglove.sdk.v1"]);
    check(ninth.status === 503, "the ninth client: HTTP 503", String(ninth.status));
    for (const e of extra) e.ws?.close();
  }

  // Abort (hold at the current depth): exempt from the rate limit, answered by the planner.
  {
    const n = ctl.got.statuses.length;
    for (let i = 0; i < 6; i += 1) send(goalCh, { depth_m: 2, goal_id: 7400 + i });
    send(abortCh, { vehicle_id: VEHICLE });
    const a = await until(() => ctl.got.statuses.slice(n).find((s) => /^abort: hold goal (\d+) sent/.test(s.message)), "abort sent");
    const holdId = Number(/hold goal (\d+)/.exec(a.message)[1]);
    await until(() => hasStatus(ctl.got, new RegExp(`^goal ${holdId}: (accepted|active|reached)`)), "hold accepted");
    let limitedNow = 0;
    for (let i = 0; i < 6; i += 1) {
      const sentNow = ctl.got.statuses.slice(n).some((s) => s.message.startsWith(`goal ${7400 + i}: sent`));
      if (!sentNow) refusedIds.push(7400 + i);
      if (!sentNow) limitedNow += 1;
    }
    check(limitedNow >= 1, "abort is exempt from the goal rate limit: sent and accepted after a rate-limited goal",
      `${limitedNow} of 6 goals rate limited`);
  }

  // A client that stops reading for STALL_S: the bridge drops its oldest data (counted), its
  // memory stays bounded, another client keeps receiving, the loop keeps stepping.
  {
    const bridgePid = findBridgePid();
    const rss0 = rssBytes(bridgePid);
    // Every channel 20 times over: megabytes within the stall, beyond any socket buffer.
    const many = [];
    for (let k = 0; k < 20; k += 1) for (const c of ctl.got.channels) many.push({ id: many.length + 1, channelId: c.id });
    const stalled = await stalledClient(many);
    const seen0 = decoded("uuv/vehicle_state").length;
    const stamp0 = decoded("uuv/vehicle_state").at(-1).v.stamp_ns;
    await sleep(STALL_S * 1000);
    const rss1 = rssBytes(bridgePid);
    const seen1 = decoded("uuv/vehicle_state").length;
    const stamp1 = decoded("uuv/vehicle_state").at(-1).v.stamp_ns;
    check(seen1 - seen0 >= 10 * STALL_S, `another client kept receiving during the stall (${seen1 - seen0} states in ${STALL_S} s)`);
    check(stamp1 > stamp0, "the stack kept running during the stall (its states advance)");
    check(rss1 - rss0 < 64 * 1024 * 1024, `bridge RSS bounded: ${(rss0 / 1e6).toFixed(1)} -> ${(rss1 / 1e6).toFixed(1)} MB`);
    stalled.destroy();
    // A client that provokes error statuses and never reads them: its control queue
    // overflows and the bridge disconnects it.
    const flooder = await stalledClient([], 30000);
    await until(() => (fs.readFileSync(path.join(WORK, "stack.log"), "utf8").includes("control queue full") ? true : undefined),
      "the bridge to disconnect the client whose control queue overflowed");
    flooder.destroy();
    check(true, "control-queue overflow: the client was disconnected");
  }

  // The stack's own values: the recording holds every VehicleState the bridge sent, equal.
  await sleep(500);
  ctl.client.close();
  ro.client.close();
  await stopStack();
  const rec = exportCsv("uuv/vehicle_state");
  const recBySeq = new Map(rec.filter((r) => r.vehicle_id === VEHICLE).map((r) => [r.seq, r]));
  const live = decoded("uuv/vehicle_state");
  let compared = 0;
  let mismatch = "";
  for (const s of live) {
    const r = recBySeq.get(String(s.v.seq));
    if (!r) continue;
    compared += 1;
    for (const f of ["stamp_ns", "depth_m", "velocity_mps", "accel_mps2", "step_k"]) {
      const a = Number(s.v[f]);
      const b = Number(r[f]);
      if (!(a === b || Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(b)))) mismatch ||= `seq ${s.v.seq} ${f}: ${a} != ${b}`;
    }
  }
  check(compared >= Math.min(20, live.length) && compared >= live.length * 0.9,
    `decoded VehicleStates found in the recording (${compared} of ${live.length})`);
  check(mismatch === "", "decoded VehicleState values equal the recording's", mismatch);
  const goals = exportCsv("uuv/depth_goal").map((r) => Number(r.goal_id));
  const leaked = refusedIds.filter((id) => goals.includes(id));
  check(leaked.length === 0, `no refused goal reached DDS (${refusedIds.length} refused)`, leaked.join(","));
  check(goals.includes(7001) && goals.includes(7002), "the accepted and the infeasible goal did reach DDS");

  // A replay: `uuv_bag play` of the recording -> a bridge of its own; the client sees the
  // recorded states, stamps and stack time. (Secured: the player has no identity of its own.)
  if (!SECURE) {
    const port2 = await freePort();
    const common = ["--domain", String(DOMAIN), "--vehicle-id", VEHICLE, "--vehicle", `${REPO}/configs/vehicles/seamor.yaml`,
      "--profiles", `${REPO}/configs/dds/profiles.xml`, "--clock", CLOCK];
    const bridge2 = spawnGroup(path.join(BIN, "uuv_bridge"), [...common, "--port", String(port2), "--token-file", tokenFile],
      "replay_bridge.log");
    const connect2 = () => new Promise((resolve) => {
      const ws = new WebSocket(`ws://127.0.0.1:${port2}/?token=${READ_TOKEN}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
      ws.on("error", () => resolve(undefined));
      ws.on("open", () => resolve(ws));
    });
    await until(async () => {
      const probe = await connect2();
      probe?.close();
      return probe ? true : undefined;
    }, "the replay bridge");
    // A new connection for the client: it must see the handshake (open) itself.
    const client2 = new FoxgloveClient({
      ws: new WebSocket(`ws://127.0.0.1:${port2}/?token=${READ_TOKEN}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
    });
    const got2 = { channels: [], messages: [], times: [] };
    client2.on("advertise", (c) => got2.channels.push(...c));
    client2.on("message", (m) => got2.messages.push(m));
    client2.on("time", (t) => got2.times.push(t.timestamp));
    await until(() => (got2.channels.length >= 7 ? true : undefined), "replay advertise");
    const vs = got2.channels.find((c) => c.topic === "uuv/vehicle_state");
    const reader2 = decoderFor(vs);
    client2.subscribe(vs.id);
    const play = spawnGroup(path.join(BIN, "uuv_bag"), ["play", recording, ...common, "--topics", "uuv/vehicle_state",
      "--wait-match", "10", "--rate", "2"], "replay_play.log");
    await until(() => (got2.messages.length >= 20 ? true : undefined), "replayed states through the bridge", 60000);
    let same = 0;
    let differ = "";
    for (const m of got2.messages) {
      const v = reader2.readMessage(m.data);
      const r = recBySeq.get(String(v.seq));
      if (r && Number(r.stamp_ns) === Number(v.stamp_ns) && Number(r.depth_m) === v.depth_m) same += 1;
      else differ ||= `seq ${v.seq}`;
    }
    check(differ === "" && same >= 20, `replay: ${same} states through the bridge equal the recording's`, differ);
    const recStamps = new Set(rec.map((r) => r.stamp_ns));
    check(got2.times.length > 0 && got2.times.every((t) => recStamps.has(String(t))), "replay: time = the recorded stack time");
    client2.close();
    await stopGroup(play);
    await stopGroup(bridge2);
  }
  if (SECURE) {
    const log = fs.readFileSync(path.join(WORK, "stack.log"), "utf8");
    check(/\[bridge\s*\].*DDS-Security on: identity 'bridge'/.test(log),
      "secured: the bridge is a DDS-Security participant with its own identity (and the goals above went through)");
  }
  const report = JSON.parse(fs.readFileSync(path.join(WORK, "bridge_report.json"), "utf8"));
  check(report.goals_refused > 0 && report.clients_accepted >= 8, "bridge report: counters", JSON.stringify(report));
  check(report.clients_overflowed >= 1, `bridge report: ${report.clients_overflowed} client(s) disconnected on overflow`);
  check(report.data_dropped > 0, `the stalled client's data was dropped (${report.data_dropped} messages)`);
}

const watchdog = setTimeout(() => {
  console.log(`FAIL the whole test took more than ${300 + STALL_S} s`);
  killStack("SIGKILL");
  process.exit(1);
}, (300 + STALL_S) * 1000);
try {
  await main();
} catch (e) {
  check(false, "test run", e.stack || String(e));
  console.log(`stack log: ${path.join(WORK, "stack.log")}`);
}
clearTimeout(watchdog);
await stopStack();
console.log(result.failures === 0 ? "all checks passed" : `${result.failures} check(s) failed`);
process.exit(result.failures === 0 ? 0 : 1);
