// The stage for a choreographer (issue 28), in Debian's chromium: on takes of the sizes users have (40 s, and one
// hour), the staff keeps the cursor in view at the start, the middle and the end, after a seek, while playing and
// while reversing, and clicking it still seeks; Home and End; the frame readout and the rate as the command prints
// it; the URL current when playback stops; the camera's front, side, top and follow views (front facing the dancer,
// checked against the direction the toes point), in the URL; a 640x400 window where Play, the slider and Body can
// be clicked and the canvas shows, and a 3840x2160 one the page fills; a four-part composition built in the page, its joins' seam reports on the
// timeline, saved and reopened; "find moments like this pose" from a composition; a three-dancer performance in
// sync (the three frames equal at every step), one staff per dancer; and the page's frame rate with one and three
// skinned dancers in SwiftShader at 1280x800, printed. Screenshots go to $MW_SCREENSHOTS.
import fs from 'node:fs';
import path from 'node:path';

import { check, data, finish, launch, motionwave, newPage, pageSession, readyOn, shots, sleep, startServer, stateOf,
         work } from './browser_harness.mjs';

// A BVH of `frames` frames at `frameTime` seconds: the frames of `source` taken every `every`th and repeated.
function repeatedBvh(source, out, frames, { every = 1, frameTime = null } = {}) {
  const text = fs.readFileSync(path.join(data, source), 'utf8');
  const [head, motion] = text.split(/^MOTION\s*$/m);
  const lines = motion.split('\n').map((l) => l.trim()).filter((l) => l.length);
  const time = frameTime || Number(lines[1].split(':')[1]);
  const rows = lines.slice(2).filter((_, k) => k % every === 0);
  const stream = fs.openSync(out, 'w');
  fs.writeSync(stream, head + 'MOTION\nFrames: ' + frames + '\nFrame Time: ' + time + '\n');
  let chunk = [];
  for (let f = 0; f < frames; f++) {
    chunk.push(rows[f % rows.length]);
    if (chunk.length === 4096 || f === frames - 1) {
      fs.writeSync(stream, chunk.join('\n') + '\n');
      chunk = [];
    }
  }
  fs.closeSync(stream);
  return out;
}

// Three 40 s takes of one rig at 60 fps (a trio), and a one-hour take (walk.bvh at 30 fps).
const forty = ['005_02', '005_06', '005_11'].map((name) =>
  repeatedBvh('bvh/cmu05/' + name + '.bvh', path.join(work, name + '_40s.bvh'), 2400));
const hour = repeatedBvh('bvh/wspr/walk.bvh', path.join(work, 'walk_1h.bvh'), 108000, { every: 4, frameTime: 1 / 30 });
motionwave('init');
motionwave('import', forty[0], '--dance', 'Forty seconds');
motionwave('import', forty[1], forty[2]);
motionwave('import', hour, '--dance', 'An hour of walking');
for (const take of ['1', '2', '3', '4']) motionwave('laban', 'generate', 'take', take, '--save');
motionwave('segment', 'take', '1');
motionwave('index', 'build');
motionwave('performance', 'create', 'Trio', 'take:1', 'take:2', 'take:3');

const { server, url } = await startServer();
const browser = await launch();
const { page, viewport, errors: consoleErrors, state, ready, button } = await pageSession(browser);
const inView = () => page.evaluate(() => window.motionwave.staffCursorInView());
const settle = () => sleep(800);  // a smooth scroll's length and more
// The staff panel's size against its content.
const panel = () => page.evaluate(() => {
  const box = document.getElementById('staff-panel');
  return { scrollHeight: box.scrollHeight, clientHeight: box.clientHeight, scrollTop: box.scrollTop };
});

// Samples, while playing, whether the cursor is in view: every quarter second for `ms`.
async function inViewWhilePlaying(ms) {
  const misses = [];
  for (let t = 0; t < ms; t += 250) {
    await sleep(250);
    const s = await state();
    if (!(await inView())) misses.push('frame ' + s.frame);
  }
  return misses;
}

// The staff keeps the cursor in view on take `take` of `frames` frames: opened at frame 0, after a seek to the middle,
// at the end (End) and the start (Home), while playing and while reversing; its staff at least `heights` panel
// heights long.
async function staffFollows(take, frames, what, heights) {
  const third = Math.floor(frames / 3);
  await page.goto(url + '?take=' + take + '&body=stick&frame=' + third);
  await ready('stick');
  const size = await panel();
  check(size.scrollHeight > heights * size.clientHeight, what + ': the staff is longer than ' + heights +
        ' panel heights', size.scrollHeight + ' px against ' + size.clientHeight);
  check(await inView(), what + ': the cursor is in view when the take opens at frame ' + third, JSON.stringify(size));
  await page.locator('#frame-slider').fill(String(Math.floor(frames / 2)));
  await settle();
  check(await inView(), what + ': the cursor is in view after seeking to the middle', JSON.stringify(await panel()));
  await page.locator('#view3d').click();
  await page.keyboard.press('End');
  await settle();
  let s = await state();
  check(s.frame === frames - 1 && await inView(), what + ': End goes to the last frame, the cursor in view',
        'frame ' + s.frame);
  await page.keyboard.press('Home');
  await settle();
  s = await state();
  check(s.frame === 0 && await inView(), what + ': Home goes to frame 0, the cursor in view', 'frame ' + s.frame);
  await page.getByLabel('Loop').uncheck();
  await button('Play').click();
  const playing = await inViewWhilePlaying(4000);
  check(playing.length === 0, what + ': the cursor stays in view while playing 4 s', playing.join(', '));
  await button('Pause').click();
  await page.locator('#frame-slider').fill(String(frames - 1));
  await settle();
  await button('Reverse').click();
  const reverse = await inViewWhilePlaying(4000);
  s = await state();
  check(reverse.length === 0 && s.frame < frames - 1, what + ': the cursor stays in view while reversing 4 s',
        reverse.join(', ') + ' now frame ' + s.frame);
  await button('Pause').click();
  await page.getByLabel('Loop').check();
}

try {
  // The staff follows on a 40 s take, at 1280x800 (two panel heights of staff), and on a one-hour take (below).
  await staffFollows(1, 2400, '40 s take', 2);
  await page.goto(url + '?take=1&body=stick&frame=0');
  await ready('stick');
  let s = await state();
  check(await page.locator('#frame-readout').textContent() === 'frame 0 of 2400', 'the readout says "frame 0 of 2400"',
        await page.locator('#frame-readout').textContent());
  const title = await page.locator('[data-role="title"]').textContent();
  check(/ at 60 fps$/.test(title) && !/\b(\w+) \(\1\)/i.test(title), 'the title prints the rate as the command does',
        title);
  await button('Play').click();
  await sleep(1500);
  await button('Pause').click();
  await sleep(100);
  s = await state();
  check(s.frame > 0 && Number(new URL(page.url()).searchParams.get('frame')) === s.frame,
        'the URL names the frame playback stopped at', page.url() + ' at frame ' + s.frame);
  await page.locator('#frame-slider').fill('1500');
  await settle();
  // Clicking the staff still seeks: at the cursor's own height plus a second (60 px of staff units higher).
  const target = await page.evaluate(() => {
    const cursor = document.querySelector('[data-role="staff-cursor"]').getBoundingClientRect();
    const svg = document.querySelector('#staff svg');
    const scale = svg.getBoundingClientRect().height / parseFloat(svg.getAttribute('height'));
    return { x: cursor.left + cursor.width / 2, y: cursor.top - 60 * scale, frame: window.motionwave.frame };
  });
  await page.mouse.click(target.x, target.y);
  s = await state();
  check(Math.abs(s.frame - (target.frame + 60)) <= 3, 'clicking the staff a second above the cursor seeks a second on',
        target.frame + ' -> ' + s.frame);
  await page.screenshot({ path: path.join(shots, 'stage-staff-40s.png') });

  // The camera: front faces the dancer (the toes point at the camera), side from the dancer's left, top from above,
  // follow; each in the URL, and an address with a view opens in it.
  await page.goto(url + '?take=2&body=female&frame=0');
  await ready('female');
  let camera = await page.evaluate(() => window.motionwave.cameraReport());
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1];
  check(camera.view === 'front' && dot(camera.toCamera, camera.facing) > 0.95 && dot(camera.toes, camera.facing) > 0.5,
        'a take opens facing the dancer\'s front (the camera where the toes point)', JSON.stringify(camera));
  await page.screenshot({ path: path.join(shots, 'stage-front.png') });
  for (const [key, view] of [['2', 'side'], ['3', 'top'], ['4', 'follow'], ['1', 'front']]) {
    await page.locator('#view3d').click();
    await page.keyboard.press(key);
    camera = await page.evaluate(() => window.motionwave.cameraReport());
    const ok = view === 'side' ? Math.abs(dot(camera.toCamera, camera.facing)) < 0.1
      : view === 'top' ? camera.height > 3 : dot(camera.toCamera, camera.facing) > 0.95;
    check(camera.view === view && ok && new URL(page.url()).searchParams.get('view') === view,
          'key ' + key + ' sets the ' + view + ' view, in the URL', JSON.stringify(camera) + ' ' + page.url());
  }
  await button('Side').click();
  check((await page.evaluate(() => window.motionwave.view)) === 'side', 'the Side button sets the side view');
  await page.goto(url + '?take=2&body=female&frame=0&view=top');
  await ready('female');
  camera = await page.evaluate(() => window.motionwave.cameraReport());
  check(camera.view === 'top' && camera.height > 3, '?view=top opens from above', JSON.stringify(camera));

  // A four-part composition built in the page: four parts added, the second join set to front, composed (the
  // timeline shows four parts and three joins, each join's seam report on it), saved and reopened.
  await page.goto(url + '?take=1&body=stick&frame=0');
  await ready('stick');
  const clips = await page.evaluate(async () => (await (await fetch('/api/clips?take=1')).json()).clips);
  const long = clips.filter((c) => c.end_frame - c.begin_frame >= 90);
  check(long.length >= 2, 'segmenting the 40 s take made clips to compose', clips.length + ' clips');
  await page.locator('#compose-panel summary').click();
  for (const ref of ['clip:' + long[0].id, 'take:2:0-400', 'clip:' + long[1].id, 'take:3:100-500']) {
    await page.getByLabel('Part', { exact: true }).fill(ref);
    await button('Add part').click();
  }
  await page.waitForFunction(() => document.querySelectorAll('[data-role="compose-part"]').length === 4);
  // The last two swapped and back (reorder), and one part removed and added again from the library's "+".
  await page.getByLabel('Move part 4 up', { exact: true }).click();
  await page.getByLabel('Move part 3 down', { exact: true }).click();
  let partRefs = await page.locator('.compose-part-ref').allTextContents();
  check(partRefs.join('|') === ['A clip:' + long[0].id, 'B take:2:0-400', 'C clip:' + long[1].id, 'D take:3:100-500'].join('|'),
        'moving a part up and back down keeps the order', partRefs.join(' | '));
  // Part 4 removed, and take 3 added again from the Takes list's "+", trimmed to frames 100-500 in the panel.
  await page.getByLabel('Remove part 4', { exact: true }).click();
  await page.locator('#library-panel summary', { hasText: 'Takes' }).first().scrollIntoViewIfNeeded();
  await page.getByLabel('Add take:3 to the composition', { exact: true }).first().click();
  await page.waitForFunction(() => document.querySelectorAll('[data-role="compose-part"]').length === 4);
  await page.getByLabel('First frame of part 4', { exact: true }).fill('100');
  await page.getByLabel('End frame of part 4', { exact: true }).fill('500');
  await page.getByLabel('End frame of part 4', { exact: true }).blur();
  partRefs = await page.locator('.compose-part-ref').allTextContents();
  check(partRefs[3] === 'D take:3', 'the "+" of a library take adds it as a part', partRefs.join(' | '));
  await page.getByLabel('Policy of join 2', { exact: true }).selectOption('front');
  await button('Compose').click();
  await page.waitForFunction(() => window.motionwave.kind === 'result' && window.motionwave.ready, null, { timeout: 300000 });
  const parts = await page.locator('[data-role="timeline-part"]').allTextContents();
  const joins = await page.locator('[data-role="timeline-join"]').count();
  check(parts.length === 4 && joins === 3 && /^A clip:/.test(parts[0]) && /^D take:3:100-500/.test(parts[3]),
        'the timeline shows the four parts and three joins', parts.join(' | '));
  const result = await state();
  const info = await page.evaluate(async (id) => (await (await fetch('/api/results/' + id)).json()), result.id);
  check(info.joins.length === 3 && info.joins[1].policy === 'front' && info.joins[0].policy === 'add',
        'each join composes with its own policy', info.joins.map((j) => j.policy).join(', '));
  const flagged = info.joins.filter((j) => j.seam.over_targets.length).length;
  check(await page.locator('[data-role="timeline-join"][data-over="true"]').count() === flagged,
        'the timeline flags the joins over the seam targets', flagged + ' of 3 over');
  const seamTitle = await page.locator('[data-role="timeline-join"]').first().getAttribute('title');
  check(/velocity jump .*x the sources' p95/.test(seamTitle), 'a join on the timeline carries its seam report', seamTitle);
  check(await page.locator('[data-role="compose-seam"]').count() === 3 &&
        /seam targets/.test(await page.locator('[data-role="compose-seam"]').first().textContent()),
        'the panel shows each join\'s seam report under its settings');
  const status = await page.locator('#compose-status').boundingBox();
  const composeButton = await button('Compose').boundingBox();
  check(status && composeButton && Math.abs(status.y - composeButton.y) < 80,
        'the compose status sits next to the Compose button', JSON.stringify([status, composeButton]));
  await page.getByLabel('Name', { exact: true }).fill('four parts');
  await button('Save').click();
  await page.waitForFunction(() => window.motionwave.kind === 'composition' && window.motionwave.ready, null, { timeout: 300000 });
  const saved = (await state()).id;
  await page.goto(url + '?composition=' + saved + '&body=stick&frame=0');
  await ready('stick');
  const reopened = await page.locator('[data-role="timeline-part"]').allTextContents();
  check(reopened.join('|') === parts.join('|'), 'the saved composition reopens with its four parts', reopened.join(' | '));
  const composedTitle = await page.locator('[data-role="title"]').textContent();
  check(composedTitle.split('composition ' + saved).length === 2, 'the composition\'s title names it once', composedTitle);
  await page.screenshot({ path: path.join(shots, 'stage-four-parts.png') });
  // "Find moments like this pose" from the composition.
  await page.locator('#pose-panel summary').click();
  await page.locator('#find-pose').click();
  await page.locator('#pose-results li a').first().waitFor({ timeout: 60000 });
  check(await page.locator('#pose-results li a').count() > 0, 'find moments like this pose works from a composition');

  // The trio in sync, opened from one of its takes: three figures, the three frames equal at every step, one staff
  // per dancer.
  await page.goto(url + '?take=2&body=female&frame=0');
  await ready('female');
  await page.locator('[data-role="performance-link"]').click();
  await page.waitForFunction(() => window.motionwave.kind === 'performance' && window.motionwave.ready);
  check(new URL(page.url()).searchParams.get('performance') === '1', 'take 2 opens its performance, the trio',
        page.url());
  const frames = () => page.evaluate(() => window.motionwave.figureFrames());
  const steps = [];
  for (let i = 0; i < 5; i++) {
    await button('Step forward').click();
    steps.push(await frames());
  }
  await page.locator('#frame-slider').fill('1234');
  steps.push(await frames());
  await button('Play').click();
  for (let i = 0; i < 6; i++) {
    await sleep(200);
    steps.push(await frames());
  }
  await button('Pause').click();
  steps.push(await frames());
  s = await state();
  check(steps.every((f) => f.length === 3 && f[0] === f[1] && f[1] === f[2]) && steps[4][0] === 5 && steps[5][0] === 1234,
        'the three dancers show the same frame at every step', steps.map((f) => f.join('/')).join(' '));
  check(steps[steps.length - 1][0] === s.frame, 'the dancers are at the page\'s frame', s.frame + '');
  check(await page.locator('[data-role="staff-column"]').count() === 3, 'one staff per dancer');
  check((await page.evaluate(() => window.motionwave.figureCoverage())) > 0.002, 'the trio is drawn');
  // Each dancer on a body of its own, kept in the URL.
  await page.getByLabel('Body of dancer 2', { exact: true }).selectOption('stick');
  await page.waitForFunction(() => window.motionwave.ready && window.motionwave.figureBodies()[1] === 'stick');
  const chosen = await page.evaluate(() => window.motionwave.figureBodies());
  check(chosen.join(',') === 'female,stick,female' && new URL(page.url()).searchParams.get('bodies') === chosen.join(','),
        'each dancer on its chosen body, in the URL', chosen.join(',') + ' ' + page.url());
  const synced = await frames();
  check(synced[0] === synced[1] && synced[1] === synced[2], 'still in sync after a body changed', synced.join('/'));
  await page.screenshot({ path: path.join(shots, 'stage-trio.png') });

  // The page's frame rate, one dancer and three, on the skinned female body, 1280x800, SwiftShader.
  const rate = async (address) => {
    await page.goto(url + address);
    await ready('female');
    await button('Play').click();
    await sleep(4000);
    const drawn = (await state()).drawnFps;
    await button('Pause').click();
    return drawn;
  };
  const one = await rate('?take=1&body=female&frame=0');
  const three = await rate('?performance=1&body=female&frame=0');
  console.log('figure: frames drawn per second at 1280x800 in SwiftShader: one skinned dancer ' + one.toFixed(1) +
              ', three ' + three.toFixed(1) + ' (' + (three / one).toFixed(2) + 'x)');
  check(one > 0 && three > 0, 'the page draws with one and with three dancers');

  // The one-hour take: the staff follows to its end.
  const started = Date.now();
  await staffFollows(4, 108000, 'one-hour take', 3);
  console.log('figure: the one-hour take opened, seeked and stepped in ' + ((Date.now() - started) / 1000).toFixed(1) + ' s');

  // A 640x400 window: Play, the slider and Body are reachable and the canvas shows.
  const small = await newPage(browser, { width: 640, height: 400 }, consoleErrors);
  await small.goto(url + '?take=2&body=stick&frame=0');
  await readyOn(small, 'stick');
  for (const [what, locator] of [['Play', small.getByRole('button', { name: 'Play', exact: true })],
                                 ['the slider', small.locator('#frame-slider')],
                                 ['Body', small.getByLabel('Body', { exact: true })]]) {
    const box = await locator.boundingBox();
    const onTop = box && await small.evaluate(([x, y, id]) => {
      const element = document.elementFromPoint(x, y);
      return element && (element.id === id || element.closest('#' + id) !== null);
    }, [box.x + box.width / 2, box.y + box.height / 2, await locator.evaluate((e) => e.id)]);
    check(box && box.y >= 0 && box.y + box.height <= 400 && box.x + box.width <= 640 && onTop,
          '640x400: ' + what + ' is inside the window and clickable', JSON.stringify(box));
  }
  const canvas = await small.locator('#view3d').boundingBox();
  check(canvas && canvas.height >= 100 && canvas.y + 100 <= 400, '640x400: the canvas shows', JSON.stringify(canvas));
  await small.getByRole('button', { name: 'Play', exact: true }).click();
  await sleep(500);
  check((await stateOf(small)).frame > 0, '640x400: Play plays');
  await small.screenshot({ path: path.join(shots, 'stage-640x400.png') });
  await small.close();

  // A 4K window: the page fits it (nothing scrolls but the panels), the canvas takes most of the width and the
  // staff column grows within its limit.
  const large = await newPage(browser, { width: 3840, height: 2160 }, consoleErrors);
  await large.goto(url + '?take=2&body=stick&frame=0');
  await readyOn(large, 'stick');
  const layout = await large.evaluate(() => ({
    page: [document.documentElement.scrollWidth, document.documentElement.scrollHeight],
    canvas: document.getElementById('view3d').getBoundingClientRect().toJSON(),
    staff: document.getElementById('staff-panel').getBoundingClientRect().width,
  }));
  check(layout.page[0] <= 3840 && layout.page[1] <= 2160 && layout.canvas.width > 2400 && layout.canvas.height > 1600 &&
        layout.staff > 600 && layout.staff <= 720, '3840x2160: the page fits, the canvas and the staff fill it',
        JSON.stringify(layout));
  await large.close();

  check(consoleErrors.length === 0, 'no console errors', consoleErrors.join(' | '));
} catch (error) {
  check(false, 'the stage test ran to its end', String(error.stack || error));
} finally {
  await finish(browser, server);
}
