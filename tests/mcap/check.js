// An independent check of MCAP files written by shoal, with Foxglove's own reader (@mcap/core)
// and a JavaScript zstd (fzstd): nothing here shares code with shoal's writer. For each file:
//  - the stream reader parses every record from magic to magic, checking every chunk's CRC;
//  - the data section's CRC (Data End) and the summary's CRC (footer) are recomputed;
//  - the indexed reader opens it from the footer and summary, and reads every message through
//    the chunk and message indexes: same messages, in log-time order, as the stream holds;
//  - statistics (message, chunk, schema, channel counts, per-channel counts, time range) are
//    compared with what is there;
//  - every channel has a JSON Schema; every message is JSON and conforms to its schema
//    (types, properties, items, enums); Foxglove's well-known schemas are present.
// Usage: node check.js FILE.mcap... ; exit 0 when every file passes, 1 naming the first problem.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const fzstd = require("fzstd");
const mcapVersion = JSON.parse(
  fs.readFileSync(require.resolve("@mcap/core").replace(/dist[\/].*$/, "package.json"), "utf8"),
).version;

const decompressHandlers = {
  zstd: (buffer, decompressedSize) => fzstd.decompress(buffer, new Uint8Array(Number(decompressedSize))),
};

class CheckError extends Error {}
function expect(condition, message) {
  if (!condition) throw new CheckError(message);
}

// The JSON Schema keywords shoal's schemas use; an undeclared property is an error (a schema
// that does not describe what is written is the drift this check exists to catch).
function conforms(value, schema, path) {
  if (schema.oneOf) {
    expect(schema.oneOf.some((s) => s.const === value), `${path}: ${JSON.stringify(value)} is none of its oneOf`);
    return;
  }
  if (schema.enum) expect(schema.enum.includes(value), `${path}: ${JSON.stringify(value)} not in ${schema.enum}`);
  const types = schema.type === undefined ? [] : [].concat(schema.type);
  if (types.length > 0) {
    const kind = value === null ? "null" : Array.isArray(value) ? "array" : typeof value;
    const ok = types.some(
      (t) => t === kind || (t === "integer" && kind === "number" && Number.isInteger(value)) || (t === "number" && kind === "number"),
    );
    expect(ok, `${path}: ${kind} where the schema says ${types.join(" or ")}`);
  }
  if (schema.minimum !== undefined && typeof value === "number") expect(value >= schema.minimum, `${path}: below its minimum`);
  if (schema.maximum !== undefined && typeof value === "number") expect(value <= schema.maximum, `${path}: above its maximum`);
  if (Array.isArray(value)) {
    if (schema.minItems !== undefined) expect(value.length >= schema.minItems, `${path}: fewer than ${schema.minItems} items`);
    if (schema.maxItems !== undefined) expect(value.length <= schema.maxItems, `${path}: more than ${schema.maxItems} items`);
    if (schema.items) value.forEach((v, k) => conforms(v, schema.items, `${path}[${k}]`));
  } else if (value !== null && typeof value === "object" && schema.properties) {
    for (const [key, v] of Object.entries(value)) {
      expect(key in schema.properties, `${path}.${key}: not in the schema`);
      conforms(v, schema.properties[key], `${path}.${key}`);
    }
  }
}

async function checkFile(path) {
  const bytes = new Uint8Array(fs.readFileSync(path));

  // 1. Every record, front to back.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
  stream.append(bytes);
  const streamed = [];
  const counts = new Map();
  let chunks = 0, schemas = 0, channels = 0, metadata = 0, footer = false;
  for (let record; (record = stream.nextRecord()); ) {
    switch (record.type) {
      case "Message": streamed.push(record); break;
      case "Schema": schemas++; break;
      case "Channel": channels++; break;
      case "Chunk": chunks++; break;
      case "Metadata": metadata++; break;
      case "Footer": footer = true; break;
    }
    counts.set(record.type, (counts.get(record.type) ?? 0) + 1);
  }
  expect(footer && stream.done(), "the stream ends before its footer and closing magic");

  // 2. The indexed view: footer, summary CRC, chunk and message indexes.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  expect(reader.dataSectionCrc !== undefined, "no data section CRC in Data End");
  const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  expect(dataCrc === reader.dataSectionCrc, `data section CRC ${dataCrc} != ${reader.dataSectionCrc} in Data End`);
  expect(reader.footer.summaryCrc !== 0, "no summary CRC in the footer");

  const indexed = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) indexed.push(m);
  expect(indexed.length === streamed.length, `${indexed.length} messages through the indexes, ${streamed.length} in the file`);
  for (let k = 1; k < indexed.length; k++) {
    expect(indexed[k].logTime >= indexed[k - 1].logTime, `message ${k} out of log-time order through the indexes`);
  }
  const key = (m) => `${m.channelId}/${m.sequence}`;
  const byKey = new Map(streamed.map((m) => [key(m), m]));
  for (const m of indexed) {
    const s = byKey.get(key(m));
    expect(s && s.logTime === m.logTime && Buffer.compare(Buffer.from(s.data), Buffer.from(m.data)) === 0,
      `message ${key(m)} read through its index differs from the one in its chunk`);
  }
  for (const ci of reader.chunkIndexes) {
    const at = Number(ci.chunkStartOffset);
    expect(bytes[at] === 0x06, `chunk index points at byte ${at}, which is no chunk`);
    const length = Buffer.from(bytes.subarray(at + 1, at + 9)).readBigUInt64LE();
    expect(length + 9n === ci.chunkLength, `chunk at ${at}: length ${length + 9n} != its index's ${ci.chunkLength}`);
  }

  // 3. Statistics against what is there.
  const st = reader.statistics;
  expect(st !== undefined, "no statistics record");
  expect(st.messageCount === BigInt(streamed.length), `statistics: ${st.messageCount} messages, ${streamed.length} found`);
  expect(st.chunkCount === chunks && reader.chunkIndexes.length === chunks, `statistics: ${st.chunkCount} chunks, ${chunks} found`);
  expect(st.schemaCount === reader.schemasById.size && st.channelCount === reader.channelsById.size,
    "statistics: schema or channel count differs from the summary");
  expect(st.metadataCount === metadata, `statistics: ${st.metadataCount} metadata, ${metadata} found`);
  const perChannel = new Map();
  for (const m of streamed) perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0n) + 1n);
  for (const [id, n] of st.channelMessageCounts) {
    expect(perChannel.get(id) === n, `statistics: channel ${id} has ${n} messages, ${perChannel.get(id) ?? 0} found`);
  }
  expect(st.channelMessageCounts.size === perChannel.size, "statistics: a channel's count is missing");
  if (streamed.length > 0) {
    const times = streamed.map((m) => m.logTime);
    const lo = times.reduce((a, b) => (b < a ? b : a)), hi = times.reduce((a, b) => (b > a ? b : a));
    expect(st.messageStartTime === lo && st.messageEndTime === hi, "statistics: time range differs from the messages'");
  }

  // 4. Schemas and messages.
  const parsed = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    expect(schema, `channel ${channel.topic} has no schema`);
    expect(schema.encoding === "jsonschema" && channel.messageEncoding === "json", `${channel.topic}: not JSON with JSON Schema`);
    parsed.set(id, { topic: channel.topic, name: schema.name, schema: JSON.parse(new TextDecoder().decode(schema.data)) });
  }
  for (const wanted of ["foxglove.Log", "foxglove.FrameTransforms", "foxglove.SceneUpdate"]) {
    expect([...parsed.values()].some((c) => c.name === wanted), `no ${wanted} channel`);
  }
  const decoder = new TextDecoder("utf-8", { fatal: true });
  for (const m of streamed) {
    const c = parsed.get(m.channelId);
    let value;
    try {
      value = JSON.parse(decoder.decode(m.data));
    } catch (e) {
      throw new CheckError(`${c.topic} message ${m.sequence}: not JSON (${e.message})`);
    }
    conforms(value, c.schema, `${c.topic}#${m.sequence}`);
  }

  const topics = [...parsed.entries()]
    .map(([id, c]) => `${c.topic} (${c.name}) ${perChannel.get(id) ?? 0}`)
    .join(", ");
  console.log(`${path}: OK (@mcap/core ${mcapVersion}): ${streamed.length} messages in ${chunks} ` +
    `zstd chunks; chunk CRCs, data section CRC ${dataCrc.toString(16)}, summary CRC ` +
    `${reader.footer.summaryCrc.toString(16)}, ${reader.chunkIndexes.length} chunk indexes and every message index, ` +
    `statistics and ${parsed.size} schemas agree; every message conforms to its schema`);
  console.log(`  ${topics}`);
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error("usage: node check.js FILE.mcap...");
    process.exit(2);
  }
  for (const f of files) {
    try {
      await checkFile(f);
    } catch (e) {
      console.log(`${f}: FAILED: ${e.message}`);
      process.exit(1);
    }
  }
})();
