// revbump for three.js (r160 or newer): the ray-marched solid of a revbump export as a
// THREE.Mesh. Written into every export by `revbump export` (DIR/three/revbump.js); the shaders
// beside it (shaders.js) are generated from the project's one WGSL source.
//
//   import { RevbumpObject } from './DIR/three/revbump.js';
//   const object = await RevbumpObject.load('./DIR/manifest.json', { shading: 'standard' });
//   object.position.set(2, 0, 0);   // any transform, any parent
//   scene.add(object);              // then render as usual
//
// The mesh is the 12-triangle shape box in revbump object space (+Y up, the revolution axis is
// the Y axis, the profile's width is one unit) under the mesh's own matrixWorld. Before each
// draw it hands the shader the model, view and projection matrices, the viewport size and the
// renderer's depth convention; the shader marches the solid, discards misses and writes the
// hits' depth, so the solid intersects other objects and casts shadows like any mesh.

import * as THREE from 'three';
import * as shaders from './shaders.js';

const SHADINGS = ['standard', 'revbump'];

async function fetchOk(url) {
  const response = await fetch(url);
  if (!response.ok) {
    throw new Error(`revbump: could not load ${url} (HTTP ${response.status})`);
  }
  return response;
}

// A raw little-endian float32 map (row 0 first, as revbump writes them): texelFetch reads row j
// of the file at texel row j, whatever a loader's flipY default would have done.
async function floatTexture(url, width, height, channels) {
  const bytes = await (await fetchOk(url)).arrayBuffer();
  const expected = width * height * channels * 4;
  if (bytes.byteLength !== expected) {
    throw new Error(`revbump: ${url} holds ${bytes.byteLength} bytes, the manifest says ${width} × ${height} × ${channels} floats (${expected} bytes)`);
  }
  const format = channels === 4 ? THREE.RGBAFormat : THREE.RGFormat;
  const texture = new THREE.DataTexture(new Float32Array(bytes), width, height, format, THREE.FloatType);
  texture.flipY = false;
  texture.colorSpace = THREE.NoColorSpace;
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return texture;
}

// R_max of the variant's solid from the profile's inked rows (the renderer's
// SolidExtent::cell_radius; the manifest's solid_extent).
function cellRadius(extent, e, b, c) {
  const slabBottom = extent.y_bot - e;
  const reach = (depth) => e + b * Math.min(Math.max(depth, 0), c);
  let largest = 0;
  for (const [yLo, rOuter] of extent.inked_rows) {
    if (yLo + extent.texel_size < slabBottom) continue;
    const yRow = Math.max(yLo, slabBottom);
    const depth0 = extent.y_top - yRow;
    const rho0 = reach(depth0);
    const gMax = Math.max(yRow - slabBottom, 0);
    const gClamp = depth0 >= c ? 0 : Math.min(c - Math.max(depth0, 0), gMax);
    const at = (g) => {
      const rho = rho0 + b * Math.min(g, gClamp);
      return rOuter + Math.sqrt(Math.max(rho * rho - g * g, 0));
    };
    let best = Math.max(at(0), at(gClamp));
    if (b < 1) {
      const stationary = (b * rho0) / (1 - b * b);
      if (stationary > 0 && stationary < gClamp) best = Math.max(best, at(stationary));
    }
    largest = Math.max(largest, best);
  }
  return largest + extent.texel_size;
}

const UNLIMITED_CHAMFER = 1.0e30;

function checkNumber(name, value, min, max) {
  if (typeof value !== 'number' || !Number.isFinite(value) || value < min || value > max) {
    throw new RangeError(`revbump: ${name} must be a number between ${min} and ${max}, got ${value}`);
  }
  return value;
}

function checkCount(name, value, min, max) {
  checkNumber(name, value, min, max);
  if (!Number.isInteger(value)) throw new RangeError(`revbump: ${name} must be a whole number, got ${value}`);
  return value;
}

/** The solid of a revbump export, drawn by ray marching in its shape box. */
export class RevbumpObject extends THREE.Mesh {
  /**
   * Loads an export: `manifestUrl` is its manifest.json (relative to the page).
   * `options.shading`: 'standard' (three's MeshStandardMaterial lighting, environment and tone
   * mapping on the marched normal; the default) or 'revbump' (the project's own lighting: the
   * pixels of `revbump render`). 'standard' takes the project's base colour, roughness and
   * metalness from the manifest; `options.material`: MeshStandardMaterial parameters that
   * override them (colour, roughness, metalness, envMap…).
   */
  static async load(manifestUrl, options = {}) {
    const url = new URL(manifestUrl, globalThis.location?.href);
    const manifest = await (await fetchOk(url)).json();
    if (manifest.format !== 'revbump-export' || manifest.version !== 2) {
      throw new Error(`revbump: ${url} is not a revbump export this module reads (format ${manifest.format} version ${manifest.version}; it reads revbump-export version 2)`);
    }
    const [shapeWidth, shapeHeight] = manifest.shape_map.size;
    const [depthWidth, depthHeight] = manifest.depth_map.size;
    const [shape, depth] = await Promise.all([
      floatTexture(new URL(manifest.three.shape_map, url), shapeWidth, shapeHeight, 4),
      floatTexture(new URL(manifest.three.depth_map, url), depthWidth, depthHeight, 2),
    ]);
    return new RevbumpObject(manifest, shape, depth, options);
  }

  constructor(manifest, shapeTexture, depthTexture, options = {}) {
    const shading = options.shading ?? 'standard';
    if (!SHADINGS.includes(shading)) {
      throw new RangeError(`revbump: options.shading must be one of ${SHADINGS.join(', ')}, got ${shading}`);
    }
    super(new THREE.BufferGeometry(), undefined);
    this.type = 'RevbumpObject';
    this.manifest = manifest;
    this.shading = shading;

    const value = (name) => manifest.uniforms.solid.fields.find((field) => field.name === name).value;
    this.solid = {};
    for (const field of manifest.uniforms.solid.fields) {
      this.solid[field.name] = new THREE.Vector4().fromArray(value(field.name));
    }
    this.view = {
      world_from_object: new THREE.Matrix4(),
      view_from_world: new THREE.Matrix4(),
      clip_from_view: new THREE.Matrix4(),
      viewport: new THREE.Vector4(1, 1, 1, 0),
    };
    const names = shaders.names;
    this.revbumpUniforms = {
      [names.view_vertex]: { value: this.view },
      [names.view_fragment]: { value: this.view },
      [names.solid]: { value: this.solid },
      [names.shape_map]: { value: shapeTexture },
      [names.depth_map]: { value: depthTexture },
    };
    this.textures = [shapeTexture, depthTexture];

    this.material = shading === 'revbump' ? this.#revbumpMaterial() : this.#standardMaterial(options.material);
    this.material.shadowSide = THREE.BackSide;
    this.customDepthMaterial = new THREE.RawShaderMaterial({
      name: 'revbump depth',
      glslVersion: THREE.GLSL3,
      vertexShader: shaders.vertexShader,
      fragmentShader: shaders.depthFragmentShader,
      uniforms: this.revbumpUniforms,
      side: THREE.BackSide,
    });
    // Point lights' cube shadow maps are read as depth too (three r18x), so one material
    // serves both.
    this.customDistanceMaterial = this.customDepthMaterial;

    const params = manifest.params;
    this.parameters = {
      e: params.extension,
      b: params.bevel,
      c: params.chamfer ?? Infinity,
      a: params.bump,
      repeat: [...params.repeat],
      iterations: manifest.quality.iterations,
      refine: manifest.quality.refinement,
    };
    this.#updateBox();
  }

  #revbumpMaterial() {
    return new THREE.RawShaderMaterial({
      name: 'revbump',
      glslVersion: THREE.GLSL3,
      vertexShader: shaders.vertexShader,
      fragmentShader: shaders.fragmentShader,
      uniforms: this.revbumpUniforms,
      side: THREE.BackSide,
    });
  }

  // The project's material (manifest.material), overridden by `parameters`.
  #standardMaterial(parameters = {}) {
    const project = this.manifest.material;
    const [r, g, b] = project.base_colour_linear;
    const color = new THREE.Color().setRGB(r, g, b, THREE.LinearSRGBColorSpace);
    const material = new THREE.MeshStandardMaterial({
      color,
      roughness: project.roughness,
      metalness: project.metalness,
      ...parameters,
    });
    material.side = THREE.BackSide;
    material.onBeforeCompile = (shader) => {
      Object.assign(shader.uniforms, this.revbumpUniforms);
      const vertexMain = shader.vertexShader.lastIndexOf('void main() {');
      const vertexEnd = shader.vertexShader.lastIndexOf('}');
      shader.vertexShader =
        shader.vertexShader.slice(0, vertexMain) +
        shaders.vertexChunk +
        shader.vertexShader.slice(vertexMain, vertexEnd) +
        '\trevbump_vertex();\n}\n';
      const fragmentMain = shader.fragmentShader.lastIndexOf('void main() {');
      shader.fragmentShader =
        shader.fragmentShader.slice(0, fragmentMain) +
        shaders.geometryChunk +
        '\nvec3 revbump_view_position;\n#define vViewPosition revbump_view_position\n' +
        'void main() {\n\trevbump_geometry();\n\trevbump_view_position = -_fs2p_location0.xyz;\n' +
        shader.fragmentShader
          .slice(fragmentMain + 'void main() {'.length)
          .replace(
            '#include <normal_fragment_begin>',
            'float faceDirection = 1.0;\n\tvec3 normal = normalize(_fs2p_location1.xyz);\n\tvec3 nonPerturbedNormal = normal;',
          );
    };
    material.customProgramCacheKey = () => 'revbump-standard';
    return material;
  }

  // The tight box of the current parameters, as the geometry and as solid.box_min / box_max.
  #updateBox() {
    const { e, b, c, repeat } = this.parameters;
    const extent = this.manifest.solid_extent;
    const radius = cellRadius(extent, e, b, c);
    const min = new THREE.Vector3(-radius * repeat[0], extent.y_bot - e, -radius * repeat[1]);
    const max = new THREE.Vector3(radius * repeat[0], extent.y_top + e, radius * repeat[1]);
    this.solid.box_min.set(min.x, min.y, min.z, 2 * radius);
    this.solid.box_max.set(max.x, max.y, max.z, radius);
    const size = new THREE.Vector3().subVectors(max, min);
    const centre = new THREE.Vector3().addVectors(max, min).multiplyScalar(0.5);
    const box = new THREE.BoxGeometry(size.x, size.y, size.z);
    box.translate(centre.x, centre.y, centre.z);
    box.setAttribute(shaders.names.position_attribute, box.getAttribute('position'));
    this.geometry.dispose();
    this.geometry = box;
  }

  /**
   * Changes any of the variant's parameters for the next frame: extension e, bevel slope b,
   * chamfer depth c (Infinity or null: no limit), bump scale a, repeat [nx, nz], march
   * iterations, bisection refinement steps. Bad values throw a RangeError and change nothing.
   */
  setParameters(changes) {
    const next = { ...this.parameters, ...changes };
    if (changes.c === null) next.c = Infinity;
    checkNumber('e', next.e, 0, 4);
    checkNumber('b', next.b, 0, 64);
    if (next.c !== Infinity) checkNumber('c', next.c, 0, 64);
    checkNumber('a', next.a, -16, 16);
    if (!Array.isArray(next.repeat) || next.repeat.length !== 2) {
      throw new RangeError(`revbump: repeat must be [nx, nz], got ${next.repeat}`);
    }
    checkCount('repeat nx', next.repeat[0], 1, 256);
    checkCount('repeat nz', next.repeat[1], 1, 256);
    checkCount('iterations', next.iterations, 1, 4096);
    checkCount('refine', next.refine, 0, 64);
    this.parameters = { ...next, repeat: [...next.repeat] };
    const { e, b, c, a, repeat, iterations, refine } = this.parameters;
    this.solid.variant.set(e, b, c === Infinity ? UNLIMITED_CHAMFER : c, a);
    this.solid.counts.set(repeat[0], repeat[1], iterations, refine);
    this.#updateBox();
  }

  #setView(renderer, camera, height, material) {
    this.view.world_from_object.copy(this.matrixWorld);
    this.view.view_from_world.copy(camera.matrixWorldInverse);
    this.view.clip_from_view.copy(camera.projectionMatrix);
    const reversed = renderer.state?.buffers?.depth?.getReversed?.() ?? renderer.capabilities.reversedDepthBuffer;
    const target = renderer.getRenderTarget();
    const linear = target !== null && target.texture?.colorSpace === THREE.SRGBColorSpace;
    const width = target ? target.width : renderer.getDrawingBufferSize(new THREE.Vector2()).x;
    this.view.viewport.set(width, height, reversed ? 0 : 1, linear ? 1 : 0);
    material.uniformsNeedUpdate = true;
  }

  onBeforeRender(renderer, scene, camera, geometry, material) {
    const viewport = renderer.getCurrentViewport(new THREE.Vector4());
    this.#setView(renderer, camera, Math.max(viewport.w, 1), material);
  }

  onBeforeShadow(renderer, object, camera, shadowCamera, geometry, depthMaterial) {
    const target = renderer.getRenderTarget();
    this.#setView(renderer, shadowCamera, target ? target.height : 1024, depthMaterial);
  }

  /** Frees the GPU resources: geometry, materials, textures. */
  dispose() {
    this.geometry.dispose();
    this.material.dispose();
    this.customDepthMaterial.dispose();
    for (const texture of this.textures) texture.dispose();
  }
}
