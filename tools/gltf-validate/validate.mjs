// node tools/gltf-validate/validate.mjs FILE.glb...
// Validates each file with the Khronos glTF-Validator (the `gltf-validator` package pinned by
// package-lock.json; install with `npm ci` in this folder). Prints, per file, the counts of
// errors, warnings, infos and hints, then every error and every warning. Exits 1 when a file has
// an error or a warning that is not in ALLOWED_WARNINGS, 2 when a file cannot be read or validated.
import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

// Warnings accepted in what ohref writes, each with its reason; any other warning fails.
const ALLOWED_WARNINGS = new Map([
  // The export keeps the scene's node tree (docs/scene.md "What the exporter writes"); a source
  // asset whose skinned mesh hangs under a transformed node keeps it there. glTF 2.0 §3.7.3:
  // those transforms are ignored, by ohref's skinning too.
  ['NODE_SKINNED_MESH_NON_ROOT', 'a skinned mesh node below the root, as in the source asset'],
  ['NODE_SKINNED_MESH_LOCAL_TRANSFORMS', 'a skinned mesh node with its own TRS, as in the source asset'],
]);

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let report;
  try {
    const bytes = new Uint8Array(await readFile(file));
    report = await validator.validateBytes(bytes, { uri: file, maxIssues: 0, writeTimestamp: false });
  } catch (e) {
    console.error(`${file}: cannot validate: ${e}`);
    process.exit(2);
  }
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints ` +
              `(glTF-Validator ${validator.version()})`);
  // Severity: 0 error, 1 warning, 2 info, 3 hint. Repeated codes are summarised after 5.
  const shown = new Map();
  for (const m of messages) {
    if (m.severity > 1) continue;
    const allowed = m.severity === 1 && ALLOWED_WARNINGS.has(m.code);
    if (!allowed) failed = true;
    const n = (shown.get(m.code) ?? 0) + 1;
    shown.set(m.code, n);
    if (n <= 5)
      console.log(`  ${m.severity === 0 ? 'error' : allowed ? 'warning (allowed)' : 'warning'} ${m.code} ` +
                  `${m.pointer ?? ''}: ${m.message}`);
  }
  for (const [code, n] of shown)
    if (n > 5) console.log(`  ... ${code}: ${n} in all`);
}
process.exit(failed ? 1 : 0);
