// Validates a glTF file with the Khronos glTF validator (npm `gltf-validator`, installed by
// tools/setup.sh under .venv/node) and prints its JSON report; external .bin and images are read
// from each file's folder. Usage: node tools/gltf_validate.js FILE.gltf... (prints a JSON list of reports)
"use strict";
const fs = require("fs");
const path = require("path");
const validator = require("gltf-validator");

function validate(file) {
  const folder = path.dirname(file);
  return validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 200,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(folder, decodeURIComponent(uri)), (err, data) => {
          if (err) reject(err.toString());
          else resolve(new Uint8Array(data));
        });
      }),
  });
}

Promise.all(process.argv.slice(2).map(validate))
  .then((reports) => process.stdout.write(JSON.stringify(reports, null, 1) + "\n"))
  .catch((error) => {
    process.stderr.write("gltf-validator failed: " + error + "\n");
    process.exit(2);
  });
