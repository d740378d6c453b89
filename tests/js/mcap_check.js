#!/usr/bin/env node
// An independent reader of a levyswarm recording (@mcap/core and Foxglove's ROS 2 IDL parser and
// CDR deserializer, none of levyswarm's code): reads the file twice, once as a stream with every
// CRC checked and once through its summary and chunk index (as a seeking reader does), decodes
// every message with its channel's ros2idl schema, and prints one JSON object on stdout.
//   node mcap_check.js FILE.mcap
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

function plain(v) {
  // BigInt and typed arrays to JSON-friendly values.
  if (typeof v === "bigint") return Number(v);
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

async function main() {
  const file = process.argv[2];
  const bytes = fs.readFileSync(file);
  const out = { stream: {}, indexed: {}, channels: {}, errors: [] };

  // 1. Streaming, every CRC checked.
  const stream = new McapStreamReader({ validateCrcs: true, includeChunks: true });
  stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  const counts = {};
  let record, header = null, footer = null, dataEnd = null;
  while ((record = stream.nextRecord()) !== undefined) {
    counts[record.type] = (counts[record.type] || 0) + 1;
    if (record.type === "Header") header = record;
    if (record.type === "Footer") footer = record;
    if (record.type === "DataEnd") dataEnd = record;
  }
  out.stream = { done: stream.done(), records: counts, profile: header && header.profile,
                 library: header && header.library, has_footer: footer !== null,
                 data_end: dataEnd !== null };

  // 2. Through the summary: channels, schemas, statistics, chunk indexes, then every message.
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) =>
      new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const stats = reader.statistics;
  out.indexed = {
    chunk_indexes: reader.chunkIndexes.length,
    statistics: stats && { message_count: Number(stats.messageCount), chunk_count: stats.chunkCount,
                           channel_count: stats.channelCount, schema_count: stats.schemaCount,
                           start_ns: Number(stats.messageStartTime), end_ns: Number(stats.messageEndTime) },
    summary_offsets: reader.summaryOffsetsByOpcode.size,
  };
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    const entry = { topic: ch.topic, message_encoding: ch.messageEncoding,
                    schema: schema ? schema.name : null, schema_encoding: schema ? schema.encoding : null,
                    metadata: Object.fromEntries(ch.metadata), count: 0, decoded: 0, zero_log_times: 0 };
    out.channels[ch.topic] = entry;
    // The Foxglove scene's channels (issue 26): JSON messages with a JSON schema.
    if (schema && schema.encoding === "jsonschema" && ch.messageEncoding === "json") {
      const text = new TextDecoder();
      decoders.set(id, { readMessage: data => JSON.parse(text.decode(data)) });
    } else if (schema && schema.encoding === "ros2idl" && ch.messageEncoding === "cdr") {
      try {
        const defs = parseRos2idl(new TextDecoder().decode(schema.data));
        decoders.set(id, new MessageReader(defs));
      } catch (e) {
        out.errors.push(`${ch.topic}: schema does not parse: ${e.message}`);
      }
    }
  }
  let messages = 0, lastTime = -1n, ordered = true;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(m.channelId);
    const entry = out.channels[ch.topic];
    entry.count += 1;
    if (m.logTime === 0n) entry.zero_log_times += 1;
    messages += 1;
    if (m.logTime < lastTime) ordered = false;
    lastTime = m.logTime;
    const dec = decoders.get(m.channelId);
    if (!dec) continue;
    try {
      const v = dec.readMessage(m.data);
      entry.decoded += 1;
      if (entry.first === undefined) entry.first = plain(v);
      entry.last = plain(v);
      entry.last_log_time_ns = Number(m.logTime);
    } catch (e) {
      if (out.errors.length < 20) out.errors.push(`${ch.topic}: message ${m.sequence} does not decode: ${e.message}`);
    }
  }
  out.indexed.messages = messages;
  out.indexed.in_log_time_order = ordered;
  // Large per-robot payloads are not needed by the test: keep the output small.
  for (const e of Object.values(out.channels)) {
    if ((e.topic.startsWith("rt/robot_") && !e.topic.endsWith("/state")) || e.topic.startsWith("/swarm/")) {
      delete e.first; delete e.last;
    }
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch(e => { console.error(`mcap_check: ${e.stack || e}`); process.exit(1); });
