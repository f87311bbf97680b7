#!/usr/bin/env node
// Checks MCAP files written by qpath with the official TypeScript reader (@mcap/core), which
// qpath's writer does not share any code with.
//
// Usage: node check_mcap.mjs EXPECT.json|DIR ...
//   Each NAME.expect.json (a DIR stands for every *.expect.json in it) names an MCAP file (relative
//   to the expectation) and what must be in it:
//   {"file": "x.mcap", "compression": "zstd" | "lz4" | "", "library": "qpath 0.1",
//    "message_count": "N", "start_ns": "T0", "end_ns": "T1", "min_chunks": K,
//    "channels": [{"topic", "schema", "schema_encoding", "message_encoding", "count": "N"}],
//    "values": [{"topic", "index", "field": "a.b.0.c" | "points.length", "value": JSON}]}
//   (64-bit numbers as strings.) JSON channels ("jsonschema" / "json") are parsed as JSON; ROS 2
//   channels ("ros2msg" / "cdr") have their schema parsed by @foxglove/rosmsg and their messages
//   decoded by @foxglove/rosmsg2-serialization (Foxglove's own parser and CDR reader); a value
//   {"near": X, "tol": T} matches any number within T of X. For each file: McapIndexedReader (summary CRC, statistics, chunk
//   indexes, summary offsets, every message via readMessages({validateCrcs: true})),
//   McapStreamReader({validateCrcs: true}) over the whole file, and the data section CRC
//   recomputed here. Exits 1 with one line per mismatch.

import { open, readFile, readdir, stat } from "node:fs/promises";
import path from "node:path";

let McapIndexedReader, McapStreamReader, FileHandleReadable, loadDecompressHandlers, parseRosmsg,
  MessageReader;
try {
  ({ McapIndexedReader, McapStreamReader } = await import("@mcap/core"));
  ({ FileHandleReadable } = await import("@mcap/nodejs"));
  ({ loadDecompressHandlers } = await import("@mcap/support"));
  ({ parse: parseRosmsg } = await import("@foxglove/rosmsg"));
  ({ MessageReader } = await import("@foxglove/rosmsg2-serialization"));
} catch (error) {
  console.error(
    `check_mcap: cannot load the @mcap npm packages (${error.message}); ` +
      "run share/setup/install-node-deps.sh",
  );
  process.exit(1);
}

// CRC-32 (IEEE 802.3, reflected 0xEDB88320), written here rather than taken from the reader.
const crcTable = new Uint32Array(256);
for (let n = 0; n < 256; n++) {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  crcTable[n] = c >>> 0;
}
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = crcTable[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

// The value at a dotted path: "a.0.b"; "length" of an array gives its length.
function lookup(value, field) {
  for (const part of field.split(".")) {
    if (value === undefined || value === null) return undefined;
    if (Array.isArray(value) && part === "length") value = value.length;
    else value = value[Array.isArray(value) ? Number(part) : part];
  }
  return value;
}

// Decoded messages hold BigInt for 64-bit integers; compare them as the strings JSON would give.
const plain = (v) => JSON.parse(JSON.stringify(v, (_, x) => (typeof x === "bigint" ? x.toString() : x)));
const same = (got, want) => {
  if (want !== null && typeof want === "object" && "near" in want && "tol" in want) {
    return typeof got === "number" && Math.abs(got - want.near) <= want.tol;
  }
  return JSON.stringify(plain(got)) === JSON.stringify(want);
};

async function checkFile(expectPath, decompressHandlers) {
  const errors = [];
  const fail = (message) => errors.push(message);
  const expect = JSON.parse(await readFile(expectPath, "utf8"));
  const file = path.resolve(path.dirname(expectPath), expect.file);
  const label = path.basename(file);
  const bytes = new Uint8Array(await readFile(file));

  // 1. The indexed reader: footer, summary (CRC checked by Initialize), statistics, chunk indexes.
  const handle = await open(file, "r");
  let reader;
  try {
    reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers,
    });
  } catch (error) {
    await handle.close();
    return [`${label}: McapIndexedReader.Initialize failed: ${error.message}`];
  }
  try {
    if (reader.header.library !== expect.library) {
      fail(`header library '${reader.header.library}', expected '${expect.library}'`);
    }
    const stats = reader.statistics;
    if (!stats) {
      fail("no Statistics record");
      return errors.map((e) => `${label}: ${e}`);
    }
    if (stats.messageCount !== BigInt(expect.message_count)) {
      fail(`statistics message_count ${stats.messageCount}, expected ${expect.message_count}`);
    }
    if (stats.messageStartTime !== BigInt(expect.start_ns)) {
      fail(`statistics message_start_time ${stats.messageStartTime}, expected ${expect.start_ns}`);
    }
    if (stats.messageEndTime !== BigInt(expect.end_ns)) {
      fail(`statistics message_end_time ${stats.messageEndTime}, expected ${expect.end_ns}`);
    }
    if (stats.chunkCount !== reader.chunkIndexes.length) {
      fail(`statistics chunk_count ${stats.chunkCount} != ${reader.chunkIndexes.length} chunk indexes`);
    }
    if (reader.chunkIndexes.length < expect.min_chunks) {
      fail(`${reader.chunkIndexes.length} chunks, expected at least ${expect.min_chunks}`);
    }
    if (stats.channelCount !== expect.channels.length || reader.channelsById.size !== expect.channels.length) {
      fail(`${reader.channelsById.size} channels (statistics: ${stats.channelCount}), expected ${expect.channels.length}`);
    }
    if (stats.schemaCount !== reader.schemasById.size) {
      fail(`statistics schema_count ${stats.schemaCount} != ${reader.schemasById.size} schemas`);
    }
    let previousEnd = 0n;
    for (const [i, chunk] of reader.chunkIndexes.entries()) {
      if (chunk.compression !== expect.compression) {
        fail(`chunk ${i} compression '${chunk.compression}', expected '${expect.compression}'`);
      }
      if (chunk.messageStartTime > chunk.messageEndTime) fail(`chunk ${i} start after end`);
      if (chunk.chunkStartOffset < previousEnd) fail(`chunk ${i} overlaps the previous one`);
      previousEnd = chunk.chunkStartOffset + chunk.chunkLength + chunk.messageIndexLength;
      if (chunk.messageIndexOffsets.size === 0) fail(`chunk ${i} has no message indexes`);
      if (bytes[Number(chunk.chunkStartOffset)] !== 0x06) fail(`chunk ${i} offset is not a Chunk`);
      for (const [channelId, offset] of chunk.messageIndexOffsets) {
        if (bytes[Number(offset)] !== 0x07) fail(`chunk ${i} message index of channel ${channelId} not at a MessageIndex`);
      }
    }
    const wantGroups = [0x0b];
    if (reader.schemasById.size) wantGroups.push(0x03);
    if (reader.channelsById.size) wantGroups.push(0x04);
    if (reader.chunkIndexes.length) wantGroups.push(0x08);
    for (const opcode of wantGroups) {
      const group = reader.summaryOffsetsByOpcode.get(opcode);
      if (!group) fail(`no summary offset for opcode 0x${opcode.toString(16)}`);
      else if (bytes[Number(group.groupStart)] !== opcode) {
        fail(`summary offset for opcode 0x${opcode.toString(16)} does not point at such a record`);
      }
    }

    // Channels and schemas by topic; a CDR reader per ROS 2 channel.
    const topicOf = new Map();
    const cdrReaders = new Map();
    const expectedByTopic = new Map(expect.channels.map((c) => [c.topic, c]));
    for (const channel of reader.channelsById.values()) {
      topicOf.set(channel.id, channel.topic);
      const want = expectedByTopic.get(channel.topic);
      if (!want) {
        fail(`unexpected channel '${channel.topic}'`);
        continue;
      }
      const schema = reader.schemasById.get(channel.schemaId);
      if (!schema) fail(`channel '${channel.topic}' has no schema in the summary`);
      else {
        if (schema.name !== want.schema) fail(`channel '${channel.topic}' schema '${schema.name}', expected '${want.schema}'`);
        if (schema.encoding !== want.schema_encoding) fail(`schema '${schema.name}' encoding '${schema.encoding}'`);
        if (schema.encoding === "ros2msg") {
          try {
            const definitions = parseRosmsg(new TextDecoder().decode(schema.data), { ros2: true });
            cdrReaders.set(channel.id, new MessageReader(definitions));
          } catch (error) {
            fail(`schema '${schema.name}' is not a ros2msg definition: ${error.message}`);
          }
        } else {
          let parsed;
          try {
            parsed = JSON.parse(new TextDecoder().decode(schema.data));
          } catch (error) {
            fail(`schema '${schema.name}' is not JSON: ${error.message}`);
          }
          if (parsed && (parsed.type !== "object" || typeof parsed.properties !== "object")) {
            fail(`schema '${schema.name}' is not {"type":"object","properties":{...}}`);
          }
        }
      }
      if (channel.messageEncoding !== want.message_encoding) fail(`channel '${channel.topic}' message encoding '${channel.messageEncoding}'`);
      const count = stats.channelMessageCounts.get(channel.id) ?? 0n;
      if (count !== BigInt(want.count)) fail(`statistics count of '${channel.topic}' ${count}, expected ${want.count}`);
    }
    for (const topic of expectedByTopic.keys()) {
      if (![...topicOf.values()].includes(topic)) fail(`missing channel '${topic}'`);
    }

    // 2. Every message through the chunk and message indexes, CRCs checked.
    const counts = new Map();
    const wantValues = new Map();  // "topic#index" -> [expectations]
    for (const v of expect.values) {
      const key = `${v.topic}#${v.index}`;
      wantValues.set(key, [...(wantValues.get(key) ?? []), v]);
    }
    const foundValues = new Set();
    let previousTime = -1n, total = 0n, minTime, maxTime;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const topic = topicOf.get(message.channelId);
      if (message.logTime < previousTime) fail("readMessages not in log time order");
      previousTime = message.logTime;
      minTime = minTime === undefined || message.logTime < minTime ? message.logTime : minTime;
      maxTime = maxTime === undefined || message.logTime > maxTime ? message.logTime : maxTime;
      if (message.publishTime !== message.logTime) fail(`publish time != log time on '${topic}'`);
      const index = counts.get(topic) ?? 0;
      counts.set(topic, index + 1);
      total++;
      let data;
      const cdr = cdrReaders.get(message.channelId);
      try {
        data = cdr ? cdr.readMessage(message.data) : JSON.parse(new TextDecoder().decode(message.data));
      } catch (error) {
        fail(`message ${index} on '${topic}' does not decode: ${error.message}`);
        continue;
      }
      for (const v of wantValues.get(`${topic}#${index}`) ?? []) {
        foundValues.add(v);
        const got = lookup(data, v.field);
        if (!same(got, v.value)) {
          fail(`'${topic}' message ${index} field ${v.field} = ${JSON.stringify(got)}, expected ${JSON.stringify(v.value)}`);
        }
      }
    }
    if (total !== BigInt(expect.message_count)) fail(`readMessages gave ${total} messages, expected ${expect.message_count}`);
    for (const want of expect.channels) {
      if ((counts.get(want.topic) ?? 0) !== Number(want.count)) {
        fail(`readMessages gave ${counts.get(want.topic) ?? 0} messages on '${want.topic}', expected ${want.count}`);
      }
    }
    if (total > 0n && (minTime !== BigInt(expect.start_ns) || maxTime !== BigInt(expect.end_ns))) {
      fail(`message times [${minTime}, ${maxTime}], expected [${expect.start_ns}, ${expect.end_ns}]`);
    }
    for (const v of expect.values) {
      if (!foundValues.has(v)) fail(`no message ${v.index} on '${v.topic}' for field ${v.field}`);
    }

    // 3. The data section CRC, computed here over [0, DataEnd).
    const dataEnd = Number(reader.dataEndOffset);
    if (bytes[dataEnd] !== 0x0f) fail(`no DataEnd at offset ${dataEnd}`);
    const crc = crc32(bytes.subarray(0, dataEnd));
    if (reader.dataSectionCrc === undefined) fail("DataEnd has no data section CRC (0)");
    else if (reader.dataSectionCrc !== crc) fail(`data section CRC ${reader.dataSectionCrc}, computed ${crc}`);
  } finally {
    await handle.close();
  }

  // 4. The stream reader over the whole file: every record, chunk CRCs, footer, magic.
  try {
    const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
    stream.append(bytes);
    const streamCounts = new Map();
    const seen = new Set();
    let footer = false, dataEndCrc;
    for (let record; (record = stream.nextRecord()); ) {
      seen.add(record.type);
      if (record.type === "Message") {
        streamCounts.set(record.channelId, (streamCounts.get(record.channelId) ?? 0) + 1);
      } else if (record.type === "DataEnd") {
        dataEndCrc = record.dataSectionCrc;
      } else if (record.type === "Footer") {
        footer = true;
      }
    }
    if (!stream.done()) fail("McapStreamReader did not reach the end of the file");
    if (!footer) fail("McapStreamReader found no Footer");
    if (dataEndCrc !== crc32(bytes.subarray(0, Number(reader.dataEndOffset)))) {
      fail(`stream DataEnd CRC ${dataEndCrc} differs from the computed data section CRC`);
    }
    for (const required of ["Header", "DataEnd", "Statistics", "SummaryOffset", "Footer"]) {
      if (!seen.has(required)) fail(`McapStreamReader found no ${required} record`);
    }
    for (const channel of reader.channelsById.values()) {
      const want = expectedByTopicCount(expect, channel.topic);
      if ((streamCounts.get(channel.id) ?? 0) !== want) {
        fail(`McapStreamReader found ${streamCounts.get(channel.id) ?? 0} messages on '${channel.topic}', expected ${want}`);
      }
    }
  } catch (error) {
    fail(`McapStreamReader failed: ${error.message}`);
  }
  return errors.map((e) => `${label}: ${e}`);
}

function expectedByTopicCount(expect, topic) {
  const want = expect.channels.find((c) => c.topic === topic);
  return want ? Number(want.count) : -1;
}

const args = process.argv.slice(2);
if (args.length === 0) {
  console.error("usage: node check_mcap.mjs EXPECT.json|DIR ...");
  process.exit(2);
}
const expectations = [];
for (const arg of args) {
  if ((await stat(arg)).isDirectory()) {
    const names = (await readdir(arg)).filter((n) => n.endsWith(".expect.json")).sort();
    expectations.push(...names.map((n) => path.join(arg, n)));
  } else {
    expectations.push(arg);
  }
}
if (expectations.length === 0) {
  console.error(`check_mcap: no *.expect.json in ${args.join(" ")}`);
  process.exit(1);
}
const decompressHandlers = await loadDecompressHandlers();
let failures = 0;
for (const expectPath of expectations) {
  let errors;
  try {
    errors = await checkFile(expectPath, decompressHandlers);
  } catch (error) {
    errors = [`${path.basename(expectPath)}: ${error.stack ?? error}`];
  }
  if (errors.length) {
    failures++;
    for (const e of errors) console.error(`FAIL ${e}`);
  } else {
    console.log(`ok   ${path.basename(expectPath, ".expect.json")}.mcap`);
  }
}
console.log(`check_mcap: ${expectations.length - failures} of ${expectations.length} files pass`);
process.exit(failures ? 1 : 0);
