// Validates glTF files with Khronos's glTF-Validator; exits 1 on any error.
const validator = require(process.argv[2]);
const fs = require('fs');
(async () => {
  let failed = false;
  for (const file of process.argv.slice(3)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos`);
    for (const m of i.messages) if (m.severity <= 1) console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code}: ${m.message} (${m.pointer || ''})`);
    failed = failed || i.numErrors > 0;
  }
  process.exit(failed ? 1 : 0);
})();
