// The browser side of crates/tests/tests/browser_three.rs: renders the exported example through
// the shipped module (export/three/revbump.js, unedited) in scenes the Rust side then measures,
// and posts each frame's pixels (RGBA, rows bottom-up as WebGL reads them) to the test's server.

import * as THREE from 'three';
import { RevbumpObject } from '/export/three/revbump.js';

const spec = await (await fetch('/spec.json')).json();
const [width, height] = spec.size;

async function post(name, body) {
  await fetch(`/result/${name}`, { method: 'POST', body });
}

window.addEventListener('error', (event) => post('error', String(event.message)));
const consoleError = console.error;
console.error = (...args) => {
  post('error', args.map(String).join(' '));
  consoleError(...args);
};
window.addEventListener('unhandledrejection', (event) => post('error', String(event.reason?.stack ?? event.reason)));

function makeRenderer(reversedDepthBuffer) {
  const renderer = new THREE.WebGLRenderer({ alpha: true, preserveDrawingBuffer: true, reversedDepthBuffer });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.setClearColor(0x000000, 0);
  renderer.debug.checkShaderErrors = true;
  document.body.append(renderer.domElement);
  return renderer;
}

function projectCamera() {
  const view = spec.camera;
  const camera = new THREE.PerspectiveCamera(view.fovy_degrees, width / height, 0.05, 50);
  camera.position.fromArray(view.eye);
  camera.lookAt(new THREE.Vector3().fromArray(view.target));
  camera.updateMatrixWorld();
  return camera;
}

function pixels(renderer) {
  const gl = renderer.getContext();
  const data = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, data);
  return data;
}

async function frame(name, renderer, scene, camera) {
  renderer.render(scene, camera);
  const data = pixels(renderer);
  const gl = renderer.getContext();
  const error = gl.getError();
  if (error !== gl.NO_ERROR) await post('error', `${name}: WebGL error ${error}`);
  await post(name, data);
}

const manifestUrl = '/export/manifest.json';
const report = {};

for (const reversed of [false, true]) {
  const renderer = makeRenderer(reversed);
  report[`reversed_depth_${reversed}`] = renderer.capabilities.reversedDepthBuffer;
  const suffix = reversed ? 'reversed' : 'default';
  const camera = projectCamera();

  // The project's own shading, as `revbump render` draws it.
  const object = await RevbumpObject.load(manifestUrl, { shading: 'revbump' });
  const scene = new THREE.Scene();
  scene.add(object);
  await frame(`revbump_${suffix}`, renderer, scene, camera);

  // A red plane through the object: hidden exactly where it is behind the surface.
  const plane = new THREE.Mesh(
    new THREE.PlaneGeometry(spec.plane.size, spec.plane.size),
    new THREE.MeshBasicMaterial({ color: 0xff0000, side: THREE.DoubleSide }),
  );
  plane.rotation.x = -Math.PI / 2;
  plane.position.y = spec.plane.y;
  scene.add(plane);
  await frame(`plane_${suffix}`, renderer, scene, camera);
  scene.remove(plane);

  // Live parameters: the beveled variant.
  object.setParameters(spec.changed_parameters);
  await frame(`parameters_${suffix}`, renderer, scene, camera);
  object.setParameters(spec.original_parameters);

  // A moved, rotated, non-uniformly scaled object under a transformed parent, against the
  // untransformed object seen by the camera moved the other way.
  const parent = new THREE.Group();
  parent.position.fromArray(spec.transform.parent_position);
  parent.rotation.set(...spec.transform.parent_rotation);
  parent.add(object);
  object.position.fromArray(spec.transform.position);
  object.quaternion.setFromEuler(new THREE.Euler(...spec.transform.rotation));
  object.scale.fromArray(spec.transform.scale);
  scene.add(parent);
  parent.updateMatrixWorld(true);
  const worldFromObject = object.matrixWorld.clone();
  await frame(`moved_${suffix}`, renderer, scene, camera);
  parent.remove(object);
  scene.remove(parent);
  object.position.set(0, 0, 0);
  object.quaternion.identity();
  object.scale.set(1, 1, 1);
  scene.add(object);
  const counterCamera = camera.clone();
  counterCamera.matrixAutoUpdate = false;
  counterCamera.matrixWorldAutoUpdate = false;
  counterCamera.matrixWorld.copy(worldFromObject.clone().invert().multiply(camera.matrixWorld));
  counterCamera.matrixWorldInverse.copy(counterCamera.matrixWorld).invert();
  await frame(`counter_moved_${suffix}`, renderer, scene, counterCamera);
  object.dispose();

  // Three's lighting, a ground plane and a directional light's shadow, with and without the
  // object casting it.
  const lit = await RevbumpObject.load(manifestUrl, { shading: 'standard' });
  const litScene = new THREE.Scene();
  renderer.shadowMap.enabled = true;
  const ground = new THREE.Mesh(
    new THREE.PlaneGeometry(20, 20),
    new THREE.MeshStandardMaterial({ color: 0xb0b0b0, roughness: 1 }),
  );
  ground.rotation.x = -Math.PI / 2;
  ground.position.y = spec.ground_y;
  ground.receiveShadow = true;
  const sun = new THREE.DirectionalLight(0xffffff, 3);
  sun.position.fromArray(spec.sun);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  Object.assign(sun.shadow.camera, { left: -2, right: 2, top: 2, bottom: -2, near: 0.1, far: 10 });
  litScene.add(lit, ground, sun, new THREE.AmbientLight(0xffffff, 0.4));
  lit.castShadow = false;
  await frame(`unshadowed_${suffix}`, renderer, litScene, camera);
  lit.castShadow = true;
  await frame(`shadowed_${suffix}`, renderer, litScene, camera);
  // A point light's cube shadow map.
  litScene.remove(sun);
  const bulb = new THREE.PointLight(0xffffff, 40, 0, 2);
  bulb.position.fromArray(spec.bulb);
  bulb.castShadow = true;
  bulb.shadow.mapSize.set(512, 512);
  litScene.add(bulb);
  lit.castShadow = false;
  await frame(`point_unshadowed_${suffix}`, renderer, litScene, camera);
  lit.castShadow = true;
  await frame(`point_shadowed_${suffix}`, renderer, litScene, camera);
  litScene.remove(bulb);
  litScene.add(sun);
  litScene.remove(ground);
  await frame(`standard_${suffix}`, renderer, litScene, camera);
  lit.dispose();
  renderer.dispose();
  renderer.domElement.remove();
}

await post('report', JSON.stringify(report));
await post('done', 'ok');
