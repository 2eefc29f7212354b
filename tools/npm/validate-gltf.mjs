// The Khronos glTF validator over .glb/.gltf files: one JSON report per file on stdout (an array),
// exit status 1 when any file has an error. `node tools/npm/validate-gltf.mjs FILE...`
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const validator = require("gltf-validator");

let failed = false;
const reports = [];
for (const path of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(path));
  const report = await validator.validateBytes(bytes, { maxIssues: 1000 });
  reports.push({ path, ...report });
  if (report.issues.numErrors > 0) failed = true;
}
process.stdout.write(JSON.stringify(reports));
process.exit(failed ? 1 : 0);
