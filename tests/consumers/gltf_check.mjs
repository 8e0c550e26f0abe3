// Validate glTF files with the Khronos glTF-Validator and read them back with three.js,
// many files per Node process.
//
//   node gltf_check.mjs --batch LIST.json
//   LIST = [{"file": "/abs/a.glb", "samples": [{"animation": "walk", "times": [0, 0.5]}, ...]}, ...]
//
// Prints one JSON array, one result per entry, in order:
//   {"file", "validator": {"numErrors", "numWarnings", "numInfos", "numHints", "messages": [...]},
//    "three": {"error": null | "...", "nodes": [names], "animations": [{"name", "duration"}],
//              "rest": {joint: [x, y, z]},
//              "samples": [{"animation", "frames": [{"time", "joints": {joint: [x, y, z]}}]}],
//              "warnings": [what three.js printed while loading and playing]}}
// Joints are the nodes of the first skin (or, with no skin, every node), by glTF node
// name, at the world position of their origin after AnimationMixer.setTime(t) and
// scene.updateMatrixWorld(true). A `once` clip (extras.loop false) is played LoopOnce
// with clampWhenFinished, a looping one LoopRepeat, as an application would.
import fs from "node:fs";
import path from "node:path";
import validator from "gltf-validator";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

// Browser globals three.js's loaders touch and Node 20 lacks.
if (typeof globalThis.navigator === "undefined") globalThis.navigator = { userAgent: "node" };
if (typeof globalThis.ProgressEvent === "undefined") {
  globalThis.ProgressEvent = class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      Object.assign(this, init);
    }
  };
}

async function validate(file, bytes) {
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
  });
  const issues = report.issues;
  return {
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
    messages: issues.messages.map((m) => ({ code: m.code, message: m.message, severity: m.severity, pointer: m.pointer || null })),
  };
}

function parse(bytes) {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, "", resolve, reject));
}

function positions(objects) {
  const out = {};
  const v = new THREE.Vector3();
  for (const [name, object] of objects) {
    v.setFromMatrixPosition(object.matrixWorld);
    out[name] = [v.x, v.y, v.z];
  }
  return out;
}

async function readBack(entry, bytes, json) {
  const gltf = await parse(bytes);
  const jointIndices = json.skins && json.skins.length ? json.skins[0].joints : json.nodes.map((_, i) => i);
  const joints = [];
  for (const index of jointIndices) {
    joints.push([json.nodes[index].name, await gltf.parser.getDependency("node", index)]);
  }
  const scene = gltf.scene;
  scene.updateMatrixWorld(true);
  const result = {
    error: null,
    nodes: json.nodes.map((n) => n.name),
    animations: gltf.animations.map((a) => ({ name: a.name, duration: a.duration })),
    rest: positions(joints),
    samples: [],
  };
  for (const request of entry.samples || []) {
    const clip = gltf.animations.find((a) => a.name === request.animation);
    if (!clip) {
      result.samples.push({ animation: request.animation, error: "no such animation", frames: [] });
      continue;
    }
    const loop = ((json.animations.find((a) => a.name === request.animation) || {}).extras || {}).loop;
    const frames = [];
    for (const time of request.times) {
      const mixer = new THREE.AnimationMixer(scene);
      const action = mixer.clipAction(clip);
      if (loop === false) {
        action.setLoop(THREE.LoopOnce, 1);
        action.clampWhenFinished = true;
      }
      action.play();
      mixer.setTime(time);
      scene.updateMatrixWorld(true);
      frames.push({ time, joints: positions(joints) });
      action.stop();
      mixer.uncacheRoot(scene);
    }
    result.samples.push({ animation: request.animation, frames });
  }
  return result;
}

// three.js reports problems with console.warn / console.error: collect them per file
// (and keep stdout for the JSON alone).
let printed = [];
for (const level of ["log", "info", "warn", "error"]) {
  console[level] = (...parts) => printed.push(`${level}: ${parts.map(String).join(" ")}`);
}

async function check(entry) {
  const bytes = fs.readFileSync(entry.file);
  const out = { file: entry.file, validator: null, three: null };
  printed = [];
  try {
    out.validator = await validate(entry.file, bytes);
  } catch (error) {
    out.validator = { error: String(error && error.message ? error.message : error) };
  }
  let json;
  try {
    if (bytes.readUInt32LE(0) === 0x46546c67) {
      const length = bytes.readUInt32LE(12);
      json = JSON.parse(bytes.subarray(20, 20 + length).toString("utf8"));
    } else {
      json = JSON.parse(bytes.toString("utf8"));
    }
    out.three = await readBack(entry, bytes, json);
  } catch (error) {
    out.three = { error: String(error && error.stack ? error.stack : error) };
  }
  out.three.warnings = printed;
  return out;
}

const args = process.argv.slice(2);
const at = args.indexOf("--batch");
if (at < 0 || !args[at + 1]) {
  process.stderr.write("usage: node gltf_check.mjs --batch LIST.json\n");
  process.exit(2);
}
const entries = JSON.parse(fs.readFileSync(args[at + 1], "utf8"));
const results = [];
for (const entry of entries) results.push(await check(entry));
process.stdout.write(JSON.stringify(results));
