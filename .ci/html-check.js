// The browser side of .ci/html-check (see there): drives headless Chromium through the
// DevTools protocol over --remote-debugging-pipe (NUL-separated JSON on file descriptors 3
// and 4), so plain node suffices. Usage: node html-check.js FOLDER [SCREENSHOT.png].
'use strict';

const { spawn } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { pathToFileURL, fileURLToPath } = require('url');

const TIMEOUT_MS = 120000;
const WIDTH = 1280;
const MAX_SHOT_HEIGHT = 16000;

const folder = path.resolve(process.argv[2] || '.');
const page = path.join(folder, 'report.html');
const shot = path.resolve(process.argv[3] || path.join(folder, 'report-screenshot.png'));
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'railwear-html-check-'));

const problems = [];
const child = spawn(chromium, [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-extensions', '--disable-default-apps', '--mute-audio', '--hide-scrollbars',
  `--user-data-dir=${profile}`, '--remote-debugging-pipe', 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let chromeLog = '';
child.stderr.on('data', (d) => { chromeLog = (chromeLog + d).slice(-4000); });

const toChrome = child.stdio[3];
const fromChrome = child.stdio[4];
let nextId = 1;
const pending = new Map();
const waiters = [];
const handlers = [];
let buffered = '';
fromChrome.on('data', (chunk) => {
  buffered += chunk.toString('utf8');
  let end;
  while ((end = buffered.indexOf('\0')) >= 0) {
    const msg = JSON.parse(buffered.slice(0, end));
    buffered = buffered.slice(end + 1);
    if (msg.id !== undefined && pending.has(msg.id)) {
      const p = pending.get(msg.id);
      pending.delete(msg.id);
      if (msg.error) p.reject(new Error(`${p.method}: ${msg.error.message}`));
      else p.resolve(msg.result);
    } else if (msg.method) {
      handlers.forEach((h) => h(msg));
      for (let i = waiters.length - 1; i >= 0; i--) {
        if (waiters[i].method === msg.method) { waiters[i].resolve(msg.params); waiters.splice(i, 1); }
      }
    }
  }
});

function send(method, params = {}, sessionId = undefined) {
  const id = nextId++;
  const msg = { id, method, params };
  if (sessionId) msg.sessionId = sessionId;
  toChrome.write(JSON.stringify(msg) + '\0');
  return new Promise((resolve, reject) => pending.set(id, { resolve, reject, method }));
}

function waitFor(method) {
  return new Promise((resolve) => waiters.push({ method, resolve }));
}

// Everything the page asks for must be the page itself, a file of its folder, or data:.
function insideFolder(url) {
  if (url.startsWith('data:') || url === 'about:blank') return true;
  if (!url.startsWith('file://')) return false;
  const p = fileURLToPath(url.split('#')[0]);
  return path.dirname(p) === folder;
}

const requests = new Map();
handlers.push((msg) => {
  const p = msg.params || {};
  switch (msg.method) {
    case 'Runtime.consoleAPICalled':
      if (p.type === 'error' || p.type === 'assert') {
        problems.push(`console.${p.type}: ${p.args.map((a) => a.value ?? a.description).join(' ')}`);
      }
      break;
    case 'Runtime.exceptionThrown':
      problems.push(`exception: ${p.exceptionDetails.text} ${p.exceptionDetails.exception?.description ?? ''}`);
      break;
    case 'Log.entryAdded':
      if (p.entry.level === 'error') problems.push(`log error (${p.entry.source}): ${p.entry.text} ${p.entry.url ?? ''}`);
      break;
    case 'Network.requestWillBeSent':
      requests.set(p.requestId, p.request.url);
      if (!insideFolder(p.request.url)) problems.push(`request outside the folder: ${p.request.url}`);
      break;
    case 'Network.loadingFailed':
      problems.push(`failed request: ${requests.get(p.requestId) ?? p.requestId}: ${p.errorText}`);
      break;
    case 'Network.responseReceived':
      if (p.response.status >= 400) problems.push(`HTTP ${p.response.status}: ${p.response.url}`);
      break;
    default:
  }
});

// The DOM facts the checks need, read in the page.
const FACTS = `(() => {
  const figures = Array.from(document.querySelectorAll('figure.plot > svg'));
  const drawn = figures.filter((s) => { const r = s.getBoundingClientRect(); return r.width > 50 && r.height > 50; });
  const tables = Array.from(document.querySelectorAll('table.sortable')).map((t) => ({
    id: t.id, rows: t.tBodies[0].rows.length, columns: t.tHead.rows[0].cells.length,
  }));
  const links = Array.from(document.querySelectorAll('[href]')).map((a) => a.getAttribute('href'));
  const badAnchors = links.filter((h) => h.startsWith('#') && !document.getElementById(h.slice(1)));
  return { plots: figures.length, drawn: drawn.length, svgs: document.querySelectorAll('svg').length,
    scripts: Array.from(document.scripts).filter((s) => s.src).length, tables, links, badAnchors,
    title: document.title, height: document.documentElement.scrollHeight };
})()`;

// The sort keys of column `col` of table `id` and the rows' identities (their texts).
function columnState(id, col) {
  return `(() => {
    const t = document.getElementById(${JSON.stringify(id)});
    const rows = Array.from(t.tBodies[0].rows);
    const numeric = t.tHead.rows[0].cells[${col}].getAttribute('data-type') === 'num';
    return {
      keys: rows.map((r) => { const c = r.cells[${col}]; const v = c.hasAttribute('data-v') ? c.getAttribute('data-v') : c.textContent;
        return numeric ? (v === '' ? null : parseFloat(v)) : v; }),
      order: rows.map((r) => r.textContent),
      sort: t.tHead.rows[0].cells[${col}].getAttribute('aria-sort'),
      header: t.tHead.rows[0].cells[${col}].textContent,
    };
  })()`;
}

function headerBox(id, col) {
  return `(() => {
    const th = document.getElementById(${JSON.stringify(id)}).tHead.rows[0].cells[${col}];
    th.scrollIntoView({ block: 'center' });
    const r = th.getBoundingClientRect();
    const x = r.left + r.width / 2, y = r.top + r.height / 2;
    const hit = document.elementFromPoint(x, y);
    return { x, y, onHeader: hit === th || th.contains(hit) };
  })()`;
}

function sorted(keys, up) {
  const defined = keys.filter((k) => k !== null);
  const firstNull = keys.indexOf(null);
  if (firstNull >= 0 && keys.slice(firstNull).some((k) => k !== null)) return false;
  for (let i = 1; i < defined.length; i++) {
    if (up ? defined[i - 1] > defined[i] : defined[i - 1] < defined[i]) return false;
  }
  return true;
}

async function main() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const s = (method, params) => send(method, params, sessionId);
  const evaluate = async (expression) => {
    const r = await s('Runtime.evaluate', { expression, returnByValue: true });
    if (r.exceptionDetails) throw new Error(`evaluate: ${r.exceptionDetails.text}`);
    return r.result.value;
  };
  await s('Page.enable');
  await s('Runtime.enable');
  await s('Log.enable');
  await s('Network.enable');
  await s('Emulation.setDeviceMetricsOverride', { width: WIDTH, height: 1000, deviceScaleFactor: 1, mobile: false });
  const loaded = waitFor('Page.loadEventFired');
  const nav = await s('Page.navigate', { url: pathToFileURL(page).href });
  if (nav.errorText) throw new Error(`cannot open ${page}: ${nav.errorText}`);
  await loaded;

  const facts = await evaluate(FACTS);
  const svgFiles = fs.readdirSync(folder).filter((f) => f.endsWith('.svg'));
  if (facts.plots !== svgFiles.length) problems.push(`${facts.plots} plots on the page, ${svgFiles.length} SVG files in the folder`);
  if (facts.svgs !== facts.plots) problems.push(`${facts.svgs} <svg> elements, ${facts.plots} of them plots`);
  if (facts.drawn !== facts.plots) problems.push(`only ${facts.drawn} of ${facts.plots} plots are drawn at a visible size`);
  if (facts.scripts > 0) problems.push(`${facts.scripts} external scripts`);
  if (facts.tables.length < 3) problems.push(`${facts.tables.length} sortable tables, expected 3`);
  for (const t of facts.tables) if (t.rows === 0) problems.push(`table ${t.id} has no rows`);
  for (const a of facts.badAnchors) problems.push(`link to missing anchor ${a}`);
  for (const h of facts.links) {
    if (h.startsWith('#') || h === 'data:,') continue;
    if (h.includes('/') || h.includes(':') || !fs.existsSync(path.join(folder, decodeURIComponent(h)))) {
      problems.push(`link ${h} is not a file of the folder`);
    }
  }

  // Sorting: in every table, the first numeric column with two distinct values is clicked
  // twice (real mouse events at the header's centre).
  const sortedBy = [];
  for (const t of facts.tables) {
    let col = -1;
    let before = null;
    for (let c = 0; c < t.columns && col < 0; c++) {
      const st = await evaluate(columnState(t.id, c));
      const distinct = new Set(st.keys.filter((k) => k !== null && typeof k === 'number'));
      if (distinct.size >= 2) { col = c; before = st; }
    }
    if (col < 0) { if (t.rows > 1) problems.push(`table ${t.id}: no numeric column with two distinct values to sort`); continue; }
    const orders = [];
    for (const up of [true, false]) {
      const box = await evaluate(headerBox(t.id, col));
      if (!box.onHeader) problems.push(`table ${t.id}: header ${before.header} is covered at its centre`);
      for (const type of ['mouseMoved', 'mousePressed', 'mouseReleased']) {
        await s('Input.dispatchMouseEvent', { type, x: box.x, y: box.y, button: 'left', clickCount: 1 });
      }
      const st = await evaluate(columnState(t.id, col));
      const want = up ? 'ascending' : 'descending';
      if (st.sort !== want) problems.push(`table ${t.id}: after the click, aria-sort = ${st.sort}, expected ${want}`);
      if (!sorted(st.keys, up)) problems.push(`table ${t.id}: column ${before.header} not ${want} after the click: ${JSON.stringify(st.keys)}`);
      orders.push(st.order.join('\n'));
    }
    if (orders.every((o) => o === before.order.join('\n'))) problems.push(`table ${t.id}: clicking ${before.header} did not reorder the rows`);
    sortedBy.push(`${t.id}: "${before.header}"`);
  }

  // Full-page screenshot from the top.
  await evaluate('window.scrollTo(0, 0)');
  const height = Math.min(facts.height, MAX_SHOT_HEIGHT);
  const png = await s('Page.captureScreenshot', {
    format: 'png', captureBeyondViewport: true, clip: { x: 0, y: 0, width: WIDTH, height, scale: 1 },
  });
  fs.writeFileSync(shot, Buffer.from(png.data, 'base64'));
  // HTML_CHECK_CROPS=1: also the page in 1400 px tall pieces (SHOT-1.png, …), to look at.
  if (process.env.HTML_CHECK_CROPS) {
    for (let y = 0, k = 1; y < height; y += 1400, k++) {
      const clip = { x: 0, y, width: WIDTH, height: Math.min(1400, height - y), scale: 1 };
      const part = await s('Page.captureScreenshot', { format: 'png', captureBeyondViewport: true, clip });
      fs.writeFileSync(shot.replace(/\.png$/, '') + `-${k}.png`, Buffer.from(part.data, 'base64'));
    }
  }

  // Let late console messages or requests arrive before judging.
  await new Promise((r) => setTimeout(r, 300));
  return { facts, sortedBy, height };
}

function finish(code) {
  try { toChrome.write(JSON.stringify({ id: nextId++, method: 'Browser.close', params: {} }) + '\0'); } catch (e) { /* gone */ }
  const kill = setTimeout(() => child.kill('SIGKILL'), 5000);
  child.once('exit', () => {
    clearTimeout(kill);
    fs.rmSync(profile, { recursive: true, force: true });
    process.exit(code);
  });
  if (child.exitCode !== null) { fs.rmSync(profile, { recursive: true, force: true }); process.exit(code); }
}

const timer = setTimeout(() => {
  console.error(`html-check: timed out after ${TIMEOUT_MS / 1000} s\n${chromeLog}`);
  finish(1);
}, TIMEOUT_MS);
child.on('error', (e) => { console.error(`html-check: cannot start ${chromium}: ${e.message}`); process.exit(1); });

main().then(({ facts, sortedBy, height }) => {
  clearTimeout(timer);
  if (problems.length > 0) {
    console.error(`html-check: ${page} FAILED:\n  ${problems.join('\n  ')}`);
    finish(1);
    return;
  }
  console.log(`html-check: ${page} OK ("${facts.title}")`);
  console.log(`  ${facts.plots} plots drawn (= SVG files in the folder), no console error, no failed or outside request`);
  console.log(`  tables: ${facts.tables.map((t) => `${t.id} ${t.rows} rows`).join(', ')}`);
  console.log(`  sorted by a click (ascending, then descending): ${sortedBy.join(', ')}`);
  console.log(`  ${facts.links.length} links, all to files of the folder or anchors of the page`);
  console.log(`  screenshot ${shot} (${WIDTH} x ${height} px)`);
  finish(0);
}, (e) => {
  clearTimeout(timer);
  console.error(`html-check: ${e.message}\n${chromeLog}`);
  finish(1);
});
