// Reads the split files of one session, in order, with @mcap/core and fails (exit 1) unless
// every topic's sequence numbers run 0, 1, 2, ... across them: nothing lost, nothing repeated
// at a file boundary.
// Usage: node check_continuity.mjs log_000.mcap log_001.mcap ...
import { open } from "node:fs/promises";
import { requireTool } from "./npm_tools.mjs";

const { McapIndexedReader } = requireTool("@mcap/core");
const { FileHandleReadable } = requireTool("@mcap/nodejs");
const { loadDecompressHandlers } = requireTool("@mcap/support");

const files = process.argv.slice(2);
const decompressHandlers = await loadDecompressHandlers();
const next = new Map();  // topic -> the sequence number expected next
const failures = [];
const perFile = [];
for (const file of files) {
  const fh = await open(file, "r");
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers });
  const topicOf = new Map([...reader.channelsById].map(([id, c]) => [id, c.topic]));
  // Per topic, in sequence order: the log-time order of one channel is its publish order.
  const sequences = new Map();
  for await (const m of reader.readMessages()) {
    const topic = topicOf.get(m.channelId);
    if (!sequences.has(topic)) sequences.set(topic, []);
    sequences.get(topic).push(m.sequence);
  }
  await fh.close();
  let count = 0;
  for (const [topic, seqs] of sequences) {
    seqs.sort((a, b) => a - b);
    for (const s of seqs) {
      const expected = next.get(topic) ?? 0;
      if (s !== expected && failures.length < 20) {
        failures.push(`${file}: ${topic} has sequence ${s} where ${expected} was due (${s < expected ? "repeated" : "lost"})`);
      }
      next.set(topic, s + 1);
      count++;
    }
  }
  perFile.push({ file, messages: count });
}
console.log(JSON.stringify({ files: perFile, topics: Object.fromEntries(next) }));
for (const f of failures) console.error(`FAIL: ${f}`);
process.exit(failures.length ? 1 : 0);
