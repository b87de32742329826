// The page of `sherd segment --html` in headless Chromium: it draws the
// mesh offline (no request leaves the file), the picture is not blank, the
// colour switch and an edge-line switch change it, and a click on the
// fragment shows a face's descriptors.
//   node web/test/viewer_test.mjs SHERD WORKDIR [CHROMIUM]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const [sherd, workdir, browserPath = '/usr/bin/chromium'] = process.argv.slice(2);
if (!sherd || !workdir) {
  console.error('usage: node viewer_test.mjs SHERD WORKDIR [CHROMIUM]');
  process.exit(2);
}

let passed = 0, failed = 0;
function check(ok, what) {
  if (ok) ++passed;
  else ++failed;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
}

// A 30 × 20 × 12 box on a 0.5 grid whose top is a rough break.
function roughBox() {
  const h = 0.5, [A, B, C] = [30, 20, 12];
  const index = new Map(), v = [], f = [];
  let seed = 12345;
  const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const vertex = (x, y, z) => {
    const key = `${x.toFixed(4)},${y.toFixed(4)},${z.toFixed(4)}`;
    if (!index.has(key)) {
      const top = Math.abs(z - C) < 1e-9 && x > 1e-9 && x < A - 1e-9 && y > 1e-9 && y < B - 1e-9;
      const dz = top ? 0.6 * Math.sin(x * 0.9) * Math.cos(y * 0.7) + 0.35 * (random() - 0.5) : 0;
      v.push([x, y, z + dz]);
      index.set(key, v.length);
    }
    return index.get(key);
  };
  const patch = (o, u, w, nu, nw) => {
    for (let j = 0; j < nw; ++j)
      for (let i = 0; i < nu; ++i) {
        const at = (a, b) => vertex(o[0] + a * u[0] + b * w[0], o[1] + a * u[1] + b * w[1], o[2] + a * u[2] + b * w[2]);
        const p = at(i * h, j * h), q = at((i + 1) * h, j * h), r = at((i + 1) * h, (j + 1) * h), s = at(i * h, (j + 1) * h);
        f.push([p, q, r], [p, r, s]);
      }
  };
  const [X, Y, Z] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  patch([0, 0, 0], Y, X, B / h, A / h);
  patch([0, 0, C], X, Y, A / h, B / h);
  patch([0, 0, 0], X, Z, A / h, C / h);
  patch([0, B, 0], Z, X, C / h, A / h);
  patch([0, 0, 0], Z, Y, C / h, B / h);
  patch([A, 0, 0], Y, Z, B / h, C / h);
  return v.map((p) => `v ${p.join(' ')}`).join('\n') + '\n' + f.map((t) => `f ${t.join(' ')}`).join('\n') + '\n';
}

function decode(buffer) {
  return PNG.sync.read(buffer);
}

/// Share of pixels that differ from `background` (RGB), and distinct colours.
function content(png, background) {
  let differ = 0;
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (Math.abs(r - background[0]) + Math.abs(g - background[1]) + Math.abs(b - background[2]) > 12) ++differ;
    colours.add((r << 16) | (g << 8) | b);
  }
  return { share: differ / (png.width * png.height), colours: colours.size };
}

function changed(a, b) {
  let differ = 0;
  for (let i = 0; i < a.data.length; i += 4)
    if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]) > 24)
      ++differ;
  return differ / (a.width * a.height);
}

fs.rmSync(workdir, { recursive: true, force: true });
fs.mkdirSync(workdir, { recursive: true });
const mesh = path.join(workdir, 'rough_box.obj');
fs.writeFileSync(mesh, roughBox());
const out = path.join(workdir, 'out');
console.log(execFileSync(sherd, ['segment', '-q', mesh, '-o', out, '--html']).toString().trim());
const page = path.join(out, 'rough_box.html');
check(fs.existsSync(page), 'sherd wrote rough_box.html');

const profile = fs.mkdtempSync(path.join(workdir, 'profile-'));
// A new empty profile (playwright passes it as --user-data-dir).
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: browserPath,
  headless: true,
  viewport: { width: 1100, height: 700 },
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync',
    // WebGL without a GPU: Chromium's software renderer.
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const tab = browser.pages()[0] ?? (await browser.newPage());
  const requests = [];
  tab.on('request', (r) => {
    if (!/^(file|data|blob):/.test(r.url())) requests.push(r.url());
  });
  const errors = [];
  tab.on('pageerror', (e) => errors.push(String(e)));
  await tab.goto(pathToFileURL(page).href);
  await tab.waitForFunction(() => window.sherdViewer && (window.sherdViewer.drawn || window.sherdViewer.error), null,
    { timeout: 60000 });
  const state = await tab.evaluate(() => ({ drawn: window.sherdViewer.drawn, error: window.sherdViewer.error }));
  check(state.drawn && !state.error, `the mesh has drawn${state.error ? ` (${state.error})` : ''}`);
  const view = tab.locator('#view');
  const background = [0x2c, 0x30, 0x37];
  const first = decode(await view.screenshot());
  const c = content(first, background);
  check(c.share > 0.1 && c.colours > 50, `the view is not blank (${(100 * c.share).toFixed(1)} % drawn, ${c.colours} colours)`);
  fs.writeFileSync(path.join(workdir, 'faces.png'), PNG.sync.write(first));

  await tab.getByLabel('roughness heat map').check();
  const heat = decode(await view.screenshot());
  const byHeat = changed(first, heat);
  check(byHeat > 0.05, `the roughness heat map changes the picture (${(100 * byHeat).toFixed(1)} % of pixels)`);
  fs.writeFileSync(path.join(workdir, 'roughness.png'), PNG.sync.write(heat));

  await tab.locator('input[data-kind=outline]').uncheck();
  const noOutline = decode(await view.screenshot());
  const byLines = changed(heat, noOutline);
  check(byLines > 0.0005, `hiding the outlines changes the picture (${(100 * byLines).toFixed(2)} % of pixels)`);

  const box = await view.boundingBox();
  await tab.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  const face = await tab.locator('#face').innerText();
  check(/vertices/.test(face) && /(fracture|original)/.test(face), `a click shows a face's descriptors (${face.split('\n')[0]})`);

  check(requests.length === 0, `nothing fetched from outside the file (${requests.length} requests)`);
  check(errors.length === 0, `no script errors${errors.length ? `: ${errors.join('; ')}` : ''}`);
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
