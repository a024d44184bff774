// Independent check of the live view (antiswing-record view) with @foxglove/ws-protocol's
// FoxgloveClient over the `ws` WebSocket package: channels with their omgidl schemas,
// subscribe, messages decoded (@foxglove/cdr) equal to what was published; client publish
// refused on a topic that is not allowed, accepted on sim/command (and seen on DDS); a
// malformed message is answered with a status message while other clients keep being served.
//   node ws_verify.mjs --record BIN --publisher BIN --domain N
import { CdrWriter } from "@foxglove/cdr";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import {
  check,
  checkSafety,
  checkVehicleState,
  decodeSafety,
  decodeVehicleState,
  eq,
  exitCode,
  parseArgs,
  start,
  waitFor,
  waitForOutput,
} from "./common.mjs";

const { FoxgloveClient } = wsProtocol;
const args = parseArgs();

function connect(url) {
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const c = { client, channels: [], statuses: [], messages: [], serverInfo: null, open: false };
  client.on("open", () => (c.open = true));
  client.on("serverInfo", (i) => (c.serverInfo = i));
  client.on("advertise", (chs) => c.channels.push(...chs));
  client.on("status", (s) => c.statuses.push(s));
  client.on("message", (m) => c.messages.push(m));
  client.on("error", (e) => c.statuses.push({ level: -1, message: String(e) }));
  return c;
}

function simCommandCdr(id) {
  const w = new CdrWriter();  // CDR_LE, the XCDR1 encapsulation
  w.uint64(123n);
  w.uint64(456n);
  w.uint32(id);
  w.uint8(0);  // SIM_PUSH
  [1.25, -0.5, 0].forEach((v) => w.float64(v));
  w.float64(0.75);
  [0, 0, 0].forEach((v) => w.float64(v));
  return w.data;
}

async function main() {
  const topics = "vehicle/state,setpoint,safety/status,sim/command";
  const view = start([args.record, "view", "--domain", args.domain, "--port", "0", "--client-publish", "--topics", topics],
                     "view");
  await waitForOutput(view, "ready", 20000);
  const port = /ws:\/\/127\.0\.0\.1:(\d+)/.exec(view.out)[1];
  const url = `ws://127.0.0.1:${port}`;
  const listener = start([args.publisher, "--domain", args.domain, "--listen-sim-command", "60"], "sim/command listener");
  await waitForOutput(listener, "ready", 20000);

  // Subprotocol required.
  const plain = new WebSocket(url);
  const refused = await new Promise((resolve) => {
    plain.on("open", () => resolve(false));
    plain.on("error", () => resolve(true));
    plain.on("unexpected-response", () => resolve(true));
  });
  check(refused, "a client without the foxglove.websocket.v1 subprotocol is refused");

  const a = connect(url);
  await waitFor(() => a.serverInfo && a.channels.length === 4, 10000, "serverInfo and 4 channels");
  check(a.serverInfo.capabilities.includes("clientPublish"), "clientPublish capability when enabled");
  for (const ch of a.channels) {
    eq(ch.encoding, "cdr", `encoding of ${ch.topic}`);
    eq(ch.schemaEncoding, "omgidl", `schema encoding of ${ch.topic}`);
    check(ch.schema.includes(`struct ${ch.schemaName.split("::").pop()}`), `schema text of ${ch.topic}`);
  }
  const byTopic = Object.fromEntries(a.channels.map((c) => [c.topic, c]));
  eq(byTopic["vehicle/state"].schemaName, "antiswing::msg::VehicleState", "schemaName");
  const subState = a.client.subscribe(byTopic["vehicle/state"].id);
  const subSafety = a.client.subscribe(byTopic["safety/status"].id);

  const count = 300;
  const pub = start([args.publisher, "--domain", args.domain, "--count", String(count), "--rate", "250"], "publisher");
  await waitFor(() => a.messages.length > 20, 20000, "first messages on client A");

  // A second client sends malformed messages: each answered with an error status; A goes on.
  const b = connect(url);
  await waitFor(() => b.serverInfo, 10000, "client B serverInfo");
  // FoxgloveClient only sends well-formed messages: a raw socket sends the malformed ones.
  const c = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const cText = [];
  c.on("message", (data, isBinary) => !isBinary && cText.push(JSON.parse(data.toString())));
  await new Promise((resolve, reject) => (c.on("open", resolve), c.on("error", reject)));
  const before = a.messages.length;
  c.send("{this is not json");
  c.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: "x", channelId: 1 }] }));
  c.send(Buffer.from([0x07, 0x01]));
  await waitFor(() => cText.filter((m) => m.op === "status").length >= 3, 10000, "3 status replies to malformed messages");
  for (const s of cText.filter((m) => m.op === "status")) eq(s.level, 2, `status level of '${s.message}'`);
  await waitFor(() => a.messages.length > before + 10, 10000, "client A still served after the malformed messages");

  // Client publish: refused on actuators/motors, accepted on sim/command.
  const motors = a.client.advertise({ topic: "actuators/motors", encoding: "cdr", schemaName: "antiswing::msg::MotorCommand" });
  await waitFor(() => a.statuses.some((s) => s.message.includes("actuators/motors")), 10000, "refusal of actuators/motors");
  eq(a.statuses.find((s) => s.message.includes("actuators/motors")).level, 2, "refusal is an error status");
  a.client.sendMessage(motors, new Uint8Array([0, 1, 0, 0, 1, 2, 3, 4]));
  await waitFor(() => a.statuses.some((s) => s.message.includes("refused")), 10000, "publish on a refused channel refused");
  const cmd = a.client.advertise({ topic: "sim/command", encoding: "cdr", schemaName: "antiswing::msg::SimCommand" });
  a.client.sendMessage(cmd, simCommandCdr(7));
  await waitForOutput(listener, "sim_command 7 0 1.25 -0.5 0 0.75", 10000);
  a.client.sendMessage(cmd, new Uint8Array([0, 1, 0, 0, 9]));  // not a SimCommand
  await waitFor(() => a.statuses.some((s) => s.message.includes("not a SimCommand")), 10000, "short SimCommand refused");

  eq(await exitCode(pub, 30000), 0, `publisher exit (${pub.err})`);
  const states = () => a.messages.filter((m) => m.subscriptionId === subState);
  await waitFor(() => states().length >= count, 10000, `${count} vehicle/state messages on client A`);
  const ks = states().map((m) => {
    const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength);
    return checkVehicleState(decodeVehicleState(bytes));
  });
  ks.forEach((k, i) => eq(k, i, "vehicle/state in order, none missing or repeated"));
  const safety = a.messages.filter((m) => m.subscriptionId === subSafety);
  eq(safety.length, count / 10, "safety/status messages");
  safety.forEach((m) => checkSafety(decodeSafety(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength))));
  a.client.unsubscribe(subState);

  a.client.close();
  b.client.close();
  c.close();
  process.kill(view.pid, "SIGTERM");
  eq(await exitCode(view, 10000), 0, `view exit (${view.err})`);
  process.kill(listener.pid, "SIGTERM");
  await exitCode(listener, 10000);
  console.log(`ok: live view: ${a.channels.length} channels with omgidl schemas, ${ks.length} states and ${safety.length} ` +
              "safety messages decoded equal to the published ones, refused/accepted client publishes, status on malformed input");
}

try {
  await main();
  process.exit(0);
} catch (e) {
  console.error(`FAIL: ${e.stack ?? e}`);
  process.exit(1);
}
