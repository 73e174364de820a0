// The page of `reachdb view` in headless Chromium, driven over the DevTools
// protocol (Node 20's WebSocket, --experimental-websocket): it loads from a
// file:// URL with every host unresolvable, fetches nothing but itself,
// lists every clip, plays one (its time advances), pauses, scrubs and
// filters, keeps hostile names as text, and a screenshot shows the figure
// in the body's colours (counted by cairo, png_colour_count).
//   node --experimental-websocket viewer_check.mjs CHROMIUM PAGE.html CLIPS PNG_COLOUR_COUNT WORK
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [chromium, page, clipsText, countTool, work] = process.argv.slice(2);
const expectedClips = Number(clipsText);
const kTimeoutMs = 90000;  // the whole check; Chromium starts in a few seconds even on a busy machine
// Lambert-lit capsule colours vary with the light; these bounds hold for the
// body blue (0x7399cc) and the reaching arm orange (0xd97319) in the page's light.
const kMinFigurePx = 3000;  // a 1200 x 800 view of a 1.7 m body shows ~20,000

function fail(message) {
  console.log('FAILED: ' + message);
  process.exitCode = 1;
  throw new Error(message);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

fs.rmSync(path.join(work, 'chromium-profile'), { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const browser = spawn(chromium, [
  '--headless', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--no-sandbox', '--no-first-run', '--no-default-browser-check', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--host-resolver-rules=MAP * ~NOTFOUND',
  '--proxy-server=127.0.0.1:9', '--window-size=1200,800', '--remote-debugging-port=0',
  '--user-data-dir=' + path.join(work, 'chromium-profile'), 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe'] });
const guard = setTimeout(() => { console.log('FAILED: timed out'); browser.kill('SIGKILL'); process.exit(1); },
  kTimeoutMs);

try {
  const endpoint = await new Promise((resolve, reject) => {
    let text = '';
    browser.stderr.on('data', (d) => {
      text += d;
      const m = text.match(/DevTools listening on (ws:\/\/\S+)/);
      if (m) resolve(m[1]);
    });
    browser.on('exit', (code) => reject(new Error('chromium exited ' + code + ': ' + text)));
  });
  const port = new URL(endpoint).port;
  const targets = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
  const target = targets.find((t) => t.type === 'page');
  const ws = new WebSocket(target.webSocketDebuggerUrl);
  await new Promise((r, j) => { ws.onopen = r; ws.onerror = j; });
  let next = 0;
  const pending = new Map(), events = [];
  ws.onmessage = (e) => {
    const msg = JSON.parse(e.data);
    if (msg.id !== undefined) pending.get(msg.id)(msg);
    else events.push(msg);
  };
  const send = (method, params = {}) => new Promise((resolve, reject) => {
    const id = ++next;
    pending.set(id, (msg) => (msg.error ? reject(new Error(method + ': ' + msg.error.message)) : resolve(msg.result)));
    ws.send(JSON.stringify({ id, method, params }));
  });
  const evaluate = async (expression) => {
    const r = await send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
    if (r.exceptionDetails) fail('page script ' + expression + ': ' + r.exceptionDetails.text);
    return r.result.value;
  };
  const state = () => evaluate('window.reachdbViewer && JSON.parse(JSON.stringify(window.reachdbViewer))');

  await send('Network.enable');
  await send('Runtime.enable');
  await send('Page.enable');
  const url = pathToFileURL(path.resolve(page)).href;
  await send('Page.navigate', { url });
  let s = null;
  for (let i = 0; i < 200 && !(s && s.current !== null && s.frames_drawn > 2); ++i) {
    await sleep(100);
    s = await state();
  }
  if (!s) fail('the page never set window.reachdbViewer');
  const errors = events.filter((e) => e.method === 'Runtime.exceptionThrown');
  if (errors.length) fail('page errors: ' + JSON.stringify(errors[0].params.exceptionDetails));
  if (!s.webgl) fail('no WebGL in headless Chromium');
  if (s.clips !== expectedClips || s.listed !== expectedClips) fail(`state ${JSON.stringify(s)}: expected ${expectedClips} clips listed`);
  const items = await evaluate("document.querySelectorAll('#list li').length");
  if (items !== expectedClips) fail(`${items} list items, expected ${expectedClips}`);
  if (s.current === null || !s.playing) fail('no clip plays after loading: ' + JSON.stringify(s));

  // Playing: the time advances (clips are 1-3 s; frames come every ~16 ms).
  const t0 = s.time_s;
  await sleep(400);
  const t1 = (await state()).time_s;
  if (!(t1 !== t0)) fail(`the time stayed at ${t0} s while playing`);
  // Pause holds the time; the scrub bar at half seeks to half the clip.
  await evaluate("document.getElementById('play').click()");
  const held = (await state()).time_s;
  await sleep(300);
  s = await state();
  if (s.playing || s.time_s !== held) fail(`paused at ${held} s, then ${JSON.stringify(s)}`);
  await evaluate("(() => { const r = document.getElementById('scrub'); r.value = '500'; r.dispatchEvent(new Event('input')); })()");
  const half = await evaluate('window.reachdbViewer.time_s');
  const length = await evaluate("parseFloat(document.getElementById('time').textContent.split('/')[1])");
  if (!(Math.abs(half - length / 2) < 0.02)) fail(`scrubbed to half: ${half} s of ${length} s`);

  // Another clip by a click in the list.
  const second = await evaluate("(() => { const li = document.querySelectorAll('#list li')[1]; li.click(); return window.reachdbViewer.current; })()");
  if (second === s.current) fail('clicking the second clip kept clip ' + second);

  // Filters: a height minimum above every clip lists none; cleared, all again.
  const setMin = (v) => evaluate(`(() => { const i = document.querySelector('#filters input[data-field=height_m][data-end=min]'); i.value = '${v}'; i.dispatchEvent(new Event('input')); return window.reachdbViewer.listed; })()`);
  if ((await setMin('9')) !== 0) fail('a 9 m height minimum still lists clips');
  if ((await setMin('')) !== expectedClips) fail('a cleared filter does not list every clip');

  // Hostile names stay text: the title and the imported file's note.
  const text = await evaluate("[document.title, document.getElementById('title').textContent, document.getElementById('notes').textContent, document.querySelectorAll('img, svg').length]");
  const library = '<svg onload=alert(2)>lib.db';
  if (!text[0].includes(library) || !text[1].includes(library)) fail('library name not shown as text: ' + text);
  if (!text[2].includes('<img src=x onerror=alert(1)>.bvh')) fail('imported file name not shown as text: ' + text[2]);
  if (text[3] !== 0) fail('hostile names became markup');

  // Nothing but the page itself was requested.
  const urls = events.filter((e) => e.method === 'Network.requestWillBeSent').map((e) => e.params.request.url);
  const foreign = urls.filter((u) => !u.startsWith('file:') && !u.startsWith('data:'));
  if (foreign.length) fail('the page fetched ' + foreign.join(', '));

  // The screenshot: the figure drawn (a paused mid-reach pose).
  await evaluate("(() => { const r = document.getElementById('scrub'); r.value = '600'; r.dispatchEvent(new Event('input')); })()");
  await sleep(300);
  const shot = await send('Page.captureScreenshot', { format: 'png' });
  const png = path.join(work, 'viewer-screenshot.png');
  fs.writeFileSync(png, Buffer.from(shot.data, 'base64'));
  const [w, h, blue, orange, red] = execFileSync(countTool, [png, '40', '7399cc', 'd97319', 'd91a1a'])
    .toString().trim().split(' ').map(Number);
  if (blue + orange < kMinFigurePx || orange < kMinFigurePx / 20 || red === 0)
    fail(`screenshot ${w} x ${h}: ${blue} body, ${orange} reaching-arm and ${red} goal pixels`);
  console.log(`OK: ${expectedClips} clips listed, played (${t0.toFixed(3)} -> ${t1.toFixed(3)} s), paused, scrubbed, filtered; ` +
    `screenshot ${w} x ${h} with ${blue} body, ${orange} arm, ${red} goal pixels; ${urls.length} requests, all file:`);
  ws.close();
} catch (e) {
  if (!process.exitCode) console.log('FAILED: ' + e.message);
  process.exitCode = 1;
} finally {
  clearTimeout(guard);
  browser.kill('SIGKILL');
}
