// The npm readers are pinned in tools/ (package.json + lockfile, installed by scripts/bootstrap);
// resolve them from there, wherever the check is run from.
import { createRequire } from "node:module";

export const requireTool = createRequire(new URL("../../tools/package.json", import.meta.url));
