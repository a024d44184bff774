// Independent check of antiswing-record's MCAP files with @mcap/core (not the project's reader):
// record what the test publisher sends, then
//  - McapStreamReader (chunk CRCs validated) over every record: record types, order, magic;
//  - McapIndexedReader: summary CRC, statistics, chunk indexes and message indexes point at
//    the records they describe, indexed reading returns every message;
//  - counts equal to what was published, every message's CDR decoded (@foxglove/cdr) equal to
//    the published values, publish time = timestamp_sample;
//  - a SIGKILLed recorder: readable up to its last complete chunk; repair completes it.
//   node mcap_verify.mjs --record BIN --publisher BIN --dir DIR --domain N
import fs from "node:fs";
import path from "node:path";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import {
  check,
  checkSafety,
  checkSetpoint,
  checkVehicleState,
  decodeSafety,
  decodeSetpoint,
  decodeVehicleState,
  eq,
  exitCode,
  parseArgs,
  start,
  waitFor,
  waitForOutput,
} from "./common.mjs";

const args = parseArgs();
const dir = args.dir;
fs.mkdirSync(dir, { recursive: true });
const decompressHandlers = { zstd: (data, size) => zstdDecompress(data, new Uint8Array(Number(size))) };

/// Every record of `bytes` through the stream reader; throws on any invalid record.
function streamRecords(bytes) {
  const reader = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  return { records, done: reader.done() };
}

function messageCount(file) {
  try {
    return streamRecords(fs.readFileSync(file)).records.filter((r) => r.type === "Message").length;
  } catch {
    return 0;  // the file may be mid-write; the next poll reads it again
  }
}

function checkMessages(records, expected) {
  const schemas = new Map(), channels = new Map(), byTopic = new Map();
  for (const r of records) {
    if (r.type === "Schema") schemas.set(r.id, r);
    if (r.type === "Channel") {
      check(schemas.has(r.schemaId), `channel ${r.topic} before its schema`);
      channels.set(r.id, r);
      if (!byTopic.has(r.topic)) byTopic.set(r.topic, []);
    }
    if (r.type === "Message") {
      check(channels.has(r.channelId), `message on channel ${r.channelId} before the channel`);
      byTopic.get(channels.get(r.channelId).topic).push(r);
    }
  }
  for (const ch of channels.values()) {
    const s = schemas.get(ch.schemaId);
    eq(s.encoding, "omgidl", `schema encoding of ${ch.topic}`);
    eq(ch.messageEncoding, "cdr", `message encoding of ${ch.topic}`);
    const text = new TextDecoder().decode(s.data);
    const short = s.name.split("::").pop();
    check(text.includes(`struct ${short}`) && text.includes("module antiswing"), `IDL text of ${s.name}`);
    check(!text.includes("#include"), `includes of ${s.name} resolved`);
  }
  for (const [topic, n] of Object.entries(expected)) eq(byTopic.get(topic)?.length, n, `messages on ${topic}`);
  const ks = byTopic.get("vehicle/state").map((m) => {
    const s = decodeVehicleState(m.data);
    eq(m.publishTime, s.timestamp_sample, "publish time = timestamp_sample");
    check(m.logTime > 0n, "log time set");
    return checkVehicleState(s);
  });
  ks.forEach((k, i) => eq(k, i, "vehicle/state in order, none missing"));
  byTopic.get("setpoint").forEach((m) => checkSetpoint(decodeSetpoint(m.data)));
  byTopic.get("safety/status").forEach((m, i) => eq(checkSafety(decodeSafety(m.data)), 10 * i, "safety/status order"));
  return { schemas, channels, byTopic };
}

async function checkIndexed(bytes, streamed) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });  // validates the summary CRC
  const msgs = streamed.records.filter((r) => r.type === "Message");
  const chunks = streamed.records.filter((r) => r.type === "Chunk");
  const st = reader.statistics;
  check(st, "statistics record");
  eq(st.messageCount, BigInt(msgs.length), "statistics message count");
  eq(st.chunkCount, chunks.length, "statistics chunk count");
  eq(st.channelCount, reader.channelsById.size, "statistics channel count");
  eq(st.schemaCount, reader.schemasById.size, "statistics schema count");
  for (const [id, n] of st.channelMessageCounts) {
    eq(n, BigInt(msgs.filter((m) => m.channelId === id).length), `statistics count of channel ${id}`);
  }
  const logTimes = msgs.map((m) => m.logTime);
  eq(st.messageStartTime, logTimes.reduce((a, b) => (b < a ? b : a)), "statistics start time");
  eq(st.messageEndTime, logTimes.reduce((a, b) => (b > a ? b : a)), "statistics end time");
  for (const op of [0x03, 0x04, 0x0b, 0x08]) check(reader.summaryOffsetsByOpcode.has(op), `summary offset for opcode ${op}`);
  eq(reader.chunkIndexes.length, chunks.length, "one chunk index per chunk");
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  reader.chunkIndexes.forEach((ci, i) => {
    const at = Number(ci.chunkStartOffset);
    eq(bytes[at], 0x06, `chunk index ${i} points at a Chunk record`);
    eq(view.getBigUint64(at + 1, true) + 9n, ci.chunkLength, `chunk index ${i} length`);
    eq(ci.messageStartTime, chunks[i].messageStartTime, `chunk index ${i} start time`);
    eq(ci.messageEndTime, chunks[i].messageEndTime, `chunk index ${i} end time`);
    eq(ci.uncompressedSize, chunks[i].uncompressedSize, `chunk index ${i} uncompressed size`);
    eq(ci.compression, chunks[i].compression, `chunk index ${i} compression`);
    let len = 0n;
    for (const [, off] of ci.messageIndexOffsets) {
      eq(bytes[Number(off)], 0x07, `chunk ${i}: message index offset points at a MessageIndex record`);
      len += view.getBigUint64(Number(off) + 1, true) + 9n;
    }
    eq(len, ci.messageIndexLength, `chunk ${i}: message index length`);
    eq(ci.chunkStartOffset + ci.chunkLength, [...ci.messageIndexOffsets.values()].reduce((a, b) => (b < a ? b : a)),
       `chunk ${i}: message indexes follow the chunk`);
  });
  let n = 0;
  let last = 0n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    check(m.logTime >= last, "indexed read in log-time order");
    last = m.logTime;
    n++;
  }
  eq(n, msgs.length, "indexed read returns every message");
  const types = new Set(streamed.records.map((r) => r.type));
  for (const t of ["Header", "Schema", "Channel", "Chunk", "Message", "MessageIndex", "DataEnd", "Statistics",
                   "ChunkIndex", "SummaryOffset", "Footer"]) {
    check(types.has(t), `record type ${t} present`);
  }
  return reader;
}

async function complete() {
  const file = path.join(dir, "run.mcap");
  const rec = start([args.record, "record", "--domain", args.domain, "--out", file], "recorder");
  await waitForOutput(rec, "ready", 20000);
  const pub = start([args.publisher, "--domain", args.domain, "--count", "200", "--rate", "500"], "publisher");
  eq(await exitCode(pub, 30000), 0, `publisher exit (${pub.err})`);
  await waitFor(() => messageCount(file) >= 221, 10000, "221 messages in the recording's chunks");
  process.kill(rec.pid, "SIGTERM");
  eq(await exitCode(rec, 10000), 0, `recorder exit (${rec.err})`);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const streamed = streamRecords(bytes);
  check(streamed.done, "stream reader reached the footer and trailing magic");
  eq(streamed.records[0].type, "Header", "first record");
  eq(streamed.records.at(-1).type, "Footer", "last record");
  const { channels } = checkMessages(streamed.records, { "vehicle/state": 200, setpoint: 1, "safety/status": 20 });
  const indexed = await checkIndexed(bytes, streamed);
  eq(indexed.channelsById.size, channels.size, "summary channels = data channels");
  console.log(`ok: ${file}: ${streamed.records.length} records, ${indexed.chunkIndexes.length} chunks, every record valid, summary and indexes consistent`);
}

async function killed() {
  const file = path.join(dir, "killed.mcap");
  const cfg = path.join(dir, "recording.yaml");
  fs.writeFileSync(cfg, "chunk_period_s: 0.05\n");
  const rec = start([args.record, "record", "--domain", args.domain, "--config", cfg, "--out", file, "--topics",
                     "vehicle/state,setpoint,safety/status"], "recorder");
  await waitForOutput(rec, "ready", 20000);
  const pub = start([args.publisher, "--domain", args.domain, "--count", "150", "--rate", "500"], "publisher");
  eq(await exitCode(pub, 30000), 0, `publisher exit (${pub.err})`);
  await waitFor(() => messageCount(file) >= 166, 10000, "166 messages in complete chunks");
  process.kill(rec.pid, "SIGKILL");
  eq(await exitCode(rec, 5000), 137, "recorder killed");
  const bytes = new Uint8Array(fs.readFileSync(file));
  const streamed = streamRecords(bytes);
  check(!streamed.done, "a killed recording has no footer");
  checkMessages(streamed.records, { "vehicle/state": 150, setpoint: 1, "safety/status": 15 });
  // Cut inside the file: the stream reader still returns every record before the cut.
  const cut = streamRecords(bytes.subarray(0, Math.floor(bytes.length / 2)));
  check(cut.records.filter((r) => r.type === "Message").length > 0, "half a file still has messages");
  const fixed = path.join(dir, "fixed.mcap");
  const rep = start([args.record, "repair", file, "--out", fixed], "repair");
  eq(await exitCode(rep, 10000), 0, `repair exit (${rep.err})`);
  const fb = new Uint8Array(fs.readFileSync(fixed));
  const fs2 = streamRecords(fb);
  check(fs2.done, "repaired file is complete");
  checkMessages(fs2.records, { "vehicle/state": 150, setpoint: 1, "safety/status": 15 });
  await checkIndexed(fb, fs2);
  console.log(`ok: killed recording readable up to its last chunk (${streamed.records.length} records); repair wrote a valid summary`);
}

try {
  await complete();
  await killed();
  process.exit(0);
} catch (e) {
  console.error(`FAIL: ${e.stack ?? e}`);
  process.exit(1);
}
