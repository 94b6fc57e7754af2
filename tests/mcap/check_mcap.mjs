// Reads an MCAP file back with @mcap/core, a reader independent of surgauto's writer, and prints
// what it found as one JSON object: per-channel message counts, chunks, schemas.
//
//   node check_mcap.mjs FILE.mcap [--expect /topic=N,...] [--at-least /topic=N,...] [--period /topic=NS,...]
//
// It opens the file with McapIndexedReader (the Footer, the summary, the summary CRC and the
// chunk indexes must be right to get anywhere), reads every message through the chunk and message
// indexes with the chunk CRCs checked, checks the data section CRC, reads the whole file a
// second time in order with McapStreamReader (every record parsed, every CRC checked), checks
// that both passes and the Statistics record agree, and JSON-parses every message and checks it
// against its channel's JSON schema (the keywords the schemas use: type, properties, items,
// oneOf/const), and every message of a foxglove.* schema against @foxglove/schemas' own JSON schema
// of that name with ajv. --expect: exact counts per topic; --at-least: lower bounds; --period: the
// topic's messages at 0, NS, 2 NS, ... (a sampled topic without a gap). Exit 0 when every check passes, 1 otherwise (the first failure on stderr).
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress } from "fzstd";
import { createRequire } from "node:module";

// The reference for every foxglove.* channel: the JSON schemas @foxglove/schemas publishes (the ones
// Foxglove itself is generated from), checked by ajv, a general JSON Schema validator. The schema a
// file embeds is written by surgauto, so it is checked too but proves nothing on its own.
const require = createRequire(import.meta.url);
const foxgloveSchemas = require("@foxglove/schemas/jsonschema.js");
const Ajv = require("ajv");
const ajv = new Ajv({ strict: false, allErrors: false });
const official = new Map();  // schema name -> compiled validator
function officialValidator(name) {
  if (!name.startsWith("foxglove.")) return null;
  if (!official.has(name)) {
    const schema = foxgloveSchemas[name.slice("foxglove.".length)];
    if (!schema) fail(`schema ${name}: @foxglove/schemas has no such schema`);
    official.set(name, ajv.compile(schema));
  }
  return official.get(name);
}

function fail(message) {
  process.stderr.write(`check_mcap: ${message}\n`);
  process.exit(1);
}

const args = process.argv.slice(2);
if (args.length < 1) fail("usage: node check_mcap.mjs FILE.mcap [--expect /topic=N,...] [--at-least /topic=N,...] [--period /topic=NS,...]");
const path = args[0];
let expected = null, atLeast = null, periods = null;
function pairs(text, flag) {
  const out = {};
  for (const pair of text.split(",")) {
    const [topic, n] = pair.split("=");
    if (!topic || !/^[0-9]+$/.test(n ?? "")) fail(`${flag}: '${pair}' is not /topic=N`);
    out[topic] = Number(n);
  }
  return out;
}
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--expect" && i + 1 < args.length) expected = pairs(args[++i], "--expect");
  else if (args[i] === "--at-least" && i + 1 < args.length) atLeast = pairs(args[++i], "--at-least");
  else if (args[i] === "--period" && i + 1 < args.length) periods = pairs(args[++i], "--period");
  else fail(`unknown argument '${args[i]}'`);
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
let total = 0, checkedOfficial = 0;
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
    const reference = officialValidator(reader.schemasById.get(channel.schemaId).name);
    if (reference) {
      if (!reference(value)) {
        const e = reference.errors[0];
        fail(`message ${m.sequence} at ${m.logTime} ns on ${channel.topic}: against @foxglove/schemas ${reader.schemasById.get(channel.schemaId).name}: ${e.instancePath || "/"} ${e.message}` + (e.params ? ` (${JSON.stringify(e.params)})` : ""));
      }
      ++checkedOfficial;
    }
    counts[channel.topic] += 1;
    if (periods && channel.topic in periods) {
      // Messages on a sampled topic come every period from 0 (the indexed reader yields them in log-time order).
      const k = BigInt(counts[channel.topic] - 1), want = k * BigInt(periods[channel.topic]);
      if (m.logTime !== want) fail(`${channel.topic}: message ${k} at ${m.logTime} ns, expected ${want} ns (every ${periods[channel.topic]} ns from 0)`);
    }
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
const report = { file: path, messages: total, against_foxglove_schemas: checkedOfficial, chunks, schemas: reader.schemasById.size, channels: counts };
process.stdout.write(JSON.stringify(report) + "\n");
if (expected) {
  for (const [topic, n] of Object.entries(expected))
    if (counts[topic] !== n) fail(`${topic}: ${counts[topic] ?? "no channel"} messages, expected ${n}`);
}
if (atLeast) {
  for (const [topic, n] of Object.entries(atLeast))
    if (!(counts[topic] >= n)) fail(`${topic}: ${counts[topic] ?? "no channel"} messages, expected at least ${n}`);
}
