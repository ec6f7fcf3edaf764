// Every record of an MCAP file, in file order, through the third-party stream reader
// (@mcap/core, CRCs checked), read a megabyte at a time so that large logs stay out of memory.
// Throws if the reader does not reach the end of the file.
import { open } from "node:fs/promises";
import { requireTool } from "./npm_tools.mjs";

const { McapStreamReader } = requireTool("@mcap/core");
const { loadDecompressHandlers } = requireTool("@mcap/support");

export async function forEachRecord(file, onRecord) {
  const stream = new McapStreamReader({ decompressHandlers: await loadDecompressHandlers(), validateCrcs: true });
  const handle = await open(file, "r");
  const piece = Buffer.alloc(1 << 20);
  try {
    for (;;) {
      const { bytesRead } = await handle.read(piece, 0, piece.length, null);
      if (bytesRead === 0) break;
      stream.append(new Uint8Array(piece.subarray(0, bytesRead)));
      for (let r; (r = stream.nextRecord()); ) onRecord(r);
    }
  } finally {
    await handle.close();
  }
  if (!stream.done()) throw new Error(`${file}: the stream reader did not reach the end`);
}

// Every message of the given topics, in file order, decoded by the third-party CDR reader
// (@foxglove/rosmsg2-serialization) with the schema the log itself holds:
// onMessage(topic, message, record).
export async function forEachMessage(file, topics, onMessage) {
  const { parse } = requireTool("@foxglove/rosmsg");
  const { MessageReader } = requireTool("@foxglove/rosmsg2-serialization");
  const schemas = new Map();
  const readers = new Map();
  await forEachRecord(file, (r) => {
    if (r.type === "Schema") schemas.set(r.id, r);
    if (r.type === "Channel" && topics.includes(r.topic)) {
      const text = new TextDecoder().decode(schemas.get(r.schemaId).data);
      readers.set(r.id, { topic: r.topic, reader: new MessageReader(parse(text, { ros2: true })) });
    }
    if (r.type !== "Message" || !readers.has(r.channelId)) return;
    const { topic, reader } = readers.get(r.channelId);
    onMessage(topic, reader.readMessage(r.data), r);
  });
}
