// Side-by-side comparison image for docs/vrm.md: [peer | sumi | difference], each panel the
// crop `x,y,w,h` of the two same-size PNGs, the difference panel red where any channel
// differs by more than `threshold` levels (default 15, about 6 %) and a dimmed sumi elsewhere.
// Usage: node tools/peer/side_by_side.mjs PEER.png SUMI.png OUT.png [x,y,w,h] [threshold] [zoom]
// (`zoom`: each pixel drawn as zoom x zoom, for close-ups).
// Reads PNGs with the peer's reader (../shared/peer/pngdiff.mjs, beside the checkout).
import fs from 'node:fs';
import zlib from 'node:zlib';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { readPng } = await import(path.join(here, '../../../shared/peer/pngdiff.mjs'));

const [peerFile, sumiFile, outFile, cropArg, thresholdArg, zoomArg] = process.argv.slice(2);
if (!outFile) {
  console.error('usage: side_by_side.mjs PEER.png SUMI.png OUT.png [x,y,w,h] [threshold]');
  process.exit(2);
}
const peer = readPng(peerFile);
const sumi = readPng(sumiFile);
if (peer.width !== sumi.width || peer.height !== sumi.height) {
  console.error(`sizes differ: ${peer.width}x${peer.height} vs ${sumi.width}x${sumi.height}`);
  process.exit(1);
}
const [cx, cy, cw, ch] = cropArg ? cropArg.split(',').map(Number) : [0, 0, peer.width, peer.height];
const threshold = thresholdArg ? Number(thresholdArg) : 15;
const zoom = zoomArg ? Math.max(1, Math.floor(Number(zoomArg))) : 1;

const panel = cw * zoom;
const width = panel * 3;
const height = ch * zoom;
const rows = Buffer.alloc((width * 3 + 1) * height);
for (let oy = 0; oy < height; oy++) {
  const row = oy * (width * 3 + 1);
  const y = Math.floor(oy / zoom);
  for (let ox = 0; ox < panel; ox++) {
    const x = Math.floor(ox / zoom);
    const src = ((cy + y) * peer.width + cx + x) * 4;
    let diff = 0;
    for (let c = 0; c < 3; c++) {
      diff = Math.max(diff, Math.abs(peer.data[src + c] - sumi.data[src + c]));
    }
    for (let c = 0; c < 3; c++) {
      rows[row + 1 + ox * 3 + c] = peer.data[src + c];
      rows[row + 1 + (panel + ox) * 3 + c] = sumi.data[src + c];
      const dim = Math.round(sumi.data[src + c] * 0.35 + 80);
      rows[row + 1 + (2 * panel + ox) * 3 + c] = diff > threshold ? (c === 0 ? 255 : 0) : dim;
    }
  }
}

const crcTable = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(buf) {
  let c = 0xffffffff;
  for (const b of buf) c = crcTable[(c ^ b) & 255] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
function chunk(type, data) {
  const len = Buffer.alloc(4);
  len.writeUInt32BE(data.length);
  const body = Buffer.concat([Buffer.from(type, 'latin1'), data]);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(body));
  return Buffer.concat([len, body, crc]);
}
const ihdr = Buffer.alloc(13);
ihdr.writeUInt32BE(width, 0);
ihdr.writeUInt32BE(height, 4);
ihdr[8] = 8;
ihdr[9] = 2;
const png = Buffer.concat([
  Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
  chunk('IHDR', ihdr),
  chunk('IDAT', zlib.deflateSync(rows, { level: 9 })),
  chunk('IEND', Buffer.alloc(0)),
]);
fs.writeFileSync(outFile, png);
console.log(`wrote ${outFile} (${width}x${height})`);
