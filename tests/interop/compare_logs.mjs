// Reads two MCAP logs with the third-party stream reader and fails (exit 1) unless they hold
// the same messages: per topic the same count, and message by message the same log time,
// publish time and payload bytes, in the same order. What a replay re-recorded must give.
// Usage: node compare_logs.mjs ORIGINAL.mcap COPY.mcap [--topics /a,/b]
import { createHash } from "node:crypto";
import { forEachRecord } from "./mcap_records.mjs";

const [original, copy, ...rest] = process.argv.slice(2);
const topicsArg = rest.indexOf("--topics");
const only = topicsArg >= 0 ? new Set(rest[topicsArg + 1].split(",")) : null;

// topic -> [ "logTime publishTime sha1" ... ] in file order
async function messagesOf(file) {
  const channels = new Map();
  const byTopic = new Map();
  await forEachRecord(file, (r) => {
    if (r.type === "Channel") channels.set(r.id, r.topic);
    if (r.type !== "Message") return;
    const topic = channels.get(r.channelId);
    if (only && !only.has(topic)) return;
    const digest = createHash("sha1").update(r.data).digest("hex");
    if (!byTopic.has(topic)) byTopic.set(topic, []);
    byTopic.get(topic).push(`${r.logTime} ${r.publishTime} ${digest}`);
  });
  return byTopic;
}

const a = await messagesOf(original);
const b = await messagesOf(copy);
const failures = [];
for (const topic of new Set([...a.keys(), ...b.keys()])) {
  const x = a.get(topic) ?? [], y = b.get(topic) ?? [];
  if (x.length !== y.length) failures.push(`${topic}: ${x.length} messages in the original, ${y.length} in the copy`);
  const n = Math.min(x.length, y.length);
  let differing = 0, first = -1;
  for (let i = 0; i < n; ++i) if (x[i] !== y[i]) { ++differing; if (first < 0) first = i; }
  if (differing) failures.push(`${topic}: ${differing} of ${n} messages differ, the first at #${first}: '${x[first]}' vs '${y[first]}' (log time, publish time, sha1)`);
  else console.log(`${topic}: ${n} messages, identical`);
}
for (const f of failures) console.log(`FAIL: ${f}`);
process.exit(failures.length ? 1 : 0);
