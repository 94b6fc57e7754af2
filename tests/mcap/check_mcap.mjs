// Reads an MCAP file back with @mcap/core, a reader independent of surgauto's writer, and prints
// what it found as one JSON object: per-channel message counts, chunks, schemas.
//
//   node check_mcap.mjs FILE.mcap [--expect /topic=N,/other=M]
//
// It opens the file with McapIndexedReader (the Footer, the summary, the summary CRC and the
// chunk indexes must be right to get anywhere), reads every message through the chunk and message
// indexes with the chunk CRCs checked, checks the data section CRC, reads the whole file a
// second time in order with McapStreamReader (every record parsed, every CRC checked), checks
// that both passes and the Statistics record agree, and JSON-parses every message and checks it
// against its channel's JSON schema (the keywords the schemas use: type, properties, items,
// oneOf/const). Exit 0 when every check passes, 1 otherwise (the first failure on stderr).
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress } from "fzstd";

function fail(message) {
  process.stderr.write(`check_mcap: ${message}\n`);
  process.exit(1);
}

const args = process.argv.slice(2);
if (args.length < 1) fail("usage: node check_mcap.mjs FILE.mcap [--expect /topic=N,...]");
const path = args[0];
let expected = null;
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--expect" && i + 1 < args.length) {
    expected = {};
    for (const pair of args[++i].split(",")) {
      const [topic, n] = pair.split("=");
      if (!topic || !/^[0-9]+$/.test(n ?? "")) fail(`--expect: '${pair}' is not /topic=N`);
      expected[topic] = Number(n);
    }
  } else fail(`unknown argument '${args[i]}'`);
}

const bytes = new Uint8Array(await readFile(path));
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => {
    const end = offset + size;
    if (end > BigInt(bytes.byteLength)) throw new Error(`read past the end: ${offset} + ${size}`);
    return bytes.subarray(Number(offset), Number(end));
  },
};
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

// A JSON schema check for the keywords surgauto's schemas use. Returns "" or what is wrong.
function validate(value, schema, where) {
  if (schema.oneOf) {
    const ok = schema.oneOf.some((s) => validate(value, s, where) === "");
    return ok ? "" : `${where}: ${JSON.stringify(value)} matches none of oneOf`;
  }
  if ("const" in schema && value !== schema.const) return `${where}: expected ${schema.const}`;
  const t = schema.type;
  if (t === "object") {
    if (typeof value !== "object" || value === null || Array.isArray(value)) return `${where}: expected an object`;
    for (const key of schema.required ?? []) if (!(key in value)) return `${where}: missing '${key}'`;
    for (const [key, sub] of Object.entries(schema.properties ?? {}))
      if (key in value) {
        const e = validate(value[key], sub, `${where}.${key}`);
        if (e) return e;
      }
  } else if (t === "array") {
    if (!Array.isArray(value)) return `${where}: expected an array`;
    for (let i = 0; i < value.length && schema.items; ++i) {
      const e = validate(value[i], schema.items, `${where}[${i}]`);
      if (e) return e;
    }
  } else if (t === "number") {
    if (typeof value !== "number" || !Number.isFinite(value)) return `${where}: expected a finite number`;
  } else if (t === "integer") {
    if (!Number.isInteger(value)) return `${where}: expected an integer`;
    if (schema.minimum !== undefined && value < schema.minimum) return `${where}: below ${schema.minimum}`;
    if (schema.maximum !== undefined && value > schema.maximum) return `${where}: above ${schema.maximum}`;
  } else if (t === "string") {
    if (typeof value !== "string") return `${where}: expected a string`;
  } else if (t === "boolean") {
    if (typeof value !== "boolean") return `${where}: expected a boolean`;
  }
  return "";
}

let reader;
try {
  reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
} catch (e) {
  fail(`${path}: McapIndexedReader cannot open it: ${e.message}`);
}
if (reader.dataSectionCrc !== undefined) {
  const crc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  if (crc !== reader.dataSectionCrc) fail(`data section CRC ${crc} (DataEnd says ${reader.dataSectionCrc})`);
}
const schemas = new Map();
for (const [id, s] of reader.schemasById) {
  if (s.encoding !== "jsonschema") fail(`schema ${s.name}: encoding '${s.encoding}', expected jsonschema`);
  try {
    schemas.set(id, JSON.parse(new TextDecoder().decode(s.data)));
  } catch (e) {
    fail(`schema ${s.name}: not JSON: ${e.message}`);
  }
}
const counts = {};
for (const c of reader.channelsById.values()) counts[c.topic] = 0;
let total = 0;
const decoder = new TextDecoder("utf-8", { fatal: true });
try {
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(m.channelId);
    if (!channel) fail(`a message on channel ${m.channelId}, which the summary does not have`);
    if (channel.messageEncoding !== "json") fail(`${channel.topic}: message encoding '${channel.messageEncoding}'`);
    let value;
    try {
      value = JSON.parse(decoder.decode(m.data));
    } catch (e) {
      fail(`${channel.topic}: message ${m.sequence} is not JSON: ${e.message}`);
    }
    const schema = schemas.get(channel.schemaId);
    if (!schema) fail(`${channel.topic}: no schema`);
    const error = validate(value, schema, channel.topic);
    if (error) fail(`message ${m.sequence} at ${m.logTime} ns: ${error}`);
    counts[channel.topic] += 1;
    ++total;
  }
} catch (e) {
  fail(`${path}: reading the messages through the indexes: ${e.message}`);
}

// A second, independent pass: every record in file order, CRCs checked.
const stream = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
stream.append(bytes);
let streamed = 0, chunks = 0;
try {
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") ++streamed;
    if (r.type === "Chunk") ++chunks;
  }
} catch (e) {
  fail(`${path}: McapStreamReader: ${e.message}`);
}
if (!stream.done()) fail(`${path}: McapStreamReader did not reach the end of the file`);
if (streamed !== total) fail(`the stream reader read ${streamed} messages, the indexed reader ${total}`);
if (chunks !== reader.chunkIndexes.length) fail(`${chunks} chunks, ${reader.chunkIndexes.length} chunk indexes`);
const stats = reader.statistics;
if (!stats) fail("no Statistics record");
if (Number(stats.messageCount) !== total) fail(`Statistics: ${stats.messageCount} messages, read ${total}`);
if (stats.chunkCount !== chunks) fail(`Statistics: ${stats.chunkCount} chunks, read ${chunks}`);
for (const [id, n] of stats.channelMessageCounts) {
  const topic = reader.channelsById.get(id)?.topic;
  if (Number(n) !== counts[topic]) fail(`Statistics: ${n} messages on ${topic}, read ${counts[topic]}`);
}
const report = { file: path, messages: total, chunks, schemas: reader.schemasById.size, channels: counts };
process.stdout.write(JSON.stringify(report) + "\n");
if (expected) {
  for (const [topic, n] of Object.entries(expected))
    if (counts[topic] !== n) fail(`${topic}: ${counts[topic] ?? "no channel"} messages, expected ${n}`);
}
