// The viewer in a real browser: Debian's chromium, headless, driven by playwright-core. Builds a library with the
// motionwave command, serves it with `motionwave view --port 0`, and checks what issue 11 asks of the page:
// stepping (forward 3, back 1 = +2 exactly), playing 1 s (the frame advances at the take's rate within 20%),
// reversing (the frame decreases), all four bodies drawn (the canvas shows the figure; one screenshot each), the
// staff cursor moving up with time, URL state, the skeleton's credit line, the library browser's search, "find
// moments like this pose" and Laban query (each result clicked: the page jumps to that take or clip and frame),
// the compose panel composing two clip:IDs and playing the result, the page fitting a 1280x800 window, and no
// console errors; a marker take's points (their count, a label on hover, filled and missing samples); then the API's
// errors and path traversal, sent raw. Screenshots go to $MW_SCREENSHOTS.
import http from 'node:http';
import path from 'node:path';

import { check, finish, launch, motionwave, pageSession, shots, sleep, startServer } from './browser_harness.mjs';

const data = process.env.MW_DATA_DIR;

// A GET with the target sent exactly as written (fetch would normalise "..").
function rawGet(port, target) {
  return new Promise((resolve, reject) => {
    const request = http.request({ host: '127.0.0.1', port, path: target, method: 'GET' }, (response) => {
      let body = '';
      response.on('data', (chunk) => { body += chunk; });
      response.on('end', () => resolve({ status: response.statusCode, type: response.headers['content-type'], body }));
    });
    request.on('error', reject);
    request.end();
  });
}

motionwave('init');
motionwave('import', path.join(data, 'bvh/wspr/walk.bvh'), '--dance', 'Walk', '--licence', 'Apache-2.0 (bvh-matlab)',
  '--performer', 'wspr walker', '--rights-holder', 'bvh-matlab authors', '--field', 'collection=Gait studies');
motionwave('edit', 'dance', '1', '--set', 'music_title=Walking tune');
motionwave('verify', 'take', '1');
motionwave('laban', 'generate', 'take', '1', '--save');
motionwave('import', path.join(data, 'bvh/cmu131/131_03.bvh'), '--dance', 'Start, hop, stop');
motionwave('laban', 'generate', 'take', '2', '--save');
motionwave('segment', 'take', '1');
motionwave('segment', 'take', '2');
// Marker takes (issue 25): take 3 with every sample measured, take 4 with gaps filled and some left missing.
motionwave('import', path.join(data, 'c3d/Qualisys.c3d'), '--dance', 'Gait study');
motionwave('import', path.join(data, 'c3d/Vicon.c3d'));
motionwave('index', 'build');
const take = JSON.parse(motionwave('show', 'take', '1', '--json'));
const fps = take.frame_rate ?? take.take?.frame_rate;

const { server, url } = await startServer();
check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url), 'the first line of standard output is the address', url);
const port = Number(new URL(url).port);

const browser = await launch();
const { page, viewport, errors: consoleErrors, state, ready, button } = await pageSession(browser);
const cursorY = () => page.evaluate(() => Number(document.querySelector('[data-role="staff-cursor"]').getAttribute('y1')));
const at = (kind, id, frame) => page.waitForFunction(([k, i, f]) => window.motionwave.ready &&
    window.motionwave.kind === k && window.motionwave.id === i && window.motionwave.frame === f,
    [kind, id, frame], { timeout: 180000 });
// Clicks link `index` of a result list and checks that the page jumps where the link says (its data-kind,
// data-id and data-frame, which the page sets from the API's answer).
async function clickResult(list, what, index = 0) {
  const link = page.locator(list + ' li a').nth(index);
  await link.waitFor({ timeout: 60000 });
  const target = await link.evaluate((a) => ({ kind: a.dataset.kind, id: Number(a.dataset.id), frame: Number(a.dataset.frame) }));
  await link.click();
  const jumped = await at(target.kind, target.id, target.frame).then(() => true, () => false);
  const s = await state();
  check(jumped, what + ': clicking result ' + (index + 1) + ' opens ' + target.kind + ' ' + target.id + ' at frame ' + target.frame,
        'now ' + s.kind + ' ' + s.id + ' frame ' + s.frame);
  return target;
}

try {
  await page.goto(url + '?take=1&body=female&frame=0');
  await ready('female');
  let s = await state();
  check(s.frame === 0 && s.frameCount === 344 && !s.playing, 'opens take 1 at frame 0', JSON.stringify(s));
  check(await page.locator('[data-role="staff-cursor"]').count() === 1, 'the staff has one data-role="staff-cursor"');

  for (let i = 0; i < 3; i++) await button('Step forward').click();
  await button('Step back').click();
  s = await state();
  check(s.frame === 2, 'Step forward x3, Step back x1: frame +2 exactly', 'frame ' + s.frame);
  const yBefore = await cursorY();

  // Loop off while playing, so that a stall of the loaded machine between Play and Pause stops the motion at its
  // end instead of wrapping it round to the start, below where the cursor began (seen under ctest with builds
  // beside it: y 275 -> 275.5).
  await page.getByLabel('Loop').uncheck();
  await button('Play').click();
  const a = await state();
  await sleep(1000);
  const b = await state();
  const rate = ((b.frame - a.frame) * 1000) / (b.now - a.now);
  check(b.playing && Math.abs(rate - fps) <= 0.2 * fps, 'Play: the frame advances at the take\'s rate within 20%',
        rate.toFixed(1) + ' frames/s against ' + fps);
  await button('Pause').click();
  const yAfter = await cursorY();
  check(yAfter < yBefore, 'the staff cursor moves up as time goes on', 'y ' + yBefore + ' -> ' + yAfter);

  // Loop still off while reversing, so that a stall of the loaded machine stops the motion at frame 0 instead of
  // wrapping it round to the end.
  // From the last frame, so that reversing has the whole take to run through however long the clicks take on a
  // loaded machine: a pause that landed past the end had wrapped the playhead to the start (loop on), where
  // reverse has nowhere to go (seen as "0 -> 0" under ctest -j2 with builds beside it).
  await page.locator('#frame-slider').fill(String((await state()).frameCount - 1));
  await button('Reverse').click();
  const r0 = await state();
  await sleep(400);
  const r1 = await state();
  check(r1.direction === -1 && r1.frame < r0.frame, 'Reverse: the frame decreases', r0.frame + ' -> ' + r1.frame);
  await page.getByLabel('Loop').check();

  // The bodies, switched while playing: each drawn (the figure changes the canvas) and screenshotted.
  await button('Play').click();
  for (const body of ['female', 'mascot', 'skeleton', 'stick']) {
    await page.getByLabel('Body', { exact: true }).selectOption(body);
    await ready(body);
    s = await state();
    check(s.playing, 'body ' + body + ': still playing after the switch');
    const coverage = await page.evaluate(() => window.motionwave.figureCoverage());
    check(coverage > 0.002, 'body ' + body + ': the canvas shows the figure', (100 * coverage).toFixed(2) + '% of pixels');
    if (body === 'skeleton') {
      const credit = await page.locator('[data-role="body-credit"]').textContent();
      check(credit.trim().length > 0, 'the skeleton body\'s credit line is shown', credit.trim().slice(0, 60));
      // Beside the body's credit, the motion's: its performer, licence and rights holder (issue 24).
      const motion = (await page.locator('[data-role="motion-credit"]').textContent()).trim();
      check(motion.includes('wspr walker') && motion.includes('Apache-2.0 (bvh-matlab)') &&
              motion.includes('bvh-matlab authors'), 'the motion\'s credit line names performer, licence and rights',
            motion);
      const record = await page.locator('[data-role="record-fields"]');
      await record.locator('summary').click();
      const fields = (await record.locator('dl').innerText()).replace(/\s+/g, ' ');
      check(fields.includes('collection (local) Gait studies') && fields.includes('dance music title Walking tune') &&
              /fixity of walk\.bvh pass, \d{4}-/.test(fields),
            'the catalogue record lists the take\'s and dance\'s fields and the last fixity check', fields.slice(0, 300));
    }
    await button('Pause').click();
    await page.screenshot({ path: path.join(shots, 'body-' + body + '.png') });
    await button('Play').click();
  }
  await button('Pause').click();

  // URL state: the page keeps it current, and opening it gives exactly that state.
  s = await state();
  const search = new URL(page.url()).searchParams;
  check(search.get('take') === '1' && search.get('body') === 'stick' && Number(search.get('frame')) === s.frame,
        'the URL keeps the state', page.url());
  await page.goto(url + '?take=1&body=skeleton&frame=100');
  await ready('skeleton');
  s = await state();
  check(s.frame === 100 && s.body === 'skeleton', '/?take=1&body=skeleton&frame=100 opens exactly there',
        'frame ' + s.frame + ', ' + s.body);

  // Clicking the staff near its top seeks late in the take; the keyboard steps.
  const staffBox = await page.locator('#staff svg').boundingBox();
  await page.locator('#staff svg g.staff').first().scrollIntoViewIfNeeded();
  const topLine = await page.locator('#staff svg g.staff line').first().boundingBox();
  await page.mouse.click(topLine.x + 5, topLine.y + 10);
  s = await state();
  check(s.frame > 250, 'clicking the staff near its top seeks there', 'frame ' + s.frame + ' (svg ' + JSON.stringify(staffBox) + ')');
  const beforeKey = s.frame;
  await page.locator('#view3d').click();
  await page.keyboard.press('ArrowLeft');
  s = await state();
  check(s.frame === beforeKey - 1, 'the left arrow steps back one frame', beforeKey + ' -> ' + s.frame);

  // The library browser, in the page: search (a word of take 2's dance title), then its hit clicked.
  await page.locator('#search').fill('hop');
  await page.locator('#search').press('Enter');
  const searched = await clickResult('#search-results', 'search "hop"');
  check(searched.kind === 'take' && searched.id === 2, 'search "hop" finds take 2 (dance "Start, hop, stop")',
        JSON.stringify(searched));

  // "Find moments like this pose" from take 1's frame 100: the pose itself comes first; a result clicked jumps.
  await page.goto(url + '?take=1&body=stick&frame=100');
  await ready('stick');
  await page.locator('#pose-panel summary').click();
  await page.locator('#find-pose').click();
  await page.locator('#pose-results li a').first().waitFor({ timeout: 60000 });
  const poseResults = await page.locator('#pose-results li a').allTextContents();
  check(poseResults.length > 1 && /^take 1 frame 100 \(distance 0\.000\)/.test(poseResults[0]),
        'the pose query lists moments, the pose itself first', poseResults.slice(0, 3).join(' | '));
  await clickResult('#pose-results', 'find moments like this pose', poseResults.length - 1);

  // The Laban query box: a symbol of take 2's score, as "part:direction"; the first match clicked jumps there.
  const query = await page.evaluate(async () => {
    const score = await (await fetch('/api/takes/2/score.json')).json();
    const symbol = score.symbols.find((x) => x.part && x.direction);
    return symbol.part + ':' + symbol.direction;
  });
  await page.locator('#laban-panel summary').click();
  await page.getByLabel('Query', { exact: true }).fill(query);
  await page.getByRole('button', { name: 'Find', exact: true }).click();
  const labanTarget = await clickResult('#laban-results', 'Laban query "' + query + '"');
  check(['take', 'clip'].includes(labanTarget.kind), 'the Laban query lists takes or clips', labanTarget.kind);

  // Compose two clips (clip:IDs that segment made) in the panel: the result plays, its timeline and staff mark
  // A, the transition and B, the timeline fits the 1280x800 window; Save stores it as a composition, which the
  // URL then names.
  const clips = await page.evaluate(async () => (await (await fetch('/api/clips')).json()).clips);
  const clipA = clips.find((c) => c.take === 1 && c.end_frame - c.begin_frame >= 60);
  const clipB = clips.find((c) => c.take === 2 && c.end_frame - c.begin_frame >= 60) ||
                clips.find((c) => c.take === 1 && c !== clipA && c.end_frame - c.begin_frame >= 60);
  check(clipA && clipB, 'segment made clips to compose', clips.map((c) => c.id + ':' + c.take).join(' '));
  await page.locator('#compose-panel summary').click();
  for (const clip of [clipA, clipB]) {
    await page.getByLabel('Part', { exact: true }).fill('clip:' + clip.id);
    await button('Add part').click();
  }
  await page.getByLabel('Policy of join 1', { exact: true }).selectOption('front');
  await page.getByLabel('Frames of join 1', { exact: true }).fill('20');
  await page.getByLabel('Frames of join 1', { exact: true }).blur();
  await page.getByLabel('Body', { exact: true }).selectOption('female');
  await button('Compose').click();
  await page.waitForFunction(() => window.motionwave.kind === 'result' && window.motionwave.ready, null, { timeout: 300000 });
  s = await state();
  const parts = await page.locator('#timeline .timeline-part').allTextContents();
  check(parts.length === 3 && /^A /.test(parts[0]) && /^(⚠ )?transition/.test(parts[1]) && /^B /.test(parts[2]),
        'the composition\'s timeline marks A, the transition and B', parts.join(' | '));
  check(parts[0] === 'A clip:' + clipA.id && parts[2] === 'B clip:' + clipB.id, 'the timeline names the two clips',
        parts.join(' | '));
  const marks = await page.locator('[data-role="staff-mark"]').count();
  check(marks === 3, 'the composition\'s staff marks A, the transition and B', marks + ' marks');
  const timeline = await page.locator('#timeline').boundingBox();
  check(timeline && timeline.y >= 0 && timeline.x >= 0 && timeline.y + timeline.height <= viewport.height &&
        timeline.x + timeline.width <= viewport.width, 'the timeline is inside the 1280x800 window',
        JSON.stringify(timeline));
  const composedTitle = await page.evaluate(async (id) => (await (await fetch('/api/results/' + id + '/score.json')).json()).title,
                                            s.id);
  check(composedTitle === 'composition: clip:' + clipA.id + ' + clip:' + clipB.id,
        'the composed score is titled as a composition', composedTitle);
  await button('Play').click();
  await sleep(600);
  check((await state()).frame > s.frame, 'the composition plays');
  await button('Pause').click();
  await page.screenshot({ path: path.join(shots, 'composition.png') });
  await page.getByLabel('Name', { exact: true }).fill('walk then hop');
  await button('Save').click();
  await page.waitForFunction(() => window.motionwave.kind === 'composition' && window.motionwave.ready, null, { timeout: 300000 });
  await page.waitForURL(/composition=1/, { timeout: 10000 }).catch(() => {});
  check(new URL(page.url()).searchParams.get('composition') === '1', 'Save stores it as composition 1', page.url());

  // A marker take: its 55 markers drawn as points, no body, and a marker's label under the pointer; then one with
  // gaps: at Vicon's frame 119 Daphnee:LASTC is filled (drawn in the filled colour) and what is still missing is not
  // drawn.
  await page.goto(url + '?take=3&body=stick&frame=0');
  await page.waitForFunction(() => window.motionwave.ready && window.motionwave.kind === 'take' &&
      window.motionwave.id === 3, null, { timeout: 180000 });
  let drawn = await page.evaluate(() => window.motionwave.markerReport());
  check(drawn.take === 3 && drawn.markers === 55 && drawn.measured === 55 && drawn.filled === 0 && drawn.missing === 0,
        'a marker take draws its 55 markers as points at frame 0', JSON.stringify(drawn));
  const spot = await page.evaluate(() => window.motionwave.markerScreenPoint('L_FM1'));
  const box = await page.locator('#view3d').boundingBox();
  check(spot && spot.x > box.x && spot.x < box.x + box.width && spot.y > box.y && spot.y < box.y + box.height,
        'the marker is inside the canvas', JSON.stringify({ spot, box }));
  if (spot) {
    await page.mouse.move(spot.x, spot.y);
    const label = page.locator('[data-role="marker-label"]');
    await label.waitFor({ state: 'visible', timeout: 20000 }).catch(() => {});
    const text = (await label.isVisible()) ? await label.textContent() : '';
    check(/^L_FM1/.test(text), 'hovering a marker shows its label', text);
    await page.screenshot({ path: path.join(shots, 'marker-take.png') });
    await page.mouse.move(box.x + 5, box.y + 5);
    await label.waitFor({ state: 'hidden', timeout: 20000 }).catch(() => {});
    check(!(await label.isVisible()), 'the label goes when the pointer leaves the markers');
  }
  await page.goto(url + '?take=4&body=stick&frame=119');
  await page.waitForFunction(() => window.motionwave.ready && window.motionwave.id === 4, null, { timeout: 180000 });
  drawn = await page.evaluate(() => window.motionwave.markerReport());
  const samples = await page.evaluate(async () => (await (await fetch('/api/takes/4/markers')).json()).samples);
  const row = samples.slice(119 * 51, 120 * 51);
  const count = (c) => row.split('').filter((x) => x === c).length;
  check(drawn.frame === 119 && drawn.measured === count('1') && drawn.filled === count('2') && drawn.filled >= 1 &&
        drawn.missing === count('0'), 'filled samples are drawn apart and missing ones not at all',
        JSON.stringify(drawn) + ' for ' + row);
  check(await page.evaluate(() => window.motionwave.figureCoverage()) === 0, 'a marker take shows no body');

  check(consoleErrors.length === 0, 'no console errors', consoleErrors.join(' | '));

  // A page of another origin (a server of its own on another port) tries to store a composition through the
  // viewer, as a "simple" text/plain POST (no preflight), as JSON, and as a form; and to read the library.
  const evil = http.createServer((request, response) => {
    response.writeHead(200, { 'Content-Type': 'text/html' });
    response.end('<!doctype html><title>evil</title><form id="f" method="POST" enctype="text/plain" action="' + url +
                 'api/compose"><input name=\'{"a":"take:1","b":"take:2","save":"planted-by-form","x":"\' value=\'"}\'></form>');
  });
  await new Promise((resolve) => evil.listen(0, '127.0.0.1', resolve));
  const evilPage = await browser.newPage();
  await evilPage.goto('http://127.0.0.1:' + evil.address().port + '/');
  const attempts = await evilPage.evaluate(async (target) => {
    const out = [];
    for (const [type, save] of [['text/plain', 'planted-by-evil-page'], ['application/json', 'planted-as-json']]) {
      try {
        await fetch(target + 'api/compose', { method: 'POST', mode: 'no-cors', headers: { 'Content-Type': type },
                                              body: JSON.stringify({ a: 'take:1', b: 'take:2', save }) });
        out.push(type + ': sent');
      } catch (error) { out.push(type + ': ' + error.message); }
    }
    try { await (await fetch(target + 'api/library')).json(); out.push('read: allowed'); } catch (error) { out.push('read: refused'); }
    return out;
  }, url);
  await evilPage.evaluate(() => document.getElementById('f').submit()).catch(() => {});
  await sleep(1000);
  await evilPage.close();
  evil.close();
  const stored = JSON.parse(motionwave('list', 'compositions', '--json'));
  const names = (stored.compositions || stored).map((c) => c.name);
  check(!names.some((n) => /planted/.test(n)), 'a page of another origin stores nothing through the viewer',
        names.join(', ') + ' after ' + attempts.join('; '));
  check(attempts.includes('read: refused'), 'a page of another origin cannot read the library', attempts.join('; '));

  // The API's errors and path traversal, as a hostile client would send them.
  for (const [target, status] of [['/api/takes/abc', 400], ['/api/takes/999', 404], ['/api/nothing', 404],
                                  ['/../../etc/passwd', 400], ['/%2e%2e/%2e%2e/etc/passwd', 400],
                                  ['/vendor/%2E%2E/%2E%2E/CMakeLists.txt', 400], ['/etc/passwd', 404]]) {
    const reply = await rawGet(port, target);
    let error = null;
    try { error = JSON.parse(reply.body).error; } catch (e) { /* not JSON */ }
    check(reply.status === status && typeof error === 'string' && !reply.body.includes('root:'),
          'GET ' + target + ' is ' + status + ' with a JSON error', reply.status + ' ' + reply.body.slice(0, 80));
  }
} catch (error) {
  check(false, 'the browser test ran to its end', String(error.stack || error));
} finally {
  await finish(browser, server);
}
