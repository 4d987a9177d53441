// Not run: type-checked by tsc (browser_tests.mjs), against the package's .d.ts files and @types/three.
import * as THREE from 'three';
import { LTMCLoader, LTMCSequence, LtmcError } from 'ltmc/three';
import { LtmcDecoder, Status, compileLtmc } from 'ltmc';
import { preloadLTMCWorker } from 'ltmc/preload';

preloadLTMCWorker('/decoder/');

const scene = new THREE.Scene();
const loader = new LTMCLoader().setWorkerLimit(2).setDecoderPath('/decoder/').setRangeRequests(true).preload();
loader.setPath('/models/').setRequestHeader({ 'X-A': 'b' }).setWithCredentials(true);
const sequence: LTMCSequence = loader.load('crane.ltmc', (s) => {
  scene.add(s.mesh);
  s.play();
  const n: number = s.frameCount + s.fps + s.vertexCount + s.currentFrame;
  s.seek(100).then((same) => same.pause());
  s.addEventListener('frame', (event) => console.log(event.frame));
}, (event) => console.log(event.loaded), (error) => {
  if (error instanceof LtmcError) console.log(error.status, error.framesDecoded, error.summary, error.byteOffset ?? 'no offset');
});
// A superseded seek rejects with an AbortError; a render loop with THREE.Timer.
sequence.seek(10).catch((error: unknown) => {
  if (!(error instanceof DOMException && error.name === 'AbortError')) throw error;
});
const timer = new THREE.Timer();
timer.connect(document);
function frame(time: number) {
  timer.update(time);
  sequence.update(timer.getDelta());
}
async function morph(s: LTMCSequence) {
  const { morphTargets, clip } = await s.toMorphAnimation({ maxBytes: 1e8 });
  const mixer = new THREE.AnimationMixer(s.mesh);
  mixer.clipAction(clip).play();
  s.geometry.morphAttributes.position = morphTargets;
}
async function decode() {
  const d = await LtmcDecoder.fromUrl('x.ltmc', { wasmModule: compileLtmc() });
  const xyz = new Float32Array(3 * d.getInfo().vertexCount);
  const normals = new Float32Array(xyz.length);
  while (await d.nextFrame(xyz)) d.vertexNormals(normals);
  if (Status.OK !== 0) throw new Error();
  d.close();
}
const p: Promise<LTMCSequence> = loader.loadAsync('a.ltmc');
sequence.update(0.016);
loader.dispose();
