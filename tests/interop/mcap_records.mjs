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
