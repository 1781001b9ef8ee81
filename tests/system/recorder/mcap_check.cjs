// Reads an MCAP export with the official MCAP reader (@mcap/core) and decodes every message with
// Foxglove's OMG IDL parser and CDR reader from the channel's own schema; compares channels,
// schemas and message counts with the recording's (expected.json, made with the sqlite3 shell).
// Usage: node mcap_check.cjs <node_modules dir> <file.mcap> <expected.json>
"use strict";
const path = require("path");
const fs = require("fs");
const [modules, file, expectedFile] = process.argv.slice(2);
const { McapStreamReader, McapIndexedReader } = require(path.join(modules, "@mcap/core"));
const { parseIDL } = require(path.join(modules, "@foxglove/omgidl-parser"));
const { MessageReader } = require(path.join(modules, "@foxglove/omgidl-serialization"));

const fail = (why) => {
  console.error(`mcap_check: ${why}`);
  process.exit(1);
};

async function main() {
  const bytes = new Uint8Array(fs.readFileSync(file));
  // expected: [{name, pad, type_name, idl, count}] per recorded topic
  const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));

  // 1. Stream every record of the file.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const schemas = new Map(), channels = new Map(), counts = new Map(), readers = new Map();
  let footer = false, decoded = 0;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Schema") {
      schemas.set(rec.id, rec);
    } else if (rec.type === "Channel") {
      channels.set(rec.id, rec);
      const schema = schemas.get(rec.schemaId);
      if (!schema) fail(`channel ${rec.topic} before its schema ${rec.schemaId}`);
      if (schema.encoding !== "omgidl") fail(`schema ${schema.name} encoding ${schema.encoding}`);
      if (rec.messageEncoding !== "cdr") fail(`channel ${rec.topic} encoding ${rec.messageEncoding}`);
      const text = new TextDecoder().decode(schema.data);
      readers.set(rec.id, new MessageReader(schema.name, parseIDL(text)));
    } else if (rec.type === "Message") {
      counts.set(rec.channelId, (counts.get(rec.channelId) ?? 0) + 1);
      const msg = readers.get(rec.channelId).readMessage(rec.data);
      const header = msg.header ?? msg._header;
      const channel = channels.get(rec.channelId);
      if (!header || header.pad_id !== channel.metadata.get("pad")) {
        fail(`message on ${channel.topic} decodes to pad ${header && header.pad_id}`);
      }
      ++decoded;
    } else if (rec.type === "Footer") {
      footer = true;
    }
  }
  if (!stream.done() || !footer) fail("file does not end with a footer and magic");

  // 2. The summary section, through the indexed reader.
  const indexed = await McapIndexedReader.Initialize({
    readable: {
      size: async () => BigInt(bytes.length),
      read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
    },
  });
  if (!indexed.statistics) fail("no statistics record");
  if (Number(indexed.statistics.messageCount) !== decoded) {
    fail(`statistics say ${indexed.statistics.messageCount} messages, the data has ${decoded}`);
  }
  if (indexed.channelsById.size !== channels.size) fail("summary channels differ from the data");
  if (indexed.schemasById.size !== schemas.size) fail("summary schemas differ from the data");

  // 3. Against the recording.
  if (channels.size !== expected.length) fail(`${channels.size} channels, ${expected.length} topics`);
  const types = new Set(expected.map((e) => e.type_name));
  if (schemas.size !== types.size) fail(`${schemas.size} schemas, ${types.size} types`);
  for (const e of expected) {
    const found = [...channels.values()].filter(
      (c) => c.metadata.get("dds_topic") === e.name && c.metadata.get("pad") === e.pad);
    if (found.length !== 1) fail(`topic ${e.name} pad ${e.pad}: ${found.length} channels`);
    const c = found[0];
    const s = schemas.get(c.schemaId);
    if (s.name !== e.type_name) fail(`${e.name}: schema ${s.name}, recorded ${e.type_name}`);
    if (new TextDecoder().decode(s.data) !== e.idl) fail(`${e.name}: schema text differs from the recording`);
    const n = counts.get(c.id) ?? 0;
    if (n !== e.count) fail(`${e.name} pad ${e.pad}: ${n} messages, recorded ${e.count}`);
    if (Number(indexed.statistics.channelMessageCounts.get(c.id)) !== e.count) {
      fail(`${e.name}: statistics count differs`);
    }
  }
  console.log(`mcap_check: ${channels.size} channels, ${schemas.size} schemas, ${decoded} messages decoded`);
}

main().catch((e) => fail(e.stack || String(e)));
