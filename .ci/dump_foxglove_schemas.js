// Writes every JSON schema of the installed @foxglove/schemas package to DIR/<title>.json.
const fs = require("fs");
const path = require("path");
const [moduleDir, outDir] = process.argv.slice(2);
const schemas = require(path.join(moduleDir, "node_modules/@foxglove/schemas/jsonschema"));
fs.mkdirSync(outDir, { recursive: true });
let count = 0;
for (const schema of Object.values(schemas)) {
  if (schema && typeof schema.title === "string") {
    fs.writeFileSync(path.join(outDir, `${schema.title}.json`), JSON.stringify(schema));
    count += 1;
  }
}
console.log(`wrote ${count} official Foxglove schemas to ${outDir}`);
