// What the Node tests of uuv_bridge share: arguments, checks, and a sim stack (--clock
// lockstep, the default, or realtime)
// (uuv_launch: recorder, generator, controller, plant simulator, bridge on a free port with
// fresh tokens) started in its own process group and killed (TERM, then KILL) on every exit.
import { spawn, spawnSync } from "node:child_process";
import { randomBytes } from "node:crypto";
import fs from "node:fs";
import net from "node:net";
import path from "node:path";

// ---- arguments ------------------------------------------------------------------------
export const argv = process.argv.slice(2);
export const arg = (name, fallback) => {
  const i = argv.indexOf(`--${name}`);
  return i >= 0 ? argv[i + 1] : fallback;
};
export const BIN = path.resolve(arg("bin"));
export const REPO = path.resolve(arg("repo"));
export const DOMAIN = Number(arg("domain", "190"));
export const WORK = path.resolve(arg("work", "/tmp/uuv_bridge_test"));
export const VEHICLE = "bridge-test";
export const CLOCK = arg("clock", "lockstep"); // or realtime
export const READ_TOKEN = randomBytes(16).toString("hex");
export const CONTROL_TOKEN = randomBytes(16).toString("hex");

export const result = { failures: 0 };
export function check(ok, what, detail = "") {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}${!ok && detail ? `: ${detail}` : ""}`);
  if (!ok) result.failures += 1;
  return ok;
}
export const show = (v) => JSON.stringify(v, (_k, x) => (typeof x === "bigint" ? x.toString() : x));
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Resolves with the first value `probe()` returns that is not undefined, polling; rejects
/// with `what` after `ms` (a generous bound: no timing is asserted, only that it happens).
export async function until(probe, what, ms = 60000) {
  const end = Date.now() + ms;
  for (;;) {
    const v = await probe();
    if (v !== undefined && v !== false) return v;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await sleep(50);
  }
}

// ---- the stack --------------------------------------------------------------------------
fs.rmSync(WORK, { recursive: true, force: true });
fs.mkdirSync(WORK, { recursive: true });
export const tokenFile = path.join(WORK, "tokens");
fs.writeFileSync(tokenFile, `read: ${READ_TOKEN}\ncontrol: ${CONTROL_TOKEN}\n`, { mode: 0o600 });

export async function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer();
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}
export const PORT = await freePort();
export const recording = path.join(WORK, "run.mcap");
const common = (name) => `[--domain, "\${domain_id}", --vehicle-id, "\${vehicle_id}", --vehicle, "\${vehicle}",
           --profiles, "\${profiles}", --clock, "\${clock}", --rate, "\${control_rate_hz}"`;
const launchYaml = `# written by tests/bridge/node/harness.mjs
domain_id: ${DOMAIN}
vehicle_id: ${VEHICLE}
vehicle: ${REPO}/configs/vehicles/seamor.yaml
profiles: ${REPO}/configs/dds/profiles.xml
clock: ${CLOCK}
control_rate_hz: 100
services:
  - name: recorder
    exec: uuv_bag
    args: [record, -o, "${recording}", --domain, "\${domain_id}", --vehicle, "\${vehicle}",
           --profiles, "\${profiles}", --clock, "\${clock}", --rate, "\${control_rate_hz}"]
  - name: trajectory_generator
    exec: uuv_trajectory_generator
    args: ${common()}]
  - name: controller
    exec: uuv_controller
    args: ${common()}]
  - name: plant_simulator
    exec: uuv_plant_simulator
    args: ${common()}, --arm, --arm-delay, "0.5"]
  - name: bridge
    exec: uuv_bridge
    args: ${common()}, --port, "${PORT}", --token-file, "${tokenFile}",
           --allow-origin, "http://console.example", --report, "${WORK}/bridge_report.json"]
`;
const launchFile = path.join(WORK, "launch.yaml");
fs.writeFileSync(launchFile, launchYaml);
// --secure: a fresh keystore (configs/security/policy.yaml, the bridge's identity included);
// every service authenticates as its launch name.
export const SECURE = process.argv.includes("--secure");
const env = { ...process.env };
delete env.UUV_SECURITY;
if (SECURE) {
  const keystore = path.join(WORK, "keystore");
  for (const args of [["init", keystore, "--policy", `${REPO}/configs/security/policy.yaml`], ["add", keystore, "--all"]]) {
    const r = spawnSync(path.join(BIN, "uuv_keys"), args, { encoding: "utf8" });
    if (r.status !== 0) throw new Error(`uuv_keys ${args.join(" ")}: ${r.stderr}`);
  }
  env.UUV_SECURITY = keystore;
}
const stackLog = fs.openSync(path.join(WORK, "stack.log"), "w");
const stack = spawn(path.join(BIN, "uuv_launch"), [launchFile], {
  detached: true, // its own process group: killed as a whole below
  stdio: ["ignore", stackLog, stackLog],
  env,
});
let stackExited = false;
stack.on("exit", () => {
  stackExited = true;
});
export function killStack(signal) {
  if (stackExited) return;
  try {
    process.kill(-stack.pid, signal);
  } catch {
    // already gone
  }
}
export async function stopStack() {
  killStack("SIGTERM");
  const end = Date.now() + 20000;
  while (!stackExited && Date.now() < end) await sleep(100);
  killStack("SIGKILL");
}
const others = [];
/// Another process of the test, in its own process group, killed with the stack.
export function spawnGroup(cmd, args, logName) {
  const log = fs.openSync(path.join(WORK, logName), "w");
  const p = spawn(cmd, args, { detached: true, stdio: ["ignore", log, log] });
  p.exited = false;
  p.on("exit", () => {
    p.exited = true;
  });
  others.push(p);
  return p;
}
export async function stopGroup(p) {
  const kill = (sig) => {
    try {
      if (!p.exited) process.kill(-p.pid, sig);
    } catch {
      // already gone
    }
  };
  kill("SIGTERM");
  const end = Date.now() + 10000;
  while (!p.exited && Date.now() < end) await sleep(100);
  kill("SIGKILL");
}
process.on("exit", () => {
  killStack("SIGKILL");
  for (const p of others) {
    try {
      if (!p.exited) process.kill(-p.pid, "SIGKILL");
    } catch {
      // already gone
    }
  }
});
for (const s of ["SIGINT", "SIGTERM"])
  process.on(s, () => {
    killStack("SIGKILL");
    process.exit(1);
  });

