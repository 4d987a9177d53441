// Pictures of one crane frame, four ways, rendered by the web player with one camera, one light rig,
// one material and one viewport: the original, LTMC at its defaults, Draco coding every frame on
// its own at the fewest bits of the benchmark sweep (qp 6, -cl 7), and LTMC at Draco's size. Also
// writes compare.md: the whole sequence's bpvf, KG error and normal error for each, and the exact
// commands. Usage (run from anywhere; node_modules come from apps/web):
//   node apps/web/compare/compare_pictures.mjs WEB_DIR NATIVE_BUILD_DIR OUT_DIR [--frame N]
// WEB_DIR is what apps/web/build.sh built; NATIVE_BUILD_DIR holds apps/ltmc-{enc,dec,eval,bench};
// OUT_DIR receives compare-*.png and compare.md (docs/web in the repository). draco_encoder and
// draco_decoder must be on PATH. Crane comes from ../shared/data/unpack (or $LTMC_DATA).

import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../test/browser.mjs';
import { startServer } from '../test/static_server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const positional = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
if (positional.length !== 3) {
  console.error('usage: compare_pictures.mjs WEB_DIR NATIVE_BUILD_DIR OUT_DIR [--frame N]');
  process.exit(2);
}
const [webDir, nativeDir, outDir] = positional.map((p) => path.resolve(p));
const FRAME = Number(option('--frame', '100'));

// ---- the settings compared ----
const DRACO_QP = 6;              // the fewest bits of the benchmark sweep (docs: NOTES section 4)
const DRACO_SWEEP = [5, 6, 7];   // measured in the same run: 5 to show what one bit fewer does, 7 one more
// LTMC at Draco's size: found by hand on crane (see compare.md); the script checks that the file
// lands within 5 % of Draco qp 6's bytes and not above them.
const DRACO_SIZE_SETTINGS = ['--gop', '60', '--clusters', '384', '--modes', '64', '--mode-bits', '13',
                             '--matrix-bits', '8', '--key-qp', '16'];
// The camera: a three-quarter view of the torso from the figure's right front, computed from the
// original frame (see torsoView).
const VIEW = { azimuthDeg: -35, elevationDeg: 10, distance: 1.4 };
const WIDTH = 480, HEIGHT = 640;
// compare-detail.png: the same crop of the four pictures (folds below the chest and at the side),
// enlarged SCALE times without smoothing, side by side.
const DETAIL = { x: 100, y: 230, w: 150, h: 220, scale: 2, gap: 6 };

const tool = (name) => path.join(nativeDir, 'apps', name);
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-compare-'));
const commands = [];  // what was run, for compare.md, with the machine's paths shortened
let crane = null;
const shorten = (s) => s.split(crane ?? '\0').join('crane').split(`${nativeDir}/apps/`).join('')
  .split(`${work}/`).join('');
function run(file, argv, { record = true, ...options } = {}) {
  if (record) commands.push([path.basename(file), ...argv].map((a) => shorten(String(a))).join(' '));
  return execFileSync(file, argv, { encoding: 'utf8', maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'pipe'], ...options });
}

// OBJ: v lines and f lines (polygons as fans; v/vt/vn indices take the first).
function readObj(file) {
  const positions = [], faces = [];
  for (const line of fs.readFileSync(file, 'utf8').split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') positions.push(+t[1], +t[2], +t[3]);
    else if (t[0] === 'f') {
      const i = t.slice(1).map((s) => parseInt(s, 10)).map((k) => (k < 0 ? positions.length / 3 + k : k - 1));
      for (let k = 1; k + 1 < i.length; ++k) faces.push(i[0], i[k], i[k + 1]);
    }
  }
  return { positions: new Float32Array(positions), faces: new Uint32Array(faces) };
}

// The torso: the vertices between 58 % and 78 % of the figure's height (y is up); the target is
// the middle of that band at the median x and z (medians, so that arms in the band do not pull it).
function torsoView(positions) {
  const n = positions.length / 3;
  let low = Infinity, high = -Infinity;
  for (let i = 0; i < n; ++i) low = Math.min(low, positions[3 * i + 1]), high = Math.max(high, positions[3 * i + 1]);
  const h = high - low, xs = [], zs = [];
  for (let i = 0; i < n; ++i) {
    const y = positions[3 * i + 1];
    if (y > low + 0.58 * h && y < low + 0.78 * h) xs.push(positions[3 * i]), zs.push(positions[3 * i + 2]);
  }
  const median = (a) => a.sort((p, q) => p - q)[a.length >> 1];
  const target = [median(xs), low + 0.68 * h, median(zs)];
  const a = VIEW.azimuthDeg * Math.PI / 180, e = VIEW.elevationDeg * Math.PI / 180, d = VIEW.distance;
  const position = [target[0] + d * Math.cos(e) * Math.sin(a), target[1] + d * Math.sin(e),
                    target[2] + d * Math.cos(e) * Math.cos(a)];
  return { position, target };
}

const bpvf = (bytes, vertices, frames) => 8 * bytes / (vertices * frames);
const fixed = (x, digits) => Number(x).toFixed(digits);

try {
  crane = path.join(run(path.join(repo, '../shared/data/unpack'), ['crane'], { record: false }).trim(), 'crane');
  const frameName = `mesh_${String(FRAME).padStart(4, '0')}.obj`;
  const original = readObj(path.join(crane, frameName));
  const vertices = original.positions.length / 3;
  const frames = fs.readdirSync(crane).filter((f) => f.endsWith('.obj')).length;
  console.log(`crane: ${frames} frames, ${vertices} vertices; picture of frame ${FRAME}`);

  // ---- Draco, every frame on its own: ltmc-bench's figures for the whole sequence ----
  console.log('ltmc-bench (Draco per frame, and LTMC K=32 for reference) ...');
  const benchJson = path.join(work, 'bench.json');
  run(tool('ltmc-bench'), [crane, '--draco-qp', DRACO_SWEEP.join(','), '--clusters', '32', '--labels', 'gop',
                           '--runs', '1', '--json', benchJson]);
  const bench = JSON.parse(fs.readFileSync(benchJson, 'utf8')).methods;
  const draco = Object.fromEntries(DRACO_SWEEP.map((q) => [q, bench[`draco-qp${q}`]]));
  const dracoBytes = draco[DRACO_QP].bytes;

  // ---- LTMC: encode, decode to OBJ, measure the decoded folder against the original ----
  function ltmc(name, settings) {
    const file = path.join(work, `${name}.ltmc`), dir = path.join(work, name);
    run(tool('ltmc-enc'), [crane, '-o', file, '-y', ...settings]);
    run(tool('ltmc-dec'), [file, '-o', dir, '-y']);
    const errors = JSON.parse(run(tool('ltmc-eval'), [crane, dir, '--json']));
    const decoded = fs.readdirSync(dir).filter((f) => f.endsWith('.obj')).sort();
    if (decoded.length !== frames) throw new Error(`${name}: ${decoded.length} decoded frames, ${frames} expected`);
    const bytes = fs.statSync(file).size;
    return { bytes, bpvf: bpvf(bytes, vertices, frames), kg: errors.kg_percent, normal: errors.normal_error_deg,
             mesh: readObj(path.join(dir, decoded[FRAME])) };
  }
  const gopOf = (settings) => Number(settings.includes('--gop') ? settings[settings.indexOf('--gop') + 1] : 150);
  for (const settings of [[], DRACO_SIZE_SETTINGS])
    if (FRAME % gopOf(settings) === 0) throw new Error(`frame ${FRAME} is a key frame at --gop ${gopOf(settings)}`);
  console.log('LTMC at the defaults ...');
  const ltmcDefault = ltmc('crane-default', []);
  console.log('LTMC at Draco qp 6\'s size ...');
  const ltmcDracoSize = ltmc('crane-draco-size', DRACO_SIZE_SETTINGS);
  const ratio = ltmcDracoSize.bytes / dracoBytes;
  console.log(`  ${ltmcDracoSize.bytes} bytes against Draco qp ${DRACO_QP}'s ${dracoBytes} (${fixed(100 * ratio, 2)} %)`);
  if (ratio > 1 || ratio < 0.95)
    throw new Error(`LTMC at Draco's size is ${fixed(100 * ratio, 2)} % of Draco qp ${DRACO_QP}'s bytes, not 95–100 %`);

  // ---- Draco's own decoded mesh of the frame (its faces, its vertex order) ----
  const dracoMesh = {};
  for (const q of DRACO_SWEEP.filter((q) => q <= DRACO_QP)) {
    const drc = path.join(work, `frame-qp${q}.drc`), obj = path.join(work, `frame-qp${q}.obj`);
    run('draco_encoder', ['-i', path.join(crane, frameName), '-o', drc, '-qp', String(q), '-cl', '7']);
    run('draco_decoder', ['-i', drc, '-o', obj]);
    dracoMesh[q] = readObj(obj);
  }

  // ---- the pictures ----
  const view = torsoView(original.positions);
  const pictures = [
    { file: 'compare-original.png', mesh: original },
    { file: 'compare-ltmc-default.png', mesh: ltmcDefault.mesh },
    { file: `compare-draco-qp${DRACO_QP}.png`, mesh: dracoMesh[DRACO_QP] },
    { file: 'compare-ltmc-draco-size.png', mesh: ltmcDracoSize.mesh },
    ...DRACO_SWEEP.filter((q) => q < DRACO_QP).map((q) => ({ file: `compare-draco-qp${q}.png`, mesh: dracoMesh[q] })),
  ];
  const served = {};
  pictures.forEach((p, i) => {
    served[`/p${i}.bin`] = path.join(work, `p${i}.bin`), served[`/f${i}.bin`] = path.join(work, `f${i}.bin`);
    fs.writeFileSync(served[`/p${i}.bin`], p.mesh.positions);
    fs.writeFileSync(served[`/f${i}.bin`], p.mesh.faces);
  });
  fs.mkdirSync(outDir, { recursive: true });
  const server = await startServer(webDir, served);
  const { browser, close } = await launchBrowser();
  try {
    const page = await browser.newPage();
    const pageErrors = [];
    page.on('pageerror', (error) => pageErrors.push(error.message));
    await page.setViewport({ width: WIDTH, height: HEIGHT, deviceScaleFactor: 1 });
    await page.goto(`${server.url}/index.html`);
    await page.waitForFunction(() => window.ltmcPlayer !== undefined);
    await page.evaluate(() => window.ltmcPlayer.hideControls());
    for (const [i, picture] of pictures.entries()) {
      const measured = await page.evaluate(async (i, position, target, crop) => {
        const get = async (url) => (await fetch(url)).arrayBuffer();
        window.ltmcPlayer.showFrame(await get(`/p${i}.bin`), await get(`/f${i}.bin`));
        window.ltmcPlayer.setView(position, target);
        await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
        const copy = window.ltmcPlayer.snapshot();
        const pixels = copy.getContext('2d').getImageData(0, 0, copy.width, copy.height).data;
        // The share of pixels that are not the background (#1d1f24): the mesh is in the picture.
        // Luminance against the first picture's (the original): mean |ΔL|, and the share of pixels
        // that differ by more than 10 of 255.
        const luminance = new Float32Array(pixels.length / 4);
        let mesh = 0;
        for (let k = 0; k < pixels.length; k += 4) {
          if (Math.abs(pixels[k] - 0x1d) + Math.abs(pixels[k + 1] - 0x1f) + Math.abs(pixels[k + 2] - 0x24) > 40) mesh++;
          luminance[k / 4] = 0.299 * pixels[k] + 0.587 * pixels[k + 1] + 0.114 * pixels[k + 2];
        }
        window.compareReference ??= luminance;
        let sum = 0, large = 0;
        for (let k = 0; k < luminance.length; ++k) {
          const d = Math.abs(luminance[k] - window.compareReference[k]);
          sum += d, (large += d > 10);
        }
        // The detail strip: this picture's crop, enlarged, beside the ones before it.
        if (crop) {
          const strip = (window.compareStrip ??= document.createElement('canvas'));
          if (i === 0) (strip.width = crop.count * (crop.scale * crop.w + crop.gap) - crop.gap), (strip.height = crop.scale * crop.h);
          const s = strip.getContext('2d');
          s.imageSmoothingEnabled = false;
          if (i === 0) (s.fillStyle = '#1d1f24'), s.fillRect(0, 0, strip.width, strip.height);
          s.drawImage(copy, crop.x, crop.y, crop.w, crop.h, i * (crop.scale * crop.w + crop.gap), 0,
                      crop.scale * crop.w, crop.scale * crop.h);
        }
        return { coverage: mesh / luminance.length, meanDelta: sum / luminance.length, changed: large / luminance.length };
      }, i, view.position, view.target, i < 4 ? { ...DETAIL, count: 4 } : null);
      const { coverage } = measured;
      Object.assign(picture, measured);
      if (coverage < 0.2) throw new Error(`${picture.file}: the mesh covers only ${fixed(100 * coverage, 1)} % of the picture`);
      await page.screenshot({ path: path.join(outDir, picture.file), clip: { x: 0, y: 0, width: WIDTH, height: HEIGHT } });
      console.log(`${picture.file}: mesh on ${fixed(100 * coverage, 1)} % of the pixels, ` +
                  `${fs.statSync(path.join(outDir, picture.file)).size} bytes`);
    }
    const strip = await page.evaluate(() => window.compareStrip.toDataURL('image/png'));
    fs.writeFileSync(path.join(outDir, 'compare-detail.png'), Buffer.from(strip.split(',')[1], 'base64'));
    console.log(`compare-detail.png: ${fs.statSync(path.join(outDir, 'compare-detail.png')).size} bytes`);
    if (pageErrors.length) throw new Error(`errors in the page: ${pageErrors.join('; ')}`);
  } finally {
    await close();
    await server.close();
  }

  // ---- compare.md ----
  let revision = 'unknown';
  try { revision = run('git', ['-C', repo, 'describe', '--always', '--dirty'], { record: false }).trim(); } catch {}
  let webBuild = 'unknown';
  try { webBuild = fs.readFileSync(path.join(webDir, 'BUILD-INFO.txt'), 'utf8').split('\n')[0].trim(); } catch {}
  const [pOriginal, pDefault, pDraco, pSize] = pictures;
  const dracoFigures = (q) => ({ bpvf: draco[q].bpvf, kg: draco[q].kg_percent, normal: draco[q].normal_error_deg });
  const pictureCells = (p) => `${fixed(p.meanDelta, 2)} / ${fixed(100 * p.changed, 1)} %`;
  const row = (p, setting, r) =>
    `| [${p.file}](${p.file}) | ${setting} | ${fixed(r.bpvf, 3)} | ${fixed(r.kg, 3)} | ${fixed(r.normal, 2)} | ${pictureCells(p)} |`;
  const ltmcBench = bench['ltmc-k32-gop'];
  const md = `# The same crane frame, four ways

Frame ${FRAME} of crane (${frames} frames, ${vertices} vertices), an intermediate frame (not a key frame) of
both LTMC settings below, drawn by the web player (\`index.html\`: three.js, its fixed hemisphere and
key lights, its material) in headless Chromium (SwiftShader) at ${WIDTH}×${HEIGHT}, through
\`ltmcPlayer.showFrame\`, one fixed \`setView\` computed from the original frame, and \`hideControls\`.
The player recomputes vertex normals from each mesh as given, so what differs between the pictures is
only the decoded positions (and, for Draco, its own faces and vertex order).

| original | LTMC, defaults | Draco qp ${DRACO_QP}, every frame on its own | LTMC at Draco qp ${DRACO_QP}'s size |
|---|---|---|---|
| ![original](${pOriginal.file}) | ![LTMC defaults](${pDefault.file}) | ![Draco qp ${DRACO_QP}](${pDraco.file}) | ![LTMC at Draco's size](${pSize.file}) |

The same four, a crop (folds below the chest and at the side) enlarged ${DETAIL.scale}× without smoothing, in the
same order ([compare-detail.png](compare-detail.png)):

![detail](compare-detail.png)

The figures are for the **whole sequence** (NOTES section 2): bpvf = 8 · bytes / (vertices · frames);
KG % (Karni & Gotsman); normal error = the area-weighted mean angle between original and decoded face
normals, in degrees. LTMC: \`ltmc-eval\` of the decoded folder against the original. Draco:
\`ltmc-bench\`'s figures for every frame coded on its own (\`-cl 7\`, its vertex order undone), all from
one run (the commands below). The last column is about the picture only: the mean absolute luminance
difference from the original's picture (0–255), and the share of pixels that differ by more than 10.

| picture | setting | bpvf | KG % | normal ° | picture vs original: mean \\|ΔL\\| / pixels > 10 |
|---|---|---|---|---|---|
| [${pOriginal.file}](${pOriginal.file}) | the input OBJ (\`mesh_${String(FRAME).padStart(4, '0')}.obj\`) | – | 0 | 0 | 0 / 0 % |
${row(pDefault, 'LTMC, defaults (`ltmc-enc crane -o crane.ltmc -y`)', ltmcDefault)}
${row(pDraco, `Draco, every frame on its own, \`-qp ${DRACO_QP} -cl 7\``, dracoFigures(DRACO_QP))}
${row(pSize, `LTMC at Draco qp ${DRACO_QP}'s size: \`${DRACO_SIZE_SETTINGS.join(' ')}\``, ltmcDracoSize)}

Sizes: LTMC at the defaults ${ltmcDefault.bytes} bytes; Draco qp ${DRACO_QP} ${dracoBytes} bytes (the sum of its
${frames} frames); LTMC at Draco's size ${ltmcDracoSize.bytes} bytes, ${fixed(100 * ratio, 2)} % of Draco's.

Why qp ${DRACO_QP}: it is the lowest setting of the benchmark sweep (NOTES section 4), and one bit fewer
falls apart. The rest of the same ltmc-bench run:

| setting | bpvf | KG % | normal ° |
|---|---|---|---|
${DRACO_SWEEP.map((q) => `| Draco \`-qp ${q} -cl 7\`${q < DRACO_QP ? ` (picture: [compare-draco-qp${q}.png](compare-draco-qp${q}.png), a pile of cubes)` : ''} | ${fixed(draco[q].bpvf, 3)} | ${fixed(draco[q].kg_percent, 3)} | ${fixed(draco[q].normal_error_deg, 2)} |`).join('\n')}
| LTMC K=32, labels per GOP (ltmc-bench's own LTMC entry: the encoder's defaults) | ${fixed(ltmcBench.bpvf, 3)} | ${fixed(ltmcBench.kg_percent, 3)} | ${fixed(ltmcBench.normal_error_deg, 2)} |

## Commands

Everything here (the pictures and this file) is regenerated by

    node apps/web/compare/compare_pictures.mjs WEB_DIR NATIVE_BUILD_DIR docs/web

where WEB_DIR is what \`apps/web/build.sh\` built (here: ${webBuild}) and NATIVE_BUILD_DIR the native
build (the tree at ${revision}). It ran these commands (\`crane\` is the folder that \`../shared/data/unpack crane\` prints):

${commands.map((c) => `    ${c}`).join('\n')}

The LTMC settings at Draco's size were found by hand: the encoder's largest \`--modes\`, finer mode
coefficients (\`--mode-bits 13\`), more clusters and finer matrices, finer key frames (\`--key-qp 16\`)
and a key frame every 60 frames, raised until the file reached Draco qp ${DRACO_QP}'s size. The script
fails if the file is not within 95–100 % of Draco's bytes, or if frame ${FRAME} is a key frame.

The camera: the target is the middle of the band of vertices between 58 % and 78 % of the figure's
height (the torso), at the band's median x and z; the camera is ${VIEW.distance} units away,
${-VIEW.azimuthDeg}° from +z towards −x and ${VIEW.elevationDeg}° up: position
[${view.position.map((x) => fixed(x, 4)).join(', ')}], looking at [${view.target.map((x) => fixed(x, 4)).join(', ')}].
`;
  fs.writeFileSync(path.join(outDir, 'compare.md'), md);
  console.log(`wrote ${path.join(outDir, 'compare.md')}`);
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
