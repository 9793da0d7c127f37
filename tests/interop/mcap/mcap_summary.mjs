// Reads an MCAP file with the MCAP project's own reader (@mcap/core), twice: through the summary and indexes (as
// Foxglove seeks) and as a stream of every record with CRC checks (as a player reads). Prints one JSON object:
// header, schemas, channels and the message count per topic; exits 1, naming the mismatch, when the two readings,
// or the Statistics record, disagree. Each message of an omgidl/cdr channel is also decoded from its schema with
// Foxglove's own IDL parser and CDR reader (what Foxglove does to show it): `first` holds each topic's first message
// so decoded (byte arrays shortened to their length), `decodeErrors` any message that failed, `digests` a
// SHA-256 per topic over its messages' bytes in order.
// Usage: node mcap_summary.mjs FILE
import { createHash } from "node:crypto";
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const file = process.argv[2];
if (!file) {
  console.error("usage: node mcap_summary.mjs FILE");
  process.exit(2);
}
const fail = (what) => {
  console.error(`mcap_summary: ${file}: ${what}`);
  process.exit(1);
};

const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buffer = new Uint8Array(Number(length));
    await handle.read(buffer, 0, Number(length), Number(offset));
    return buffer;
  },
};
const indexed = await McapIndexedReader.Initialize({ readable });
const indexedCounts = {};
const topicOf = (channelId) => indexed.channelsById.get(channelId)?.topic ?? `?channel ${channelId}`;
const decoders = new Map();  // channel id -> MessageReader, for omgidl/cdr channels
for (const c of indexed.channelsById.values()) {
  const schema = indexed.schemasById.get(c.schemaId);
  if (schema?.encoding !== "omgidl" || c.messageEncoding !== "cdr") continue;
  try {
    decoders.set(c.id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  } catch (e) {
    fail(`schema ${schema.name} of ${c.topic} does not parse: ${e.message}`);
  }
}
const first = {};
const hashes = {};  // topic -> sha256 over its messages' data in order: equal for byte-identical streams
const decodeErrors = [];
const shorten = (v) =>
  ArrayBuffer.isView(v) ? `<${v.length} values>` : typeof v === "bigint" ? Number(v)
    : Array.isArray(v) ? v.map(shorten)
    : v && typeof v === "object" ? Object.fromEntries(Object.entries(v).map(([k, x]) => [k, shorten(x)])) : v;
let lastLogTime = -1n;
for await (const m of indexed.readMessages()) {
  const length = new Uint8Array(new Uint32Array([m.data.length]).buffer);
  (hashes[topicOf(m.channelId)] ??= createHash("sha256")).update(length).update(m.data);
  const decoder = decoders.get(m.channelId);
  if (decoder) {
    try {
      const value = decoder.readMessage(m.data);
      if (!(topicOf(m.channelId) in first)) first[topicOf(m.channelId)] = shorten(value);
    } catch (e) {
      decodeErrors.push(`${topicOf(m.channelId)} #${m.sequence}: ${e.message}`);
    }
  }
  if (m.logTime < lastLogTime) fail(`messages out of log-time order at ${m.logTime}`);
  lastLogTime = m.logTime;
  indexedCounts[topicOf(m.channelId)] = (indexedCounts[topicOf(m.channelId)] ?? 0) + 1;
}
await handle.close();

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(await readFile(file));
const streamedCounts = {};
const streamChannels = new Map();
let sawFooter = false;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Channel") streamChannels.set(r.id, r.topic);
  if (r.type === "Message") {
    const topic = streamChannels.get(r.channelId) ?? fail(`message before its channel ${r.channelId}`);
    streamedCounts[topic] = (streamedCounts[topic] ?? 0) + 1;
  }
  if (r.type === "Footer") sawFooter = true;
}
if (!sawFooter || !stream.done()) fail("the stream reader did not reach the footer");

const statsCounts = {};
for (const [id, n] of indexed.statistics?.channelMessageCounts ?? []) if (n > 0n) statsCounts[topicOf(id)] = Number(n);
const same = (a, b) => JSON.stringify(Object.entries(a).sort()) === JSON.stringify(Object.entries(b).sort());
if (!same(indexedCounts, streamedCounts)) fail(`indexed ${JSON.stringify(indexedCounts)} != streamed ${JSON.stringify(streamedCounts)}`);
if (!same(indexedCounts, statsCounts)) fail(`messages ${JSON.stringify(indexedCounts)} != statistics ${JSON.stringify(statsCounts)}`);

console.log(JSON.stringify({
  profile: indexed.header.profile,
  library: indexed.header.library,
  chunks: indexed.chunkIndexes.length,
  messageCount: Number(indexed.statistics?.messageCount ?? 0n),
  schemas: [...indexed.schemasById.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding, bytes: s.data.length })),
  channels: [...indexed.channelsById.values()].map((c) => ({
    id: c.id, topic: c.topic, schema: indexed.schemasById.get(c.schemaId)?.name ?? null,
    messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
  })),
  counts: indexedCounts,
  first,
  decodeErrors,
  digests: Object.fromEntries(Object.entries(hashes).map(([t, h]) => [t, h.digest("hex")])),
}));
