// The latency of each camera frame, from its stamp (its trigger edge) to its first packet, read
// from /camera/frame_info with the third-party MCAP reader and decoded by hand from the CDR of
// recorder/msg/FrameInfo.msg. Prints "frames N median_ms M max_ms X". A frame matched to the
// edge before its own shows a whole trigger period more.
//   node frame_latency.mjs FILE
import { forEachRecord } from "./mcap_records.mjs";

const [file] = process.argv.slice(2);
const channels = new Set();
const latencies = [];
await forEachRecord(file, (r) => {
  if (r.type === "Channel" && r.topic === "/camera/frame_info") channels.add(r.id);
  if (r.type !== "Message" || !channels.has(r.channelId)) return;
  const b = Buffer.from(r.data);
  let at = 4;  // after the CDR encapsulation header; alignment counts from here
  const align = (n) => { at = 4 + Math.ceil((at - 4) / n) * n; };
  const sec = b.readInt32LE(at), nanosec = b.readUInt32LE(at + 4);
  at += 8;
  at += 4 + b.readUInt32LE(at);  // frame_id string
  align(4);
  at += 4;  // the camera's frame id
  align(8);
  at += 8;  // device_time_ns
  const firstPacket = b.readBigInt64LE(at);
  const stamp = BigInt(sec) * 1000000000n + BigInt(nanosec);
  latencies.push(Number(firstPacket - stamp) / 1e6);
});
latencies.sort((a, b) => a - b);
const median = latencies.length ? latencies[latencies.length >> 1] : NaN;
console.log(`frames ${latencies.length} median_ms ${median.toFixed(1)} max_ms ${latencies.at(-1)?.toFixed(1)}`);
