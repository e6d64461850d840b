// The uuv console: a Foxglove WebSocket client of uuv_bridge (same server as Foxglove and
// Lichtblick connect to). It decodes the CDR of the channels with the IDL schemas the bridge
// advertises, plots depth / velocity / thrust against the plan ahead (GET api/plan: the
// newest uuv/depth_plan evaluated on the server by uuv::core), previews a goal (GET
// api/preview: the generator's planner on the server) and publishes goals and aborts
// (clientPublish, json) when the page was opened with the control token.
"use strict";

const params = new URLSearchParams(location.search);
const token = params.get("token") || "";
const $ = (id) => document.getElementById(id);

// ---- state ------------------------------------------------------------------------------
const WINDOW_S = 120;
const series = { t: [], depth: [], velocity: [], tThrust: [], thrust: [] };
let plan = null; // api/plan answer
let preview = null; // api/preview answer, anchored at previewAt [stack s]
let previewAt = 0;
let stackTime = 0;
let canPublish = false;
let ws = null;
const channels = {}; // id -> {topic, decode}
const subs = {}; // subscription id -> channel
const goals = new Map();
const vehicles = new Set();
const counters = { messages: 0, states: 0, goals_rejected: 0, goals_aborted: 0, bridge_errors: 0, failsafes: 0 };
let goalChannel = 0;
let abortChannel = 0;

function log(text, error = false) {
  const li = document.createElement("li");
  li.textContent = `${new Date().toLocaleTimeString()} ${text}`;
  if (error) li.className = "error";
  $("log").prepend(li);
  while ($("log").children.length > 100) $("log").lastChild.remove();
}

function selectedVehicle() {
  return $("vehicle").value;
}

function addVehicle(id) {
  if (vehicles.has(id)) return;
  vehicles.add(id);
  const o = document.createElement("option");
  o.value = id;
  o.textContent = id;
  $("vehicle").append(o);
}

// ---- plots ---------------------------------------------------------------------------------
const plots = {};
function makePlot(id, label, unit) {
  if (typeof uPlot === "undefined") {
    $(id).textContent = "uPlot missing (run `make deps` and rebuild): no plot";
    return null;
  }
  return new uPlot(
    {
      title: label, width: $("plots").clientWidth - 10, height: 220,
      scales: { x: { time: false } },
      axes: [{ label: "stack time [s]" }, { label: unit }],
      // spanGaps: the three series share one x axis, each is null where the others have points.
      series: [{}, { label: "live", stroke: "#1f77b4", width: 2, spanGaps: true },
        { label: "plan", stroke: "#ff7f0e", width: 2, dash: [6, 4], spanGaps: true },
        { label: "preview", stroke: "#2ca02c", dash: [2, 3], spanGaps: true }],
    },
    [[], [], [], []],
    $(id),
  );
}

function merged(liveT, liveV, column) {
  // One x axis for live, plan (ahead) and preview; uPlot joins them with nulls.
  const pts = new Map();
  const put = (t, k, v) => {
    const key = Math.round(t * 1000) / 1000;
    if (!pts.has(key)) pts.set(key, [null, null, null]);
    pts.get(key)[k] = v;
  };
  for (let k = 0; k < liveT.length; k += 1) put(liveT[k], 0, liveV[k]);
  if (plan && plan.ok) for (const p of plan.pieces) for (const c of p.curve) put(c[0], 1, c[column]);
  if (preview && preview.ok) for (const c of preview.curve) put(previewAt + c[0], 2, c[column]);
  const xs = [...pts.keys()].sort((a, b) => a - b).filter((t) => t >= stackTime - WINDOW_S);
  return [xs, xs.map((t) => pts.get(t)[0]), xs.map((t) => pts.get(t)[1]), xs.map((t) => pts.get(t)[2])];
}

function redraw() {
  if (plots.depth) plots.depth.setData(merged(series.t, series.depth, 1));
  if (plots.velocity) plots.velocity.setData(merged(series.t, series.velocity, 2));
  if (plots.thrust) plots.thrust.setData(merged(series.tThrust, series.thrust, 3));
  $("clock").textContent = `stack time ${stackTime.toFixed(2)} s`;
  const body = $("counters").tBodies[0];
  body.innerHTML = "";
  for (const [k, v] of Object.entries(counters)) body.insertRow().append(...[k, String(v)].map(cell));
}

function cell(text) {
  const td = document.createElement("td");
  td.textContent = text;
  return td;
}

function trim(t, ...arrays) {
  while (t.length && t[0] < stackTime - WINDOW_S) {
    t.shift();
    for (const a of arrays) a.shift();
  }
}

// ---- messages --------------------------------------------------------------------------------
// In lockstep the generator republishes its plan every step (a watermark): the curve is
// fetched again only for a new decision (plan_id).
let planFetched = -1;
async function fetchPlan(planId) {
  if (planId === planFetched) return;
  planFetched = planId;
  const r = await fetch(`api/plan?token=${encodeURIComponent(token)}&vehicle_id=${encodeURIComponent(selectedVehicle())}`);
  plan = await r.json();
}

function banner(id, cls, text) {
  let el = $(id);
  if (!text) {
    if (el) el.remove();
    return;
  }
  if (!el) {
    el = document.createElement("div");
    el.id = id;
    $("banners").append(el);
  }
  el.className = cls;
  el.textContent = text;
}

function onSample(topic, m) {
  counters.messages += 1;
  if (m.vehicle_id) addVehicle(m.vehicle_id);
  if (!selectedVehicle() && m.vehicle_id) $("vehicle").value = m.vehicle_id;
  if (m.vehicle_id !== selectedVehicle()) return;
  const t = m.stamp_ns / 1e9;
  if (topic === "uuv/vehicle_state") {
    counters.states += 1;
    stackTime = Math.max(stackTime, t);
    series.t.push(t);
    series.depth.push(m.depth_m);
    series.velocity.push(m.velocity_mps);
    trim(series.t, series.depth, series.velocity);
  } else if (topic === "uuv/thrust_command") {
    series.tThrust.push(t);
    series.thrust.push(m.heave_force_n);
    trim(series.tThrust, series.thrust);
    $("mode").textContent = `mode: ${m.mode}`;
    const failsafe = String(m.mode).startsWith("FAILSAFE");
    $("mode").className = `pill ${failsafe ? "bad" : "ok"}`;
    banner("b-failsafe", "alarm", failsafe ? `controller ${m.mode}` : "");
    if (failsafe) counters.failsafes += 1;
  } else if (topic === "uuv/thruster_status") {
    banner("b-armed", "warn", m.armed ? "" : "thruster driver DISARMED");
    banner("b-neutral", "alarm", m.neutral && m.armed ? "thruster output forced NEUTRAL (command stale or lost)" : "");
  } else if (topic === "uuv/goal_status") {
    const old = goals.get(m.goal_id);
    if (!old || old.state !== m.state) {
      if (m.state === "REJECTED") counters.goals_rejected += 1;
      if (m.state === "ABORTED") counters.goals_aborted += 1;
    }
    goals.set(m.goal_id, m);
    const body = $("goals").tBodies[0];
    body.innerHTML = "";
    for (const g of [...goals.values()].slice(-12).reverse())
      body.insertRow().append(...[g.goal_id, `${g.target_depth_m.toFixed(1)} m`, g.mode, g.state, g.reason].map((x) => cell(String(x))));
  } else if (topic === "uuv/depth_plan") {
    fetchPlan(m.plan_id);
  }
}

function connect() {
  ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/?token=${encodeURIComponent(token)}`,
    ["foxglove.sdk.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => {
    $("conn").textContent = "connected";
    $("conn").className = "pill ok";
  };
  ws.onclose = (e) => {
    $("conn").textContent = `disconnected (${e.code}) - retrying`;
    $("conn").className = "pill bad";
    setTimeout(connect, 2000);
  };
  ws.onmessage = (e) => {
    if (typeof e.data === "string") {
      const m = JSON.parse(e.data);
      if (m.op === "serverInfo") {
        canPublish = m.capabilities.includes("clientPublish");
        $("b-send").title = canPublish ? "" : "open the console with the control token to send";
        if (canPublish) {
          goalChannel = 1;
          abortChannel = 2;
          ws.send(JSON.stringify({ op: "advertise", channels: [
            { id: goalChannel, topic: "uuv/depth_goal", encoding: "json", schemaName: "uuv_bridge/Goal" },
            { id: abortChannel, topic: "uuv/abort", encoding: "json", schemaName: "uuv_bridge/Abort" }] }));
        }
        $("b-abort").disabled = !canPublish;
      } else if (m.op === "advertise") {
        const list = [];
        for (const c of m.channels) {
          try {
            channels[c.id] = { topic: c.topic, decode: makeDecoder(parseIdl(c.schema), c.schemaName) };
            const sid = Object.keys(subs).length + 1;
            subs[sid] = channels[c.id];
            list.push({ id: sid, channelId: c.id });
          } catch (err) {
            log(`${c.topic}: schema not understood: ${err}`, true);
          }
        }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: list }));
      } else if (m.op === "status") {
        if (m.level === 2) counters.bridge_errors += 1;
        log(m.message, m.level === 2);
      }
      return;
    }
    const v = new DataView(e.data);
    const op = v.getUint8(0);
    if (op === 1) {
      const ch = subs[v.getUint32(1, true)];
      if (!ch) return;
      try {
        onSample(ch.topic, ch.decode(new Uint8Array(e.data, 13)));
      } catch (err) {
        log(`${ch.topic}: undecodable: ${err}`, true);
      }
    } else if (op === 2) {
      stackTime = Math.max(stackTime, Number(v.getBigUint64(1, true)) / 1e9);
    }
  };
}

function goalFields() {
  const g = { vehicle_id: selectedVehicle(), depth_m: Number($("g-depth").value), mode: $("g-mode").value };
  if (g.mode === "timed") g.arrival_time_s = Number($("g-arrival").value);
  return g;
}

function send(channel, obj) {
  const body = new TextEncoder().encode(JSON.stringify(obj));
  const frame = new Uint8Array(5 + body.length);
  frame[0] = 1;
  new DataView(frame.buffer).setUint32(1, channel, true);
  frame.set(body, 5);
  ws.send(frame);
}

$("b-preview").onclick = async () => {
  const g = goalFields();
  const q = new URLSearchParams({ token, vehicle_id: g.vehicle_id, depth_m: String(g.depth_m), mode: g.mode });
  if (g.arrival_time_s !== undefined) q.set("arrival_time_s", String(g.arrival_time_s));
  preview = await (await fetch(`api/preview?${q}`)).json();
  previewAt = stackTime;
  if (preview.ok) {
    $("preview").textContent = `arrival ${preview.arrival_s.toFixed(2)} s after the start\n` +
      `peak thrust ${preview.peak_thrust_n.toFixed(1)} N\nenergy ${preview.energy_j.toFixed(0)} J\n` +
      `from ${preview.from.depth_m.toFixed(2)} m at ${preview.from.velocity_mps.toFixed(2)} m/s`;
  } else {
    $("preview").textContent = `infeasible: ${preview.reason}`;
  }
  $("preview").dataset.arrival = preview.ok ? String(preview.arrival_s) : "";
  $("b-send").disabled = !(preview.ok && canPublish);
};
$("b-send").onclick = () => {
  send(goalChannel, goalFields());
  $("b-send").disabled = true;
};
$("b-abort").onclick = () => send(abortChannel, { vehicle_id: selectedVehicle() });
$("vehicle").onchange = () => {
  for (const a of Object.values(series)) a.length = 0;
  goals.clear();
  plan = null;
  planFetched = -1;
};

plots.depth = makePlot("plot-depth", "depth", "m (down)");
plots.velocity = makePlot("plot-velocity", "velocity", "m/s (down)");
plots.thrust = makePlot("plot-thrust", "heave thrust", "N");
connect();
setInterval(redraw, 200);
