// Browser tests of cranio's HTML reports, in Debian's headless Chromium
// driven by playwright-core (report/web/node_modules). Run by ctest:
//   node report_test.mjs --case compare|atlas|photo|follow-up --html REPORT.html [--pdf REPORT.pdf]
//                        [--screenshots DIR [--map KEY] [--view front|back|left|right|top]]
// Exit 0: every check held; 1: a check failed (each failure is printed);
// 77: Chromium is not installed (ctest shows the test as skipped, with why).
import { existsSync, readFileSync, mkdirSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []),
);
const chromiumPath = process.env.CRANIO_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIPPED: ${chromiumPath} is missing; bash scripts/bootstrap installs Debian's chromium`);
  process.exit(77);
}
const { chromium } = await import(join(here, '../../report/web/node_modules/playwright-core/index.mjs'));

const failures = [];
function check(ok, what, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ': ' + detail : ''}`);
  if (!ok) failures.push(what);
}

// The head's extents (mm) from the page's own data block: what the
// silhouette must look like.
function extents(html, key) {
  const m = html.match(/<script type="application\/json" id="cranio-data">([\s\S]*?)<\/script>/);
  const data = JSON.parse(m[1]);
  const s = data.surfaces.find((x) => x.key === key);
  const b = Buffer.from(s.positions, 'base64');
  const p = new Float32Array(b.buffer, b.byteOffset, b.length / 4);
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; ++i) {
    lo[i % 3] = Math.min(lo[i % 3], p[i]);
    hi[i % 3] = Math.max(hi[i % 3], p[i]);
  }
  return { data, size: hi.map((h, k) => h - lo[k]) };
}

// Each plot's SVG drawn into a canvas: its share of inked pixels, bins, bands, lines.
async function plotInk(page) {
  return page.$$eval('.plot svg', async (svgs) => {
    const out = [];
    for (const svg of svgs) {
      if (!svg.getBoundingClientRect().width) continue; // the other palette's copy
      const img = new Image();
      img.src = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(new XMLSerializer().serializeToString(svg));
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      let ink = 0;
      for (let i = 3; i < px.length; i += 4) if (px[i] > 0) ++ink;
      out.push({ cls: svg.getAttribute('class'), ink: ink / (c.width * c.height), bins: svg.querySelectorAll('rect.bin').length,
        bands: svg.querySelectorAll('rect.band').length, lines: svg.querySelectorAll('path.line').length });
    }
    return out;
  });
}

// The findings block opens the page (compare, photo, follow-up): a row per
// measure, CVAI first with its CHOA class, above everything but "Read first".
async function findingsChecks(page, testCase) {
  const rows = await page.$$eval('table.findings tr', (trs) => trs.slice(1).map((tr) => [...tr.cells].map((c) => c.textContent)));
  check(rows.length >= 7, 'the findings block has a row per measure', `${rows.length} rows`);
  // A partial scan has no CVAI or CI: its lines say why instead of a class.
  const classed = (r, pattern) => pattern.test(r[5]) || (r[1] === '' && /unavailable/.test(r[0]));
  check(rows.length > 0 && /CVAI/.test(rows[0][0]) && classed(rows[0], /CHOA level [1-5]/),
    'the first finding is CVAI with its CHOA class', rows.length ? `${rows[0][0]} | ${rows[0][5]}` : '');
  check(rows.length > 1 && /cephalic|Head shape/i.test(rows[1][0]) && classed(rows[1], /cephalic/),
    'the cephalic index has its class', rows.length > 1 ? `${rows[1][0]} | ${rows[1][5]}` : '');
  const top = await page.$eval('table.findings', (t) => t.getBoundingClientRect().top);
  const below = await page.$$eval('h2', (hs) => hs.filter((h) => h.textContent !== 'Findings').map((h) => h.getBoundingClientRect().top));
  check(below.every((y) => y > top), 'the findings come before every other section');
  if (testCase === 'follow-up') {
    check(rows.some((r) => /^Trend: CVAI .* → .*CHOA level/.test(r[0])), 'the findings give the CVAI trend',
      rows.map((r) => r[0]).filter((t) => t.startsWith('Trend')).join(' | '));
  }
}

const html = readFileSync(args.html, 'utf8');
const sizeMb = Buffer.byteLength(html) / 1e6;
check(!/(src|href)\s*=\s*["']?(https?:|\/\/)/i.test(html), 'the page references nothing outside itself');
console.log(`     report.html ${sizeMb.toFixed(2)} MB`);

const browser = await chromium.launch({
  executablePath: chromiumPath,
  // Software WebGL (SwiftShader): this machine has no GPU. No background
  // networking: the page must work with none.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run'],
});
try {
  const context = await browser.newContext({ viewport: { width: 1200, height: 1000 }, offline: true });
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(e.message));
  const url = 'file://' + resolve(args.html);
  await context.route('**/*', (route) => {
    if (route.request().url() !== url) requests.push(route.request().url());
    return route.request().url() === url ? route.continue() : route.abort();
  });
  await page.goto(url);
  if (args.case !== 'atlas') await findingsChecks(page, args.case);
  if (args.case === 'follow-up') {
    const plots = await plotInk(page);
    check(plots.filter((p) => p.cls === 'chart' && p.ink > 0.02).length === 4,
      '4 follow-up plots render (CVAI, head circumference, cephalic index, scores)', plots.map((p) => p.ink.toFixed(3)).join(' '));
    const captions = await page.$$eval('h2', (hs) => hs.map((h) => h.textContent));
    for (const c of ['CVAI against the CHOA levels', 'Head circumference on the WHO standard', 'Cephalic index on the reference curve'])
      check(captions.some((t) => t.startsWith(c)), `the plot "${c}" is captioned`);
    check(requests.length === 0, 'no request leaves the page', requests.slice(0, 3).join(' '));
  } else {
    const ready = await page.waitForSelector('#viewer[data-ready="true"]', { timeout: 60000 }).then(() => true, () => false);
    check(ready, 'the 3D viewer starts offline');
    check(requests.length === 0, 'no request leaves the page', requests.slice(0, 3).join(' '));

    const snap = (opts) => page.evaluate((o) => window.cranioViewer.snapshot(o), opts);
    const key = args.case === 'atlas' ? 'mean' : 'a';
    const { data, size } = extents(html, key);
    await page.evaluate((k) => window.cranioViewer.setMode(k), key);

    // The silhouette: an orthographic view shows the head's extents, so the
    // box of drawn pixels has their aspect ratio (front: width / height,
    // left: length / height).
    await page.evaluate(() => window.cranioViewer.setView('front'));
    const front = await snap({ labels: false });
    const frontAspect = (front.box[2] - front.box[0]) / (front.box[3] - front.box[1]);
    check(front.covered > 0.05 && front.covered < 0.9, 'the canvas draws the head', `covered ${front.covered.toFixed(3)}`);
    check(Math.abs(frontAspect / (size[0] / size[1]) - 1) < 0.08, 'front silhouette has the head\'s width / height',
      `${frontAspect.toFixed(3)} drawn, ${(size[0] / size[1]).toFixed(3)} expected`);
    const cx = (front.box[0] + front.box[2]) / 2 / front.width, cy = (front.box[1] + front.box[3]) / 2 / front.height;
    check(Math.abs(cx - 0.5) < 0.1 && Math.abs(cy - 0.5) < 0.1, 'the head is centred', `${cx.toFixed(2)}, ${cy.toFixed(2)}`);
    await page.evaluate(() => window.cranioViewer.setView('left'));
    const left = await snap({ labels: false });
    const leftAspect = (left.box[2] - left.box[0]) / (left.box[3] - left.box[1]);
    check(Math.abs(leftAspect / (size[2] / size[1]) - 1) < 0.08, 'left silhouette has the head\'s length / height',
      `${leftAspect.toFixed(3)} drawn, ${(size[2] / size[1]).toFixed(3)} expected`);
    check(left.hash !== front.hash, 'the front and left views differ');
    // The buttons, as a user clicks them.
    await page.click('button[data-view="front"]');
    const clicked = await snap({ labels: false });
    check(clicked.hash === front.hash, 'the front button gives the front view again');
    await page.click('button[data-view="left"]');
    check((await snap({ labels: false })).hash === left.hash, 'the left button gives the left view');

    // Colour maps and palettes change the pixels.
    const maps = await page.$$eval('select.map option', (o) => o.map((x) => x.value));
    check(maps.length >= 2, 'several colour maps', maps.join(', '));
    await page.click('button[data-view="front"]');
    const first = await snap({ labels: false });
    await page.selectOption('select.map', maps[1]);
    const second = await snap({ labels: false });
    check(second.hash !== first.hash && Math.abs(second.mean - first.mean) > 0.5, 'switching the colour map changes the pixels',
      `${maps[0]} mean ${first.mean.toFixed(1)}, ${maps[1]} mean ${second.mean.toFixed(1)}`);
    check(Math.abs(second.covered - first.covered) < 0.01, 'the silhouette stays when the map changes');
    await page.selectOption('select.palette', 'colour_blind_safe');
    const cb = await snap({ labels: false });
    check(cb.hash !== second.hash, 'the colour-blind-safe palette changes the pixels');
    const barTitle = await page.textContent('.colour-bar .bar-title');
    check(/\(.+\)/.test(barTitle), 'the colour bar states its unit', barTitle);
    await page.selectOption('select.palette', 'thesis');
    if (data.surfaces.length > 1) {
      await page.selectOption('select.mode', 'side');
      const side = await snap({ labels: false });
      check(side.box[2] - side.box[0] > 1.5 * (first.box[2] - first.box[0]), 'side by side shows both surfaces');
    }
    await page.evaluate(() => window.cranioViewer.setView('front'));
    const withLabels = await snap({ labels: true });
    check(withLabels.hash !== (await snap({ labels: false })).hash, 'the patient\'s L and R are drawn');

    // The plots render: each SVG drawn into a canvas has ink.
    const plots = await plotInk(page);
    const expected = args.case === 'atlas' ? { chart: 4 } : { histogram: 2, chart: 2 };  // compare and photo
    for (const [cls, n] of Object.entries(expected))
      check(plots.filter((p) => p.cls === cls && p.ink > 0.02).length === n, `${n} ${cls} plots render`,
        plots.filter((p) => p.cls === cls).map((p) => p.ink.toFixed(3)).join(' '));
    for (const h of plots.filter((p) => p.cls === 'histogram'))
      check(h.bins === 144 && h.bands === 4, 'the histogram has 12 x 12 bins and the four bands outlined', `${h.bins} bins, ${h.bands} bands`);
    // A textured capture: the colouring "as photographed" draws its photograph.
    const photo = data.surfaces.find((x) => x.photo);
    if (args.case === 'photo' || photo) {
      check(!!photo, 'a surface carries its photograph');
      const titles = await page.$$eval('select.map option', (o) => o.map((x) => [x.value, x.textContent]));
      check(titles.some(([v, t]) => v === 'photo' && t.startsWith('as photographed')), 'the colourings offer "as photographed"',
        titles.map((x) => x[1]).join(', '));
      await page.evaluate((k) => window.cranioViewer.setMode(k), photo ? photo.key : key);
      await page.click('button[data-view="front"]');
      const current = await page.$eval('select.map', (m) => m.value);
      const before = await snap({ labels: false });
      await page.selectOption('select.map', 'photo');
      await page.waitForFunction(() => window.cranioViewer.surfaces.every((x) => !x.photoMaterial || x.photoReady), null,
        { timeout: 30000 });
      await page.evaluate(() => window.cranioViewer.render());
      const shot = await snap({ labels: false });
      check(shot.hash !== before.hash, 'the photograph changes the pixels', `mean ${before.mean.toFixed(1)} -> ${shot.mean.toFixed(1)}`);
      check(Math.abs(shot.covered - before.covered) < 0.01, 'the silhouette stays with the photograph');
      // The photograph's own colours: warmer (red over blue) than the grey-based maps.
      check(shot.red > shot.blue + 5, 'the drawn head has the photograph\'s skin tones',
        `red ${shot.red?.toFixed(1)}, blue ${shot.blue?.toFixed(1)}`);
      const dims = await page.evaluate(() => {
        const s = window.cranioViewer.surfaces.find((x) => x.photoMaterial);
        const img = s.photoMaterial.map.image;
        return [img.naturalWidth, img.naturalHeight];
      });
      check(Math.max(...dims) > 0 && Math.max(...dims) <= 2048, 'the photograph is embedded within its size limit', dims.join('x'));
      await page.selectOption('select.map', current);
      check((await snap({ labels: false })).hash === before.hash, 'leaving the photograph restores the map');
    }
    if (args.screenshots) {
      mkdirSync(args.screenshots, { recursive: true });
      await page.selectOption('select.mode', data.surfaces.length > 1 ? 'side' : key);
      await page.selectOption('select.map', args.map || maps[0]);
      if (args.view) await page.click(`button[data-view="${args.view}"]`);
      await (await page.$('#viewer')).screenshot({ path: join(args.screenshots, `${args.case}_viewer.png`) });
      await (await page.$('.plot')).screenshot({ path: join(args.screenshots, `${args.case}_plot.png`) });
      await page.screenshot({ path: join(args.screenshots, `${args.case}_page.png`) });
    }
  }
  check(errors.length === 0, 'no console errors', errors.slice(0, 3).join(' | '));

} finally {
  await browser.close();
}

if (args.pdf) {
  const text = execFileSync('pdftotext', ['-layout', args.pdf, '-'], { encoding: 'utf8' });
  const info = execFileSync('pdfinfo', [args.pdf], { encoding: 'utf8' });
  const pages = +(info.match(/Pages:\s+(\d+)/) || [0, 0])[1];
  const size = (info.match(/Page size:\s+([\d.]+) x ([\d.]+)/) || [0, 0, 0]).slice(1).map(Number);
  const a4 = Math.abs(size[0] - 595.3) < 1.5 && Math.abs(size[1] - 841.9) < 1.5;
  check(pages >= 2, 'the PDF has pages', `${pages}`);
  check(a4, 'the PDF is A4', (info.match(/Page size:.*/) || [''])[0]);
  const wanted = {
    atlas: ['Members by age and sex', 'Convergence', 'coordinate change'],
    'follow-up': ['Findings', 'Trend: CVAI', 'Measures per visit', 'Changes between visits'],
  }[args.case] || ['Findings', 'Flatness', 'LAFS', 'Relative changed surface area DS', 'Methods and measures'];
  for (const w of wanted) check(text.includes(w), `the PDF's text has "${w}"`);
  check(!text.includes('Drag to rotate'), 'the PDF leaves out the interactive view');
  if (args.case !== 'atlas') {
    const first = execFileSync('pdftotext', ['-f', '1', '-l', '1', '-layout', args.pdf, '-'], { encoding: 'utf8' });
    check(first.includes('Findings') && !first.includes('Methods and measures') && !first.includes('registration quality'),
      'page 1 of the PDF is the findings alone');
  }
}

console.log(failures.length ? `${failures.length} check(s) failed` : 'all checks held');
process.exit(failures.length ? 1 : 0);
