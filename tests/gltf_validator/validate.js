#!/usr/bin/env node
// Validates .glb/.gltf files with the Khronos glTF validator (npm package
// gltf-validator) and fails on any error. Warnings, infos and hints are printed
// but do not fail. Used by the ctests package.gltf_validator.* (see
// run_validator.cmake), which install the validator into the build tree.
//
// Usage: node validate.js --modules DIR [--expect-animations N] [--expect-skins]
//                         [--expect-mesh] FILE...
//   --modules DIR          the node_modules folder that holds gltf-validator
//   --expect-animations N  each file must have exactly N animations
//   --expect-skins         each file must have a skin
//   --expect-mesh          each file must have triangles to draw
// Exit code: 0 all files valid; 1 an error or a failed expectation; 2 bad usage
// or the validator could not be loaded.
'use strict';

const fs = require('fs');
const path = require('path');

const kSeverity = ['error', 'warning', 'info', 'hint'];

function usage(message) {
  console.error(`validate.js: ${message}`);
  console.error('usage: node validate.js --modules DIR [--expect-animations N] [--expect-skins] [--expect-mesh] FILE...');
  process.exit(2);
}

function parse_args(argv) {
  const args = {modules: null, expect_animations: null, expect_skins: false, expect_mesh: false, files: []};
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--modules') {
      if (i + 1 >= argv.length) usage('--modules needs a folder');
      args.modules = argv[++i];
    } else if (a === '--expect-animations') {
      const n = Number(argv[++i]);
      if (!Number.isInteger(n) || n < 0) usage(`--expect-animations needs a count >= 0, found '${argv[i]}'`);
      args.expect_animations = n;
    } else if (a === '--expect-skins') {
      args.expect_skins = true;
    } else if (a === '--expect-mesh') {
      args.expect_mesh = true;
    } else if (a.startsWith('--')) {
      usage(`unknown option '${a}'`);
    } else {
      args.files.push(a);
    }
  }
  if (!args.modules) usage('--modules DIR is required');
  if (args.files.length === 0) usage('no files given');
  return args;
}

function load_validator(modules) {
  const dir = path.resolve(modules, 'gltf-validator');
  try {
    return require(dir);
  } catch (e) {
    console.error(`validate.js: cannot load the glTF validator from ${dir}: ${e.message}`);
    process.exit(2);
  }
}

// Validates one file; returns the list of reasons it fails (empty if valid).
async function validate_file(validator, file, args) {
  const failures = [];
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(file));
  } catch (e) {
    return [`cannot read ${file}: ${e.message}`];
  }
  const dir = path.dirname(path.resolve(file));
  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,  // unlimited: count and print every issue
      writeTimestamp: false,
      // A .gltf may reference buffers and images beside it; a .glb embeds them.
      externalResourceFunction: (uri) => new Promise((resolve, reject) => {
        fs.readFile(path.resolve(dir, decodeURIComponent(uri)), (err, data) => {
          if (err) reject(err.toString());
          else resolve(new Uint8Array(data));
        });
      }),
    });
  } catch (e) {
    // The validator rejects when it cannot even tell the format.
    return [`the validator rejected ${file}: ${e}`];
  }

  const issues = report.issues;
  const info = report.info || {};
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints ` +
              `(${bytes.length} bytes; generator '${info.generator || ''}'; ` +
              `${info.animationCount || 0} animations, skins: ${!!info.hasSkins}, ` +
              `${info.totalVertexCount || 0} vertices, ${info.totalTriangleCount || 0} triangles)`);
  for (const m of issues.messages) {
    const severity = kSeverity[m.severity] || `severity ${m.severity}`;
    const where = m.pointer ? ` at ${m.pointer}` : (m.offset !== undefined ? ` at byte ${m.offset}` : '');
    // Errors and warnings always; infos and hints are noise unless there are few.
    if (m.severity <= 1 || issues.messages.length <= 20) {
      console.log(`  ${severity}: ${m.code}${where}: ${m.message}`);
    }
  }
  if (issues.numErrors > 0) failures.push(`${file}: ${issues.numErrors} validation errors`);
  if (args.expect_animations !== null && info.animationCount !== args.expect_animations) {
    failures.push(`${file}: expected ${args.expect_animations} animations, found ${info.animationCount}`);
  }
  if (args.expect_skins && !info.hasSkins) failures.push(`${file}: expected a skin, found none`);
  if (args.expect_mesh && !(info.totalTriangleCount > 0)) {
    failures.push(`${file}: expected a mesh with triangles, found ${info.totalTriangleCount || 0}`);
  }
  return failures;
}

async function main() {
  const args = parse_args(process.argv.slice(2));
  const validator = load_validator(args.modules);
  console.log(`glTF validator ${validator.version()}`);
  const failures = [];
  for (const file of args.files) failures.push(...await validate_file(validator, file, args));
  if (failures.length > 0) {
    for (const f of failures) console.error(`FAILED: ${f}`);
    process.exit(1);
  }
  console.log(`validate.js: ${args.files.length} file(s) valid`);
}

main().catch((e) => {
  console.error(`validate.js: ${e && e.stack ? e.stack : e}`);
  process.exit(2);
});
