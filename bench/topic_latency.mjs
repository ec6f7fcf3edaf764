// Per-message latency of one topic of an MCAP log, read with the third-party stream reader:
// logTime - publishTime (for a camera: from the frame's stamp to its publication), as JSON
// {count, p50_ms, p99_ms, max_ms}.
// Usage: node topic_latency.mjs LOG.mcap TOPIC
import { forEachRecord } from "../tests/interop/mcap_records.mjs";

const [file, topic] = process.argv.slice(2);
const channels = new Map();
const latencies = [];
await forEachRecord(file, (r) => {
  if (r.type === "Channel") channels.set(r.id, r.topic);
  if (r.type === "Message" && channels.get(r.channelId) === topic) {
    latencies.push(Number(r.logTime - r.publishTime) / 1e6);
  }
});
latencies.sort((a, b) => a - b);
const at = (q) => latencies[Math.min(latencies.length - 1, Math.floor(q * latencies.length))];
console.log(JSON.stringify({ count: latencies.length, p50_ms: at(0.5), p99_ms: at(0.99), max_ms: latencies.at(-1) }));
