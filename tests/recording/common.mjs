// Shared helpers of the independent-reader tests: child processes that are always killed
// (by pid) when the test ends, waits with timeouts, and the values the test publisher
// (components/recording/node/test/test_publisher.cpp) sends, decoded with @foxglove/cdr.
import { spawn } from "node:child_process";
import { CdrReader } from "@foxglove/cdr";

const children = new Set();
function killAll() {
  for (const c of children) {
    if (c.exitCode === null && c.signalCode === null) {
      try {
        process.kill(c.pid, "SIGKILL");
      } catch {}
    }
  }
}
process.on("exit", killAll);
for (const sig of ["SIGINT", "SIGTERM"]) process.on(sig, () => process.exit(1));

export function fail(msg) {
  throw new Error(msg);
}
export function check(cond, msg) {
  if (!cond) fail(msg);
}
export function eq(a, b, msg) {
  if (a !== b) fail(`${msg}: got ${a}, expected ${b}`);
}

/// Starts argv; .out / .err collect its output; .exited resolves with the exit code (or 128+signal).
export function start(argv, name) {
  const c = spawn(argv[0], argv.slice(1), { stdio: ["ignore", "pipe", "pipe"] });
  children.add(c);
  c.out = "";
  c.err = "";
  c.name = name;
  c.stdout.on("data", (d) => (c.out += d));
  c.stderr.on("data", (d) => (c.err += d));
  c.exited = new Promise((resolve) =>
    c.on("exit", (code, signal) => resolve(code ?? 128 + ({ SIGKILL: 9, SIGTERM: 15 }[signal] ?? 0))),
  );
  return c;
}

export async function waitFor(cond, timeoutMs, what) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await cond();
    if (v) return v;
    if (Date.now() > end) fail(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 20));
  }
}

export async function waitForOutput(child, needle, timeoutMs) {
  await waitFor(() => child.out.includes(needle) || child.exitCode !== null, timeoutMs, `'${needle}' from ${child.name}`);
  check(child.out.includes(needle), `${child.name} exited (${child.exitCode}) before '${needle}': ${child.err}`);
}

export async function exitCode(child, timeoutMs) {
  let timer;
  const t = new Promise((resolve) => (timer = setTimeout(() => resolve("timeout"), timeoutMs)));
  const code = await Promise.race([child.exited, t]);
  clearTimeout(timer);
  if (code === "timeout") fail(`${child.name} did not exit within ${timeoutMs} ms`);
  return code;
}

export function parseArgs() {
  const a = {};
  for (let i = 2; i < process.argv.length; i += 2) a[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
  return a;
}

// ---- what the test publisher sends
export const T0 = 1_000_000_000n;
export const stateTs = (k) => T0 + 4_000_000n * BigInt(k);

/// vehicle/state CDR -> fields (antiswing::msg::VehicleState, idl/vehicle_state.idl).
export function decodeVehicleState(bytes) {
  const r = new CdrReader(bytes);
  const s = { timestamp_sample: r.uint64(), timestamp: r.uint64(), q: [], qd: [] };
  for (let i = 0; i < 8; i++) s.q.push(r.float64());
  for (let i = 0; i < 8; i++) s.qd.push(r.float64());
  s.pose_valid = r.uint8();
  s.swing_valid = r.uint8();
  s.valid = r.uint8();
  check(r.decodedBytes <= bytes.byteLength, "VehicleState overrun");
  return s;
}

/// k of a vehicle/state sample, after checking every field against the publisher's formula.
export function checkVehicleState(s) {
  const k = Number((s.timestamp_sample - T0) / 4_000_000n);
  eq(s.timestamp_sample, stateTs(k), "timestamp_sample on the 4 ms grid");
  eq(s.timestamp, s.timestamp_sample + 1000n, `timestamp of state ${k}`);
  for (let i = 0; i < 8; i++) {
    eq(s.q[i], 0.1 * i + 0.001 * k, `q[${i}] of state ${k}`);
    eq(s.qd[i], -(0.1 * i + 0.001 * k), `qd[${i}] of state ${k}`);
  }
  const v = k % 2 === 0 ? 1 : 0;
  eq(s.pose_valid, v, `pose_valid of state ${k}`);
  eq(s.swing_valid, v, `swing_valid of state ${k}`);
  eq(s.valid, v, `valid of state ${k}`);
  return k;
}

export function decodeSetpoint(bytes) {
  const r = new CdrReader(bytes);
  return { timestamp_sample: r.uint64(), timestamp: r.uint64(), p: [r.float64(), r.float64(), r.float64()], psi: r.float64() };
}

export function checkSetpoint(s) {
  eq(s.timestamp_sample, T0, "setpoint timestamp_sample");
  eq(s.p[0], 0.5, "setpoint x");
  eq(s.p[1], -0.25, "setpoint y");
  eq(s.p[2], 1.0, "setpoint z");
  eq(s.psi, 0.125, "setpoint psi");
}

export function decodeSafety(bytes) {
  const r = new CdrReader(bytes);
  // idl/safety_status.idl, field by field (CdrReader aligns each primitive to its size).
  const s = { timestamp_sample: r.uint64(), timestamp: r.uint64(), state: r.uint8(), previous_state: r.uint8() };
  s.violated_rules = r.uint32();
  s.cause_rules = r.uint32();
  s.worst_rule = r.uint8();
  s.worst_value = r.float64();
  s.worst_limit = r.float64();
  s.transitions = r.uint32();
  s.non_finite_samples = r.uint64();
  const chars = r.uint8Array(96);
  const end = chars.indexOf(0);
  s.reason = new TextDecoder().decode(chars.subarray(0, end < 0 ? 96 : end));
  return s;
}

export function checkSafety(s) {
  const k = Number((s.timestamp_sample - T0) / 4_000_000n);
  eq(k % 10, 0, "safety/status on every 10th state");
  eq(s.state, (k / 10) % 4, `safety state ${k}`);
  eq(s.violated_rules, k, `violated_rules ${k}`);
  eq(s.reason, `rule ${k}`, `reason ${k}`);
  return k;
}
