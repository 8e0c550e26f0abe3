#!/usr/bin/env node
// Load VRML97 (.wrl) / X3D (.x3d, .x3dv, .x3dj) files in X_ITE (headless, Node) and read
// joint positions back at chosen animation times.
//
//   node -r ./xite_preload.js xite_sample.js FILE --times 0,0.5,1.2 [--names a,b,c]
//   node -r ./xite_preload.js xite_sample.js --batch LIST.json
//
// Single mode prints one result object; batch mode (LIST.json = [{"file":..., "times":[...],
// "names":[...]?}, ...]) prints a JSON list of result objects, one per entry, in order.
//
// Result object:
//   {"file": ..., "loaded": true|false, "error": null|"message (with line/column)",
//    "warnings": ["warn: ...", "error: ...", "log: ..."],   // everything X_ITE printed
//    "notes": [...],                                        // harness remarks (see below)
//    "frames": [{"time": T, "clock": t_used, "joints": {"name": [x, y, z], ...},
//                "timesensors": {"DEF name": fraction_changed, ...}}, ...]}
//
// Joints: (a) every HAnimJoint node (and every instance of an H-Anim 1.1 style PROTO named
// "Joint"), keyed by its `name` field (by its DEF name when it has no name), at the world
// position of its `center`; (b) every Transform (or PROTO instance whose first body node is a
// Transform) with a DEF name in the file's own scene, keyed by its DEF name, at the world
// position of its local origin. World matrix = product of getMatrix() of every transform
// node on the path from the root (X_ITE's row-vector convention: p_world = p * M_leaf *
// ... * M_root). If (a) and (b) collide on one key, the HAnimJoint wins and a note says so.
//
// Clock: X_ITE reads all time from Date.now(). We replace it by a virtual clock. The
// world is loaded at virtual time 0 (a TimeSensor with startTime 0 starts at load); X_ITE
// renders a frame only when the clock has advanced since the last one, so during loading
// each animation-frame request advances the clock by 1e-12 s (and MaximumFrameRate is
// raised so those tiny steps count). Then, for each requested time T (processed in
// ascending order; results are reported in the requested order), the clock is set to
// exactly T and one frame is rendered with browser.nextFrame(). A TimeSensor's fraction
// is then fract((T - startTime) / cycleInterval). A T that is not later than the last
// rendered frame (e.g. T = 0 right after loading) is rendered a hair (1e-12 s per step)
// after that frame; "clock" reports the time actually used.
"use strict";

require("./xite_preload.js");

const fs = require("fs");
const path = require("path");
const url = require("url");

// ---------------------------------------------------------------------------------------
// Virtual clock (installed before X_ITE is loaded).

const LOAD_STEP = 1e-12; // seconds
let clockSeconds = 0;
let loadMode = true;
const realDateNow = Date.now;
Date.now = () => clockSeconds * 1000;

// x_ite-node's window.requestAnimationFrame is setTimeout(cb(performance.now()), 0).
// Wrap it so that, while loading, each frame request moves the clock forward a hair.
function wrapRaf(target)
{
   const raf = target.requestAnimationFrame;
   if (typeof raf !== "function" || raf.__vhdslWrapped)
      return;
   const wrapped = function (callback)
   {
      return raf.call(this, (...args) =>
      {
         if (loadMode)
            clockSeconds += LOAD_STEP;
         return callback(...args);
      });
   };
   wrapped.__vhdslWrapped = true;
   target.requestAnimationFrame = wrapped;
}

// ---------------------------------------------------------------------------------------
// Console capture: X_ITE reports problems with console.warn / console.error / console.log.

const realConsole = {};
let captured = null; // array while a file is being processed
for (const level of ["log", "info", "warn", "error", "debug", "trace"])
{
   realConsole[level] = console[level].bind(console);
   console[level] = (...args) =>
   {
      const text = args.map(formatArg).join(" ");
      if (captured)
         captured.push(`${level}: ${text}`);
      else
         realConsole.error(`[x_ite ${level}] ${text}`);
   };
}

function formatArg(a)
{
   if (typeof a === "string")
      return a;
   if (a instanceof Error)
      return a.message;
   try { return String(a); } catch (e) { return "<unprintable>"; }
}

process.on("unhandledRejection", (reason) =>
{
   const text = `unhandledRejection: ${formatArg(reason)}`;
   if (captured) captured.push(text); else realConsole.error(text);
});
process.on("uncaughtException", (error) =>
{
   const text = `uncaughtException: ${formatArg(error)}`;
   if (captured) captured.push(text); else { realConsole.error(text); process.exit(2); }
});

// ---------------------------------------------------------------------------------------

const X3D = require("x_ite-node");
wrapRaf(window);
wrapRaf(global);

const { X3DConstants } = X3D;

function isType(node, type)
{
   return !!node && typeof node.getType === "function" && node.getType().includes(type);
}

// Plain 4x4 algebra on X_ITE's 16-element row-vector matrices (float64).
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

function matArray(m)
{
   const a = new Array(16);
   for (let i = 0; i < 16; ++i)
      a[i] = m[i];
   return a;
}

// (local * parent): the product used by X_ITE's modelViewMatrix.multLeft(local).
function mult(local, parent)
{
   const r = new Array(16);
   for (let i = 0; i < 4; ++i)
      for (let j = 0; j < 4; ++j)
      {
         let s = 0;
         for (let k = 0; k < 4; ++k)
            s += local[i * 4 + k] * parent[k * 4 + j];
         r[i * 4 + j] = s;
      }
   return r;
}

function transformPoint(m, p)
{
   const [x, y, z] = p;
   const w = x * m[3] + y * m[7] + z * m[11] + m[15];
   return [
      (x * m[0] + y * m[4] + z * m[8] + m[12]) / w,
      (x * m[1] + y * m[5] + z * m[9] + m[13]) / w,
      (x * m[2] + y * m[6] + z * m[10] + m[14]) / w,
   ];
}

function sfValue(sf)
{
   if (!sf) return null;
   const v = typeof sf.getValue === "function" ? sf.getValue() : sf;
   return v || null;
}

// The node that actually renders: PROTO instances delegate to their first body node.
function innerNode(node)
{
   try
   {
      const inner = node.getInnerNode();
      return inner || node;
   }
   catch (e)
   {
      return node; // e.g. an EXTERNPROTO that never loaded
   }
}

function fieldNodes(node, fieldName)
{
   let field;
   try { field = node.getField(fieldName); } catch (e) { return [ ]; }
   if (!field) return [ ];
   if (field.getType && field.getType() === X3DConstants.SFNode)
   {
      const v = sfValue(field);
      return v ? [v] : [ ];
   }
   const out = [ ];
   for (const sf of field)
   {
      const v = sfValue(sf);
      if (v) out.push(v);
   }
   return out;
}

// Children along which transforms accumulate, by node kind.
function traversalChildren(node)
{
   if (isType(node, X3DConstants.HAnimHumanoid))
      return fieldNodes(node, "skeleton");
   for (const name of ["children"])
   {
      if (node.getFieldDefinitions && node.getFieldDefinitions().has && node.getFieldDefinitions().has(name))
         return fieldNodes(node, name);
      try { if (node.getField(name)) return fieldNodes(node, name); } catch (e) { }
   }
   return [ ];
}

function hasField(node, name)
{
   try { return !!node.getField(name); } catch (e) { return false; }
}

function localMatrix(node)
{
   if (isType(node, X3DConstants.X3DTransformMatrix3DNode) || isType(node, X3DConstants.HAnimHumanoid) ||
       isType(node, X3DConstants.Billboard))
      return matArray(node.getMatrix());
   return null;
}

// Walk the scene graph from the root nodes, collecting world matrices.
function collectJoints(scene, wantNames, notes)
{
   const internalScene = scene; // external X3DScene is the execution context in X_ITE
   const defNames = new Map(); // internal node -> DEF name (scene's own DEFs only)
   for (const named of scene.namedNodes)
   {
      const sfn = named;
      const n = sfValue(sfn);
      if (!n) continue;
      const name = n.getName();
      if (name) defNames.set(n, name);
   }

   const hanim = new Map();   // name -> position
   const defs = new Map();    // DEF name -> position
   const seen = new Map();    // node -> count (to detect USE)
   const stack = new Set();   // cycle guard

   function visit(outerNode, parentWorld)
   {
      if (!outerNode || stack.has(outerNode))
         return;
      const node = innerNode(outerNode);
      stack.add(outerNode);

      const local = localMatrix(node);
      const world = local ? mult(local, parentWorld) : parentWorld;

      const count = (seen.get(outerNode) || 0) + 1;
      seen.set(outerNode, count);

      // HAnimJoint, or an H-Anim 1.1 style PROTO instance "Joint" (VRML97): the joint is
      // at its center. (For the PROTO, the inner Transform's center is IS'd to it.)
      const protoJoint = outerNode !== node && outerNode.getTypeName() === "Joint" &&
                         isType(node, X3DConstants.X3DTransformMatrix3DNode) && hasField(outerNode, "name");
      if (isType(node, X3DConstants.HAnimJoint) || protoJoint)
      {
         // A joint without a name (X3D 3.3 allows only the 19774:2006 names) is keyed
         // by its DEF name.
         const name = outerNode.getField("name").getValue() || outerNode.getName();
         const c = node.getField("center").getValue();
         const pos = transformPoint(world, [c.x, c.y, c.z]);
         if (!name)
            notes.push(`HAnimJoint without a name or DEF ignored`);
         else if (hanim.has(name))
            notes.push(`HAnimJoint name '${name}' occurs more than once; first occurrence reported`);
         else
            hanim.set(name, pos);
      }

      const defName = defNames.get(outerNode);
      if (defName && isType(node, X3DConstants.Transform))
      {
         const pos = transformPoint(world, [0, 0, 0]);
         if (defs.has(defName))
            notes.push(`DEF ${defName} is instanced more than once (USE); first instance reported`);
         else
            defs.set(defName, pos);
      }

      for (const child of traversalChildren(node))
         visit(child, world);

      stack.delete(outerNode);
   }

   for (const sf of scene.rootNodes)
      visit(sfValue(sf), IDENTITY);

   const joints = { };
   for (const [name, pos] of defs)
      joints[name] = pos;
   for (const [name, pos] of hanim)
   {
      if (name in joints && defs.has(name))
         notes.push(`key '${name}' is both a DEF'd Transform and an HAnimJoint name; HAnimJoint reported`);
      joints[name] = pos;
   }

   if (wantNames && wantNames.length)
   {
      const picked = { };
      for (const n of wantNames)
      {
         if (n in joints)
            picked[n] = joints[n];
         else
            notes.push(`requested joint '${n}' not found`);
      }
      return picked;
   }
   return joints;
}

// fraction_changed of every DEF'd TimeSensor of the scene (what the interpolators saw).
function timeSensorFractions(scene)
{
   const out = { };
   for (const sf of scene.namedNodes)
   {
      const n = sfValue(sf);
      if (n && isType(n, X3DConstants.TimeSensor))
         out[n.getName()] = n.getField("fraction_changed").getValue();
   }
   return out;
}

// X_ITE rejects loadURL with a bare "Couldn't load X3D file."; the parser's message with
// line and column went to console.error. Put the position into the error itself. For
// XML that is not well-formed X_ITE only says "No suitable file handler found", so ask
// the DOM parser X_ITE uses (jsdom) for the position.
function describeLoadError(file, message, warnings)
{
   const parts = [message];
   for (const w of warnings)
   {
      const m = /Parser error at line[\s\S]*?(?=\n\*{20,}|$)/.exec(w);
      if (m)
      {
         const text = m[0].replace(/\s*\n\s*/g, " | ").trim();
         if (!parts.includes(text))
            parts.push(text);
         break;
      }
   }
   if (parts.length === 1)
   {
      try
      {
         const text = fs.readFileSync(file, "utf8");
         if (/^\s*(<\?xml|<!DOCTYPE|<X3D)/i.test(text))
         {
            const doc = new window.DOMParser().parseFromString(text, "application/xml");
            const errors = doc.getElementsByTagName("parsererror");
            if (errors.length)
            {
               const detail = errors[0].textContent.trim();
               const m = /^(\d+):(\d+):\s*(.*)$/s.exec(detail);
               parts.push(m ? `XML parse error at line ${m[1]}, column ${m[2]}: ${m[3]}` : `XML parse error: ${detail}`);
            }
         }
      }
      catch (e) { }
   }
   if (parts.length === 1 && warnings.length)
      parts.push(warnings[warnings.length - 1].replace(/^\w+: /, ""));
   return parts.join(" -- ");
}

function fileURL(file)
{
   return url.pathToFileURL(path.resolve(file)).href;
}

let browser = null;
let lastFrameClock = 0;

// One browser serves every file of a batch (creating one costs ~0.2 s of jsdom work).
// X_ITE renders a frame only when Date.now() is later than its last frame, and a world
// must be loaded at virtual time 0, so between files the browser's two private clock
// slots (last frame time and current time, both module-private Symbols) are rewound:
// we render a frame at a distinctive probe time and look for the two own Symbol
// properties holding exactly that value. If that ever stops matching (another X_ITE
// version), or with --fresh-browser, a new browser is made per file instead.
let freshBrowserPerFile = process.env.XITE_FRESH_BROWSER === "1";

function createBrowser()
{
   loadMode = true;
   clockSeconds = 0;
   const canvas = X3D.createBrowser();
   const b = canvas.browser;
   b.setBrowserOption("MaximumFrameRate", 1e15); // a frame needs only > 1e-15 s of progress
   b.setBrowserOption("Cache", false);
   return b;
}

async function rewindClock(b)
{
   loadMode = false;
   const probe = Math.floor(lastFrameClock) + 7777.1255;
   clockSeconds = probe;
   await b.nextFrame();
   const slots = Object.getOwnPropertySymbols(b).filter(sym => b[sym] === probe);
   if (slots.length !== 2)
      return false;
   for (const sym of slots)
      b[sym] = -1;      // the next frame at any time >= 0 renders
   clockSeconds = 0;
   b.advanceOnlyTime(); // X_ITE's current time = Date.now() = 0
   return b.getCurrentTime() === 0;
}

async function browserForNextFile()
{
   if (browser && !freshBrowserPerFile)
   {
      if (await rewindClock(browser))
      {
         loadMode = true;
         clockSeconds = 0;
         return browser;
      }
      freshBrowserPerFile = true;
   }
   if (browser)
   {
      try { browser.dispose(); } catch (e) { }
      browser = null;
   }
   browser = createBrowser();
   return browser;
}

async function renderAt(b, T)
{
   loadMode = false;
   let t = T;
   if (!(t > lastFrameClock))
      t = lastFrameClock + LOAD_STEP;
   clockSeconds = t;
   await b.nextFrame();
   lastFrameClock = t;
   return t;
}

// Per-file watchdog: a file that never finishes loading (or a frame that never comes)
// must not hang a whole batch. The stuck browser is dropped; the next file gets a new one.
const FILE_TIMEOUT_S = Number(process.env.XITE_FILE_TIMEOUT || 60);

async function processOneGuarded(entry)
{
   let timer;
   const timeout = new Promise(resolve =>
   {
      timer = setTimeout(() => resolve(null), FILE_TIMEOUT_S * 1000);
   });
   const result = await Promise.race([processOne(entry), timeout]);
   clearTimeout(timer);
   if (result)
      return result;
   const warnings = captured || [ ];
   captured = null;
   browser = null;
   return { file: entry.file, loaded: false,
            error: `harness: gave up after ${FILE_TIMEOUT_S} s (load or frame never completed)`,
            warnings, notes: [ ], frames: [ ] };
}

async function processOne(entry)
{
   const file = entry.file;
   const times = (entry.times || [ ]).map(Number);
   const names = entry.names || null;
   const result = { file, loaded: false, error: null, warnings: [ ], notes: [ ], frames: [ ] };
   captured = result.warnings;

   try
   {
      if (!fs.existsSync(file))
         throw new Error(`no such file: ${file}`);

      // Load at virtual time 0.
      const b = await browserForNextFile();
      lastFrameClock = 0;
      try
      {
         await b.loadURL(new X3D.MFString(fileURL(file)));
      }
      catch (error)
      {
         result.error = describeLoadError(file, formatArg(error), result.warnings);
         return result;
      }
      // Frames rendered while loading have advanced the clock by a hair.
      lastFrameClock = clockSeconds;

      const scene = b.currentScene;
      if (!scene)
      {
         result.error = "X_ITE reported no scene";
         return result;
      }
      result.loaded = true;

      // "start": {TimeSensor name: loop} starts those sensors now (≈ time 0), with that
      // loop flag: X_ITE's glTF import makes each animation a TimeSensor ("Timer1", …)
      // that it does not start by itself.
      for (const [name, loop] of Object.entries(entry.start || { }))
      {
         const sensor = scene.getNamedNode(name);
         sensor.loop = Boolean(loop);
         sensor.startTime = clockSeconds;
      }

      for (const [i, T] of times.entries())
         if (!Number.isFinite(T))
            throw new Error(`time #${i} is not a number: ${entry.times[i]}`);

      const order = times.map((T, i) => i).sort((i, j) => times[i] - times[j]);
      const frames = new Array(times.length);
      let prev = null;
      for (const i of order)
      {
         const T = times[i];
         if (prev && prev.time === T)
         {
            frames[i] = { ...prev, time: T };
            continue;
         }
         const clock = await renderAt(b, T);
         const joints = collectJoints(scene, names, result.notes);
         frames[i] = prev = { time: T, clock, joints, timesensors: timeSensorFractions(scene) };
      }
      result.frames = frames;
      result.notes = [...new Set(result.notes)];
   }
   catch (error)
   {
      result.error = result.error || `harness: ${formatArg(error)}`;
   }
   finally
   {
      if (captured === result.warnings)
         captured = null;
   }
   return result;
}

function parseArgs(argv)
{
   const args = { file: null, times: [0], names: null, batch: null };
   for (let i = 0; i < argv.length; ++i)
   {
      const a = argv[i];
      const value = () =>
      {
         if (i + 1 >= argv.length) usage(`missing value after ${a}`);
         return argv[++i];
      };
      if (a === "--times") args.times = value().split(",").filter(s => s.trim() !== "").map(Number);
      else if (a === "--names") args.names = value().split(",").filter(s => s !== "");
      else if (a === "--batch") args.batch = value();
      else if (a === "--fresh-browser") freshBrowserPerFile = true;
      else if (a === "-h" || a === "--help") usage(null);
      else if (a.startsWith("--")) usage(`unknown option ${a}`);
      else if (args.file === null) args.file = a;
      else usage(`unexpected argument ${a}`);
   }
   if (!args.batch && !args.file) usage("no FILE given");
   return args;
}

function usage(message)
{
   if (message) realConsole.error(`xite_sample.js: ${message}`);
   realConsole.error("usage: node xite_sample.js FILE --times 0,0.5,1.2 [--names a,b,c]\n" +
                     "       node xite_sample.js --batch LIST.json   (LIST = [{\"file\":...,\"times\":[...]}, ...])");
   process.exit(message ? 2 : 0);
}

function finish(text, code)
{
   process.stdout.write(text + "\n", () => process.exit(code));
}

async function main()
{
   const args = parseArgs(process.argv.slice(2));
   if (args.batch)
   {
      const list = JSON.parse(fs.readFileSync(args.batch, "utf8"));
      if (!Array.isArray(list)) usage("batch file must hold a JSON list");
      const results = [ ];
      for (const entry of list)
      {
         if (typeof entry === "string")
            results.push(await processOneGuarded({ file: entry, times: [0] }));
         else
            results.push(await processOneGuarded(entry));
      }
      finish(JSON.stringify(results), 0);
   }
   else
   {
      const result = await processOneGuarded({ file: args.file, times: args.times, names: args.names });
      finish(JSON.stringify(result, null, 1), result.loaded ? 0 : 1);
   }
}

main().catch(error =>
{
   realConsole.error(`xite_sample.js: ${error && error.stack || error}`);
   process.exit(2);
});
