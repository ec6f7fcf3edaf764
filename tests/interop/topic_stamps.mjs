// The stamps (MCAP publishTime: the measurement time) of one topic of a log, one per line in
// nanoseconds, read by the third-party reader; with "log", the logTimes (when each was received).
//   node topic_stamps.mjs FILE TOPIC [log]
import { forEachRecord } from "./mcap_records.mjs";

const [file, topic, which] = process.argv.slice(2);
const channels = new Set();
await forEachRecord(file, (r) => {
  if (r.type === "Channel" && r.topic === topic) channels.add(r.id);
  if (r.type === "Message" && channels.has(r.channelId)) console.log((which === "log" ? r.logTime : r.publishTime).toString());
});
