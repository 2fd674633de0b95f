// Runs views.html in headless Chromium on lavapipe (ANGLE/Vulkan) with the peer's installed
// packages and server (PEER_WORK, default target/peer) and prints its result as JSON.
// Usage: node tools/peer/views/run.mjs [size] [views] [rounds] [aa: 0|1]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const work = path.resolve(process.env.PEER_WORK || 'target/peer');
const { chromium } = await import(path.join(work, 'node_modules/playwright-core/index.mjs'));
const { startServer } = await import(path.join(work, 'server.mjs'));
const [size = '768', views = '8', rounds = '3', aa = '0'] = process.argv.slice(2);
const icd = '/usr/share/vulkan/icd.d/lvp_icd.x86_64.json';
const udd = fs.mkdtempSync(path.join(os.tmpdir(), 'views-chromium-'));
const proc = spawn(process.env.CHROME || '/usr/bin/chromium', [
  '--headless', '--no-sandbox', '--no-first-run', '--disable-background-networking',
  '--remote-debugging-address=127.0.0.1', '--remote-debugging-port=0',
  '--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1',
  '--use-angle=vulkan', '--ignore-gpu-blocklist', '--disable-gpu-driver-bug-workarounds',
  `--user-data-dir=${udd}`, 'about:blank',
], { env: { ...process.env, VK_ICD_FILENAMES: icd, VK_DRIVER_FILES: icd }, stdio: ['ignore', 'ignore', 'pipe'] });
const ws = await new Promise((resolve, reject) => {
  let buf = '';
  proc.stderr.on('data', (d) => {
    buf += d;
    const m = buf.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  proc.on('exit', (c) => reject(new Error(`chromium exited (${c})`)));
});
const server = await startServer();
const browser = await chromium.connectOverCDP(ws);
const page = await (browser.contexts()[0] || await browser.newContext()).newPage();
const base = `http://127.0.0.1:${server.address().port}`;
await page.goto(`${base}/web/views.html?size=${size}&views=${views}&rounds=${rounds}&aa=${aa}`);
await page.waitForFunction(() => window.__views && window.__views.done, null, { timeout: 600000, polling: 100 });
const result = await page.evaluate(() => window.__views.result);
console.log(JSON.stringify(result));
await browser.close().catch(() => {});
proc.kill('SIGKILL');
server.close();
await new Promise((r) => (proc.exitCode !== null ? r() : proc.once('exit', r)));
try {
  fs.rmSync(udd, { recursive: true, force: true, maxRetries: 10, retryDelay: 200 });
} catch (e) {
  console.error(`warn: could not remove ${udd}: ${e.code}`);
}
