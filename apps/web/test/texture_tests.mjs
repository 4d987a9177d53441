// Texture coordinates in the player (issue 25): the bundled sample made textured by
// tests/uv/make_textured.py (a planar projection with a seam cut into it), encoded by ltmc-enc, and
// played by the player page with ?texture=checker. Checked: the geometry's uv attribute gives each
// corner the texture coordinates that ltmc-dec writes into its OBJ (vt, f v/vt), exactly, and each
// vertex (a seam's copies too) the position of its file vertex; the seam's copies are there; and
// the picture shows the checker's blue squares, which the untextured material has none of.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

// Per-corner texture coordinates and per-corner positions of an OBJ that ltmc-dec wrote.
function readObj(file) {
  const v = [], vt = [], cornerUv = [], cornerPosition = [];
  for (const line of fs.readFileSync(file, 'utf8').split('\n')) {
    const w = line.trim().split(/\s+/);
    if (w[0] === 'v') v.push(w.slice(1, 4).map(Number));
    else if (w[0] === 'vt') vt.push(w.slice(1, 3).map(Number));
    else if (w[0] === 'f')
      for (const corner of w.slice(1)) {
        const [a, b] = corner.split('/').map(Number);
        cornerPosition.push(...v[a - 1]);
        cornerUv.push(...vt[b - 1]);
      }
  }
  return { cornerUv, cornerPosition, vertices: v.length };
}

export async function runTextureTests({ openPlayer, serve, check, repo, nativeDir, sampleDir, work, screenshotPrefix }) {
  const textured = path.join(work, 'sample-textured');
  const made = execFileSync('python3', [path.join(repo, 'tests/uv/make_textured.py'), sampleDir, textured], { encoding: 'utf8' });
  const file = path.join(work, 'sample-textured.ltmc');
  execFileSync(path.resolve(nativeDir, 'apps/ltmc-enc'), [textured, '-o', file, '-y'], { stdio: 'ignore' });
  const decoded = path.join(work, 'sample-textured-obj');
  execFileSync(path.resolve(nativeDir, 'apps/ltmc-dec'), [file, '-o', decoded, '--format', 'obj', '-y'], { stdio: 'ignore' });
  const first = fs.readdirSync(decoded).filter((f) => f.endsWith('.obj')).sort()[0];
  const reference = readObj(path.join(decoded, first));

  const player = await openPlayer(`?texture=checker&src=${encodeURIComponent(serve('sample-textured.ltmc', file))}`);
  await player.waitForFunction(() => window.ltmcPlayer.state.framesShown >= 1 || window.ltmcPlayer.state.error, { timeout: 60000 });
  await player.evaluate(() => (window.ltmcPlayer.pause(), window.ltmcPlayer.seek(0)));
  await player.waitForFunction(() => window.ltmcPlayer.sequence?.currentFrame === 0 || window.ltmcPlayer.state.error, { timeout: 60000 });
  const got = await player.evaluate(() => {
    const { sequence, state } = window.ltmcPlayer;
    const g = sequence.geometry, index = g.index.array;
    const uv = g.getAttribute('uv')?.array, position = g.getAttribute('position').array;
    return { error: state.error, textured: state.textured, vertexCount: sequence.vertexCount,
             geometryVertexCount: sequence.geometryVertexCount, positionCount: position.length / 3,
             cornerUv: uv ? Array.from(index, (i) => [uv[2 * i], uv[2 * i + 1]]).flat() : null,
             cornerPosition: Array.from(index, (i) => [position[3 * i], position[3 * i + 1], position[3 * i + 2]]).flat() };
  });
  let uvMismatches = 0, largestPosition = 0;
  if (got.cornerUv) {
    for (let k = 0; k < reference.cornerUv.length; ++k) if (Math.fround(reference.cornerUv[k]) !== got.cornerUv[k]) uvMismatches++;
    for (let k = 0; k < reference.cornerPosition.length; ++k)
      largestPosition = Math.max(largestPosition, Math.abs(reference.cornerPosition[k] - got.cornerPosition[k]));
  }
  const corners = reference.cornerUv.length / 2;
  check(!got.error && got.cornerUv && got.cornerUv.length === reference.cornerUv.length && uvMismatches === 0,
        'textured sample: every corner has the texture coordinates of ltmc-dec\'s OBJ, exactly',
        `${corners} corners, ${uvMismatches} differ; ${made.trim().split('\n').pop()}`);
  check(got.geometryVertexCount > got.vertexCount && got.positionCount === got.geometryVertexCount && largestPosition < 1e-4,
        'textured sample: the geometry splits the seam\'s vertices, each copy at its vertex\'s position',
        `${got.vertexCount} vertices in the file, ${got.geometryVertexCount} in the geometry; largest position difference ${largestPosition.toExponential(1)}`);

  const picture = await player.evaluate(() => {
    const copy = window.ltmcPlayer.snapshot();
    const pixels = copy.getContext('2d').getImageData(0, 0, copy.width, copy.height).data;
    let blue = 0, light = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const [r, g, b] = [pixels[i], pixels[i + 1], pixels[i + 2]];
      if (b > r + 40 && b > 60) blue++;          // the checker's #2c5d8a, lit
      else if (r > 120 && r >= b) light++;        // its #e8dcc4 (and the untextured material)
    }
    return { blue: blue / (pixels.length / 4), light: light / (pixels.length / 4) };
  });
  check(got.textured && picture.blue > 0.01 && picture.light > 0.01, 'textured sample: the player shows the checker texture',
        `${(100 * picture.blue).toFixed(1)} % blue and ${(100 * picture.light).toFixed(1)} % light pixels`);
  if (screenshotPrefix) {
    await player.screenshot({ path: `${screenshotPrefix}-textured.png` });
    console.log(`screenshot: ${screenshotPrefix}-textured.png`);
  }
  await player.close();
}
