// The Khronos glTF validator (npm `gltf-validator`) on .glb files: one JSON line per file with
// its error and warning counts and the first messages. Exit 1 when any file has an error.
// Usage: node validate-gltf.js VALIDATOR_DIR FILE.glb...
const validator = require(process.argv[2]);
const fs = require('fs');

(async () => {
  let failed = false;
  for (const file of process.argv.slice(3)) {
    const r = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
    failed = failed || r.issues.numErrors > 0;
    console.log(JSON.stringify({
      file,
      errors: r.issues.numErrors,
      warnings: r.issues.numWarnings,
      messages: r.issues.messages.slice(0, 10),
      animations: r.info.animationCount,
    }));
  }
  process.exit(failed ? 1 : 0);
})();
