// The reports' 3D view in a real browser (Debian's chromium, driven by playwright-core): every
// report given loads from file:// with no console error, no page error and no request
// outside its folder; the slider (driven by the keyboard, as a reader would) and the play
// button change the drawn configuration; hovering a bar names its body; dragging orbits and
// the wheel zooms; and a screenshot of the canvas matches the mechanism's shape: the drawn
// pixels fill the box of the projected segments (same aspect ratio), lie along the segments
// and nowhere else. Per kind, the drawn positions are checked against numbers the view does
// not produce:
//   four-bar  the crank pin A against the closed form a(cos(θ + q), sin(θ + q), 0) at the
//             frame's input q, the fixed pivots, the coupler and rocker lengths, and the
//             coupler point P against the report's motion.csv;
//   tsdam     unit 1's nodes against the report's deployment.csv (ring frame) at the frame's
//             time, and the ring opening: wider deployed than stowed;
//   generic   shape checks only.
// Usage: node view-browser.js PLAYWRIGHT_DIR CHROMIUM KIND:REPORT_DIR...
// Prints one line per check; exit 1 on any failure.
'use strict';
const path = require('path');
const fs = require('fs');
const os = require('os');
const zlib = require('zlib');
const { chromium } = require(path.resolve(process.argv[2], 'node_modules', 'playwright-core'));
const executable = process.argv[3];
const reports = process.argv.slice(4).map((a) => {
  const i = a.indexOf(':');
  return { kind: a.slice(0, i), dir: path.resolve(a.slice(i + 1)) };
});

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// PNG (8-bit RGB or RGBA, not interlaced: what Chromium writes) → {width, height, rgba}.
function decodePng(buf) {
  let pos = 8;
  let width = 0, height = 0, colour = 0, depth = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      depth = body[8];
      colour = body[9];
      if (body[12] !== 0) throw new Error('interlaced PNG');
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    pos += 12 + len;
  }
  if (depth !== 8 || (colour !== 2 && colour !== 6)) throw new Error(`PNG colour ${colour} depth ${depth}`);
  const bpp = colour === 6 ? 4 : 3;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? line[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let v = line[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      line[i] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 4; k++) out[(y * width + x) * 4 + k] = k < bpp ? line[x * bpp + k] : 255;
    }
    prev = line;
  }
  return { width, height, rgba: out };
}

function csv(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const cells = l.split(',').map(Number);
    const row = {};
    head.forEach((h, i) => { row[h] = cells[i]; });
    return row;
  });
}

function bbox(segs) {
  const b = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  for (const s of segs) {
    b.x0 = Math.min(b.x0, s.x1, s.x2); b.x1 = Math.max(b.x1, s.x1, s.x2);
    b.y0 = Math.min(b.y0, s.y1, s.y2); b.y1 = Math.max(b.y1, s.y1, s.y2);
  }
  return b;
}
const dist = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
const maxMove = (a, b) => Math.max(...a.map((s, i) => Math.hypot(s.x1 - b[i].x1, s.y1 - b[i].y1, s.x2 - b[i].x2, s.y2 - b[i].y2)));

// The screenshot against the drawn segments (canvas CSS px; the screenshot is at scale 1).
function shape(png, segs, what) {
  const ink = (x, y) => {
    if (x < 0 || y < 0 || x >= png.width || y >= png.height) return false;
    const i = (y * png.width + x) * 4;
    return png.rgba[i] < 235 || png.rgba[i + 1] < 235 || png.rgba[i + 2] < 235;
  };
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  for (let y = 0; y < png.height; y++) {
    for (let x = 0; x < png.width; x++) {
      if (ink(x, y)) {
        box.x0 = Math.min(box.x0, x); box.x1 = Math.max(box.x1, x);
        box.y0 = Math.min(box.y0, y); box.y1 = Math.max(box.y1, y);
      }
    }
  }
  const want = bbox(segs);
  // Lines are 2.5–3.5 px wide, joints dots of radius 2.2: the ink reaches ≤ 4 px past the ends.
  const pad = 4;
  const edges = [box.x0 - want.x0, box.x1 - want.x1, box.y0 - want.y0, box.y1 - want.y1];
  check(edges.every((e) => Math.abs(e) <= pad + 1),
    `${what}: ink box [${box.x0}, ${box.x1}] × [${box.y0}, ${box.y1}] px is the projected segments' box [${want.x0.toFixed(1)}, ${want.x1.toFixed(1)}] × [${want.y0.toFixed(1)}, ${want.y1.toFixed(1)}] ± ${pad} px`);
  // The aspect ratio, with the ink's margin past the segments' ends between 1 and 4 px.
  const aw = (box.x1 - box.x0 + 1) / (box.y1 - box.y0 + 1);
  const [w, h] = [want.x1 - want.x0, want.y1 - want.y0];
  const lo = (w + 2) / (h + 2 * pad), hi = (w + 2 * pad) / (h + 2);
  check(aw >= lo && aw <= hi, `${what}: aspect ratio of the ink ${aw.toFixed(3)} is the projection's ${(w / h).toFixed(3)} (with 1–4 px of margin: ${lo.toFixed(3)}–${hi.toFixed(3)})`);
  // Along every segment: ink (sampled every 3 px, the ends excluded).
  let along = 0, hit = 0;
  for (const s of segs) {
    const l = Math.hypot(s.x2 - s.x1, s.y2 - s.y1);
    for (let t = 3; t < l - 3; t += 3) {
      along += 1;
      if (ink(Math.round(s.x1 + (s.x2 - s.x1) * t / l), Math.round(s.y1 + (s.y2 - s.y1) * t / l))) hit += 1;
    }
  }
  check(along > 0 && hit / along > 0.98, `${what}: ${hit} of ${along} samples along the drawn segments are ink`);
  // Away from every segment (more than 6 px): background.
  const near = (x, y) => segs.some((s) => {
    const dx = s.x2 - s.x1, dy = s.y2 - s.y1, l2 = dx * dx + dy * dy;
    const t = l2 > 0 ? Math.max(0, Math.min(1, ((x - s.x1) * dx + (y - s.y1) * dy) / l2)) : 0;
    return Math.hypot(s.x1 + t * dx - x, s.y1 + t * dy - y) <= 6;
  });
  let away = 0, stray = 0;
  for (let y = 0; y < png.height; y += 4) {
    for (let x = 0; x < png.width; x += 4) {
      if (!near(x, y)) {
        away += 1;
        if (ink(x, y)) stray += 1;
      }
    }
  }
  check(stray === 0, `${what}: no ink away from the segments (${stray} of ${away} sampled pixels)`);
}

async function run(browser, r) {
  const page = await browser.newPage({ viewport: { width: 1100, height: 900 }, deviceScaleFactor: 1 });
  const errors = [];
  const outside = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (q) => {
    const u = q.url();
    if (!u.startsWith('file://' + r.dir + '/') && !u.startsWith('data:')) outside.push(u);
  });
  const url = 'file://' + path.join(r.dir, 'index.html');
  await page.goto(url, { waitUntil: 'load' });
  const name = `${r.kind} ${path.basename(r.dir)}`;
  const hooked = await page.evaluate(() => !!window.screwkitView);
  check(hooked, `${name}: the view is running (window.screwkitView)`);
  if (!hooked) {
    check(false, `${name}: errors: ${errors.join(' | ')}`);
    await page.close();
    return;
  }
  const scripts = await page.evaluate(() => Array.from(document.scripts).map((s) => s.getAttribute('src') || 'inline'));
  check(JSON.stringify(scripts) === JSON.stringify(['view-data.js', 'view.js']), `${name}: scripts ${scripts.join(', ')}`);
  const canvas = page.locator('#view3d-canvas');
  await canvas.scrollIntoViewIfNeeded();
  const box = await canvas.boundingBox();
  const info = await page.evaluate(() => ({
    frames: window.screwkitView.frames,
    frame: window.screwkitView.frame(),
    vertices: window.screwkitView.data.vertices,
    bodies: window.screwkitView.data.bodies.map((b) => b.name),
  }));
  check(info.frames > 1, `${name}: ${info.frames} frames, ${info.vertices.length} vertices, ${info.bodies.length} bodies`);
  // A screenshot of the page clipped to the whole pixels inside the canvas (its box may start
  // mid-pixel, and the frame's border is just outside), and the drawn segments shifted to it.
  const clip = {
    x: Math.ceil(box.x), y: Math.ceil(box.y),
    width: Math.floor(box.x + box.width) - Math.ceil(box.x),
    height: Math.floor(box.y + box.height) - Math.ceil(box.y),
  };
  const shot = async () => decodePng(await page.screenshot({ clip }));
  const shifted = (segs) => segs.map((s) => ({
    ...s, x1: s.x1 + box.x - clip.x, x2: s.x2 + box.x - clip.x, y1: s.y1 + box.y - clip.y, y2: s.y2 + box.y - clip.y,
  }));
  const segs0 = await page.evaluate(() => window.screwkitView.segments());
  const png0 = await shot();
  check(png0.width === clip.width && png0.height === clip.height && clip.width > 300, `${name}: screenshot ${png0.width}×${png0.height} px of the canvas`);
  shape(png0, shifted(segs0), `${name} frame ${info.frame + 1}`);

  // The slider, by the keyboard: End goes to the last frame, Home to the first.
  await page.locator('#view3d-slider').focus();
  await page.keyboard.press('End');
  const last = await page.evaluate(() => ({ f: window.screwkitView.frame(), segs: window.screwkitView.segments(), label: window.screwkitView.label() }));
  check(last.f === info.frames - 1, `${name}: End on the slider shows the last frame (${last.f + 1}: ${last.label})`);
  const moved = maxMove(segs0, last.segs);
  check(moved > 10, `${name}: moving the slider moves the drawn bars (up to ${moved.toFixed(1)} px)`);
  const shownLabel = await page.locator('#view3d-label').textContent();
  check(shownLabel === last.label, `${name}: the label says "${shownLabel}"`);
  shape(await shot(), shifted(last.segs), `${name} last frame`);
  await page.keyboard.press('Home');
  check(await page.evaluate(() => window.screwkitView.frame()) === 0, `${name}: Home on the slider shows the first frame`);

  // Play: the frames advance by themselves; Pause stops them.
  await page.click('#view3d-play');
  await page.waitForTimeout(400);
  const playing = await page.evaluate(() => window.screwkitView.frame());
  await page.click('#view3d-play');
  const paused = await page.evaluate(() => window.screwkitView.frame());
  await page.waitForTimeout(250);
  const still = await page.evaluate(() => window.screwkitView.frame());
  check(playing > 0 && paused === still, `${name}: Play advanced to frame ${playing + 1}, Pause held frame ${paused + 1}`);

  // Hover: the middle of the longest drawn bar that no other bar comes near there (the mouse
  // lands on whole pixels: every point within 1.5 px of the middle must pick the same body).
  const aim = await page.evaluate(() => {
    const v = window.screwkitView;
    const segs = v.segments().sort((p, q) => Math.hypot(q.x2 - q.x1, q.y2 - q.y1) - Math.hypot(p.x2 - p.x1, p.y2 - p.y1));
    for (const s of segs) {
      const mx = (s.x1 + s.x2) / 2, my = (s.y1 + s.y2) / 2;
      let same = true;
      for (const dx of [-1.5, 0, 1.5]) {
        for (const dy of [-1.5, 0, 1.5]) {
          const h = v.pick(mx + dx, my + dy);
          same = same && h !== null && h.body === s.body;
        }
      }
      if (same) return { mx, my, body: s.body, point: v.pick(mx, my).point };
    }
    return null;
  });
  check(aim !== null, `${name}: a bar to hover`);
  if (aim) {
    await page.mouse.move(box.x + aim.mx, box.y + aim.my);
    const hoverText = await page.locator('#view3d-hover').textContent();
    const ppm = await page.evaluate(() => window.screwkitView.pixelsPerMetre());
    const said = (hoverText.match(/\(([^()]*)\) m$/) || [null, ''])[1].split(', ').map(Number);
    // The point said is within 2 px of the one aimed at (and its four digits).
    check(hoverText.startsWith(aim.body + ' (bar ') && said.length === 3 &&
      dist(said, aim.point) < 2 / ppm + 1e-4 * Math.max(...aim.point.map(Math.abs)),
      `${name}: hovering the middle of a bar of ${aim.body} says "${hoverText}"`);
  }

  // Orbit (drag) and zoom (wheel) change the drawing; double-click restores it.
  const before = await page.evaluate(() => window.screwkitView.segments());
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 + 30, { steps: 4 });
  await page.mouse.up();
  const orbited = await page.evaluate(() => window.screwkitView.segments());
  check(maxMove(before, orbited) > 5, `${name}: dragging orbits the view`);
  await page.mouse.dblclick(box.x + 5, box.y + 5);
  const restored = await page.evaluate(() => window.screwkitView.segments());
  check(maxMove(before, restored) < 1e-6, `${name}: double-click resets the view`);
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -400);
  const zoomed = bbox(await page.evaluate(() => window.screwkitView.segments()));
  const b0 = bbox(before);
  check(zoomed.x1 - zoomed.x0 > 1.3 * (b0.x1 - b0.x0), `${name}: the wheel zooms in (${(b0.x1 - b0.x0).toFixed(0)} → ${(zoomed.x1 - zoomed.x0).toFixed(0)} px wide)`);
  await page.mouse.dblclick(box.x + 5, box.y + 5);

  // The drawn positions against numbers the view does not produce.
  const frames = await page.evaluate(() => window.screwkitView.data.frames.map((f, i) => ({ values: f.values, p: window.screwkitView.positions(i) })));
  const vi = (id) => info.vertices.findIndex((n) => n.split(', ').includes(id));
  const unit = await page.evaluate(() => window.screwkitView.data.unit);
  if (r.kind === 'four-bar') {
    const a = 0.04, b = 0.12, c = 0.09, d = 0.1, theta = Math.PI / 3;
    const [O2, A, B, O4, P] = ['O2', 'A', 'B', 'O4', 'P'].map(vi);
    check([O2, A, B, O4, P].every((i) => i >= 0), `four-bar: vertices O2, A, B, O4, P among ${info.vertices.join(' | ')}`);
    const rows = csv(path.join(r.dir, 'motion.csv'));
    let worst = 0, worstP = 0, matched = 0;
    for (const f of frames) {
      const q = f.values[0] * Math.PI / 180;
      const want = [a * Math.cos(theta + q), a * Math.sin(theta + q), 0];
      worst = Math.max(worst, dist(f.p[A], want), dist(f.p[O2], [0, 0, 0]), dist(f.p[O4], [d, 0, 0]),
        Math.abs(dist(f.p[A], f.p[B]) - b), Math.abs(dist(f.p[B], f.p[O4]) - c), ...f.p.map((x) => Math.abs(x[2])));
      const row = rows.find((x) => Math.abs(x['q:O2'] - q) < 1e-7);
      if (row) {
        matched += 1;
        worstP = Math.max(worstP, dist(f.p[P], [row['x:P'], row['y:P'], row['z:P']]));
      }
    }
    // Whole multiples of the view's unit: √3/2 of it off a point, twice that off a length.
    check(worst < 1.8 * unit, `four-bar: A on the closed-form crank circle, pivots fixed, |AB| = b, |BO4| = c, z = 0 in all ${frames.length} frames (worst ${worst.toExponential(2)} m, unit ${unit} m)`);
    check(matched === frames.length && worstP < 0.87 * unit + 1e-9, `four-bar: P equals motion.csv in ${matched} frames (worst ${worstP.toExponential(2)} m)`);
    // What is drawn is the closed form projected by the data's camera (screen right and up,
    // orthographic, y down the canvas), computed here: the crank's ends O2 and A on the canvas.
    const cam = await page.evaluate(() => ({
      k: window.screwkitView.pixelsPerMetre(), f: window.screwkitView.frame(),
      w: document.getElementById('view3d-canvas').clientWidth,
      h: document.getElementById('view3d-canvas').clientHeight,
      c: window.screwkitView.data.camera, crank: window.screwkitView.segments().find((x) => x.body === 'crank'),
    }));
    const q = frames[cam.f].values[0] * Math.PI / 180;
    const screen = (p) => {
      const d = [p[0] - cam.c.center[0], p[1] - cam.c.center[1], p[2] - cam.c.center[2]];
      const dot = (u) => d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
      return [cam.w / 2 + cam.k * dot(cam.c.right), cam.h / 2 - cam.k * dot(cam.c.up)];
    };
    const ends = { [O2]: screen([0, 0, 0]), [A]: screen([a * Math.cos(theta + q), a * Math.sin(theta + q), 0]) };
    const off = Math.max(Math.hypot(cam.crank.x1 - ends[cam.crank.a][0], cam.crank.y1 - ends[cam.crank.a][1]),
      Math.hypot(cam.crank.x2 - ends[cam.crank.b][0], cam.crank.y2 - ends[cam.crank.b][1]));
    check(cam.crank && off < 0.05 + 2 * cam.k * unit, `four-bar: the crank is drawn from O2 to the closed-form A projected (${off.toExponential(2)} px off)`);
  } else if (r.kind === 'tsdam') {
    const rows = csv(path.join(r.dir, 'deployment.csv'));
    const nodes = Object.keys(rows[0]).filter((k) => k.startsWith('ring:') && k.endsWith(':x')).map((k) => k.slice(5, -2));
    const idx = nodes.map(vi);
    check(nodes.length >= 17 && idx.every((i) => i >= 0), `tsdam: unit 1's ${nodes.length} nodes are vertices of the view`);
    let worst = 0, matched = 0;
    for (const f of frames) {
      const row = rows.find((x) => Math.abs(x.t - f.values[0]) < 1e-6);
      if (!row) continue;
      matched += 1;
      nodes.forEach((n, k) => {
        worst = Math.max(worst, dist(f.p[idx[k]], [row[`ring:${n}:x`], row[`ring:${n}:y`], row[`ring:${n}:z`]]));
      });
    }
    // The view stores whole multiples of its unit (√3/2 of it at most off in 3D); the CSV
    // prints seven significant digits (≤ 1e-5 m on a ring of 25 m).
    const tol = 0.87 * unit + 1e-5;
    check(matched === frames.length && worst < tol, `tsdam: unit 1's nodes equal deployment.csv (ring frame) in ${matched} of ${frames.length} frames (worst ${worst.toExponential(2)} m, allowed ${tol.toExponential(2)}: the view's unit ${unit} m)`);
    const radius = (f) => Math.max(...f.p.map((x) => Math.hypot(x[0], x[1])));
    const r0 = radius(frames[0]), r1 = radius(frames[frames.length - 1]);
    check(r1 > 1.5 * r0, `tsdam: the ring opens, radius ${r0.toFixed(3)} m stowed → ${r1.toFixed(3)} m deployed`);
  }
  check(errors.length === 0, `${name}: no console or page error${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(outside.length === 0, `${name}: nothing requested outside the report folder${outside.length ? ': ' + outside.join(' ') : ''}`);
  await page.close();
}

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'screwkit-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: executable,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    for (const r of reports) {
      await run(context, r);
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
