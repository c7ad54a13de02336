// The reference forward pass for people.ResnetReference (issue #18): runs
// FaceRecognitionNet of @vladmandic/face-api (its bundled TF.js CPU backend,
// its own weight decoding) on raw 150 x 150 RGB images and prints their
// 128-D descriptors, one JSON array per image, for the C++ test to compare.
//
// node face_reference.mjs PACKAGE_DIR INPUT.raw N
//   PACKAGE_DIR: node_modules/@vladmandic/face-api
//   INPUT.raw:   N images, 150 x 150 x 3 bytes each (row-major, RGB)
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import * as util from 'node:util';

const [pkg, input, nArg] = process.argv.slice(2);
const n = Number(nArg);
// The ESM bundle is built for browsers: its tfjs node platform gets an empty
// stand-in for node's 'util' module and fails constructing a TextEncoder at
// import. Lend it one for the import, then give the platform the real module.
Object.defineProperty(Object.prototype, 'TextEncoder', { value: util.TextEncoder, configurable: true });
let faceapi;
try {
  faceapi = await import(pathToFileURL(join(pkg, 'dist', 'face-api.esm.js')).href);
} finally {
  delete Object.prototype.TextEncoder;
}
const tf = faceapi.tf;
if (tf.env().platform) tf.env().platform.util = util;
await tf.setBackend('cpu');
await tf.ready();

const modelDir = join(pkg, 'model');
const manifest = JSON.parse(readFileSync(join(modelDir, 'face_recognition_model-weights_manifest.json'), 'utf8'));
const buffers = manifest.flatMap((group) => group.paths.map((p) => readFileSync(join(modelDir, p))));
const bytes = Buffer.concat(buffers);
const specs = manifest.flatMap((group) => group.weights);
const weightMap = tf.io.decodeWeights(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length), specs);
const net = new faceapi.FaceRecognitionNet();
net.loadFromWeightMap(weightMap);

const raw = readFileSync(input);
if (raw.length !== n * 150 * 150 * 3) throw new Error(`${input}: ${raw.length} bytes, expected ${n} x 150 x 150 x 3`);
for (let i = 0; i < n; ++i) {
  const pixels = new Float32Array(150 * 150 * 3);
  for (let k = 0; k < pixels.length; ++k) pixels[k] = raw[i * pixels.length + k];
  const t = tf.tensor4d(pixels, [1, 150, 150, 3]);
  const d = await net.computeFaceDescriptor(t);
  t.dispose();
  process.stdout.write(JSON.stringify(Array.from(d)) + '\n');
}
