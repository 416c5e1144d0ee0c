// Runs the Khronos glTF-Validator over the files named on the command line and prints one JSON
// array: per file its path and every issue ({code, severity, pointer}; severity 0 is an error).
// External resources are read only from the file's own folder, as the importer does.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const validator = createRequire(import.meta.url)('gltf-validator');

function resources(file) {
  const folder = fs.realpathSync(path.dirname(file));
  return async (uri) => {
    const target = path.resolve(folder, decodeURIComponent(uri));
    if (path.relative(folder, target).startsWith('..') || path.isAbsolute(path.relative(folder, target)))
      throw new Error(`${uri} is outside the model's folder`);
    return new Uint8Array(await fs.promises.readFile(target));
  };
}

const reports = [];
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: file, maxIssues: 0, writeTimestamp: false, externalResourceFunction: resources(file),
  });
  reports.push({
    file,
    issues: report.issues.messages.map(({ code, severity, pointer }) => ({ code, severity, pointer: pointer ?? '' })),
  });
}
process.stdout.write(JSON.stringify(reports) + '\n');
