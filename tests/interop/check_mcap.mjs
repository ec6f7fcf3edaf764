// Reads an MCAP log written by livgm with the third-party readers Foxglove's tools use and
// fails (exit 1) unless they agree with it:
//  - the stream reader reaches the end of the file (done() is true),
//  - the indexed reader's Statistics equal the messages counted per channel,
//  - every message decodes with the ros2msg schema stored in the file.
//  - the Metadata records the stream holds are the ones the summary's Metadata Index lists.
// Usage: node check_mcap.mjs FILE [--expect-topics /a,/b,...] [--expect-metadata rig,...]
import { open } from "node:fs/promises";
import { requireTool } from "./npm_tools.mjs";

const { McapIndexedReader, McapStreamReader } = requireTool("@mcap/core");
const { FileHandleReadable } = requireTool("@mcap/nodejs");
const { loadDecompressHandlers } = requireTool("@mcap/support");
const { parse } = requireTool("@foxglove/rosmsg");
const { MessageReader } = requireTool("@foxglove/rosmsg2-serialization");

const [file, ...rest] = process.argv.slice(2);
const expectArg = rest.indexOf("--expect-topics");
const expectedTopics = expectArg >= 0 ? rest[expectArg + 1].split(",") : [];
const metadataArg = rest.indexOf("--expect-metadata");
const expectedMetadata = metadataArg >= 0 ? rest[metadataArg + 1].split(",") : [];
const streamMetadata = [];
const failures = [];
const fail = (what) => failures.push(what);
const decompressHandlers = await loadDecompressHandlers();

// 1. Stream reader: ground truth for what is in the file.
const schemas = new Map();
const channels = new Map();
const readers = new Map();
const counted = new Map();
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
const handle = await open(file, "r");
const piece = Buffer.alloc(64 * 1024);
let header;
for (;;) {
  const { bytesRead } = await handle.read(piece, 0, piece.length, null);
  if (bytesRead === 0) break;
  stream.append(new Uint8Array(piece.subarray(0, bytesRead)));
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Header") header = record;
    else if (record.type === "Schema") schemas.set(record.id, record);
    else if (record.type === "Channel") channels.set(record.id, record);
    else if (record.type === "Metadata") streamMetadata.push(record.name);
    else if (record.type === "Message") {
      counted.set(record.channelId, (counted.get(record.channelId) ?? 0) + 1);
      const channel = channels.get(record.channelId);
      let reader = readers.get(record.channelId);
      if (!reader) {
        const schema = schemas.get(channel.schemaId);
        if (schema.encoding !== "ros2msg") fail(`${channel.topic}: schema encoding ${schema.encoding}`);
        const text = new TextDecoder().decode(schema.data);
        reader = new MessageReader(parse(text, { ros2: true }));
        readers.set(record.channelId, reader);
      }
      try {
        const decoded = reader.readMessage(record.data);
        const stampNs = BigInt(decoded.header.stamp.sec) * 1000000000n + BigInt(decoded.header.stamp.nanosec);
        if (stampNs !== record.publishTime) {
          fail(`${channel.topic}: header.stamp ${stampNs} differs from publishTime ${record.publishTime}`);
        }
        if (channel.topic.endsWith("/lidar") && decoded.data.length !== decoded.width * decoded.point_step) {
          fail(`${channel.topic}: ${decoded.data.length} data bytes for ${decoded.width} points`);
        }
        if (decoded.encoding !== undefined && decoded.data.length !== decoded.step * decoded.height) {
          fail(`${channel.topic}: image data ${decoded.data.length} != step*height`);
        }
      } catch (e) {
        fail(`${channel.topic}: message ${record.sequence} does not decode: ${e.message}`);
      }
    }
  }
}
await handle.close();
if (!stream.done()) fail(`stream reader did not reach the end of the file (${stream.bytesRemaining()} bytes left)`);
if (header?.profile !== "ros2") fail(`profile is '${header?.profile}', expected ros2`);

// 2. Indexed reader: the summary must describe exactly what the stream held.
const fh = await open(file, "r");
const indexed = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers });
const stats = indexed.statistics;
if (!stats) fail("no Statistics record");
let indexedCount = 0;
for await (const _ of indexed.readMessages()) indexedCount++;
const indexedMetadata = [];
for await (const m of indexed.readMetadata()) indexedMetadata.push(m.name);
await fh.close();
if (indexedMetadata.join() !== streamMetadata.join()) {
  fail(`Metadata Index lists [${indexedMetadata}], the data section holds [${streamMetadata}]`);
}
if (stats && stats.metadataCount !== streamMetadata.length) {
  fail(`Statistics.metadataCount ${stats.metadataCount} != ${streamMetadata.length} Metadata records`);
}
for (const name of expectedMetadata) if (!indexedMetadata.includes(name)) fail(`metadata '${name}' is missing`);
const total = [...counted.values()].reduce((a, b) => a + b, 0);
if (stats && stats.messageCount !== BigInt(total)) fail(`Statistics.messageCount ${stats.messageCount} != ${total} counted`);
if (indexedCount !== total) fail(`indexed readMessages yielded ${indexedCount}, stream counted ${total}`);
for (const [id, channel] of channels) {
  const inStats = stats?.channelMessageCounts.get(id) ?? 0n;
  if (inStats !== BigInt(counted.get(id) ?? 0)) {
    fail(`${channel.topic}: Statistics says ${inStats}, stream counted ${counted.get(id) ?? 0}`);
  }
}
const topics = [...channels.values()].map((c) => c.topic);
for (const t of expectedTopics) if (!topics.includes(t)) fail(`topic ${t} is missing`);
if (total === 0) fail("the file holds no messages");

const report = Object.fromEntries([...channels.values()].map((c) => [c.topic, counted.get(c.id) ?? 0]));
console.log(JSON.stringify({ file, chunks: indexed.chunkIndexes.length, messages: total, topics: report, metadata: indexedMetadata }));
for (const f of failures) console.error(`FAIL: ${f}`);
process.exit(failures.length ? 1 : 0);
