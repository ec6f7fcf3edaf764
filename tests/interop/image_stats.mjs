// What the images of one topic hold, decoded by the third-party reader with the schema stored
// in the log: one line per image, "stamp_ns encoding width height valid median", where for
// 16UC1 depth `valid` is the fraction of pixels with a return and `median` their median in mm,
// and for 8-bit images `valid` is 1 and `median` the median byte.
//   node image_stats.mjs FILE TOPIC
import { forEachMessage } from "./mcap_records.mjs";

const [file, topic] = process.argv.slice(2);
const median = (values) => {
  if (values.length === 0) return 0;
  const sorted = Float64Array.from(values).sort();
  return sorted[sorted.length >> 1];
};
await forEachMessage(file, [topic], (_, image, r) => {
  const data = Buffer.from(image.data);
  const values = [];
  if (image.encoding === "16UC1") {
    // Every 7th pixel is plenty for a median and keeps a 1024 x 768 frame fast.
    for (let i = 0; i + 1 < data.length; i += 14) values.push(data.readUInt16LE(i));
  } else {
    for (let i = 0; i < data.length; i += 7) values.push(data[i]);
  }
  const valid = image.encoding === "16UC1" ? values.filter((v) => v > 0) : values;
  console.log(`${r.publishTime} ${image.encoding} ${image.width} ${image.height} ` +
              `${(valid.length / Math.max(1, values.length)).toFixed(3)} ${median(valid)}`);
});
