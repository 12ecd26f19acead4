// Bouncing spheres in the browser: the native app's shader, unchanged,
// through WebGPU, from a static site (`spheres export-web DIR` writes it,
// `spheres serve` serves the same files).
//
// The page loads raytracer.wgsl (the parts the native app is built from,
// concatenated, with the bindings' declarations) and site.json (the option
// table, the decisions the native app takes from the options, and the GPU
// interface it builds from: the uniform block's layout, the bindings'
// layouts, the textures between the passes, each tracer's passes with
// their attachments and depth tests), checks its URL's options itself
// (options.js, tested against the Rust checker) and draws the shader's
// full-screen passes with Shadertoy's inputs fed as the native host feeds
// them: resolution in physical pixels, time reduced modulo 2π, iMouse with
// Shadertoy's signs.
//
// ?time=T draws that one frame and stops: rendered into a texture, read back
// and put into the canvas through a 2D context, so that what the canvas shows
// is exactly the 8-bit frame (and so that headless browsers, whose WebGPU
// canvas may stay black, show it too). document.title becomes "rendered"
// then, or "error: …" when something failed. ?present=copy animates that way.
// Otherwise the animation runs with its frame time shown and an options
// panel (P) whose changes go into the URL and reach the frame live.

// WebGPU copies rows of a texture to a buffer in multiples of this many bytes.
const ROW_ALIGNMENT = 256;
// Frame times shown as the median of this many frames.
const TIMING_WINDOW = 60;

import { ShadertoyMouse } from './mouse.js';
import { pageState } from './options.js';
import { OptionsPanel } from './panel.js';

const canvas = document.getElementById('frame');
const status = document.getElementById('status');

function show(text) {
  status.textContent = text;
  status.className = '';
  status.hidden = false;
}

function fail(message) {
  status.textContent = message;
  status.className = 'error';
  status.hidden = false;
  document.title = `error: ${message}`;
  console.error(message);
}

// The time the shader sees: the f64 time reduced into [0, period), as
// FrameInputs::shader_time does with rem_euclid (the period is
// ANIMATION_PERIOD, from site.json), then rounded to f32 by the Float32Array.
function shaderTime(time, period) {
  const reduced = time % period;
  return reduced < 0 ? reduced + period : reduced;
}

// The canvas's size in physical pixels, at least 1 × 1.
function physicalSize() {
  const ratio = window.devicePixelRatio || 1;
  return [
    Math.max(1, Math.round(canvas.clientWidth * ratio)),
    Math.max(1, Math.round(canvas.clientHeight * ratio)),
  ];
}

// A pointer event's position in physical pixels with the origin
// bottom-left, as Shadertoy's iMouse has it.
function pointerPosition(event) {
  const ratio = window.devicePixelRatio || 1;
  const box = canvas.getBoundingClientRect();
  return [(event.clientX - box.left) * ratio, (box.height - (event.clientY - box.top)) * ratio];
}

// GPU time of a pass from two timestamps, read back without stalling: a
// frame whose readback buffer is still busy is simply not timed.
class PassTimer {
  constructor(device) {
    this.device = device;
    this.querySet = device.createQuerySet({ type: 'timestamp', count: 2 });
    this.resolve = device.createBuffer({ size: 16, usage: GPUBufferUsage.QUERY_RESOLVE | GPUBufferUsage.COPY_SRC });
    this.readback = device.createBuffer({ size: 16, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
    this.times = [];
  }

  // The queries for pass `index` of `count`: the first begins the frame,
  // the last ends it, and the ones between write none (undefined).
  passWrites(index = 0, count = 1) {
    if (index !== 0 && index !== count - 1) {
      return undefined;
    }
    const writes = { querySet: this.querySet };
    if (index === 0) {
      writes.beginningOfPassWriteIndex = 0;
    }
    if (index === count - 1) {
      writes.endOfPassWriteIndex = 1;
    }
    return writes;
  }

  // Records the copy; returns whether this frame is being timed.
  record(encoder) {
    if (this.readback.mapState !== 'unmapped') {
      return false;
    }
    encoder.resolveQuerySet(this.querySet, 0, 2, this.resolve, 0);
    encoder.copyBufferToBuffer(this.resolve, 0, this.readback, 0, 16);
    return true;
  }

  async collect() {
    await this.readback.mapAsync(GPUMapMode.READ);
    const [begin, end] = new BigUint64Array(this.readback.getMappedRange());
    this.readback.unmap();
    if (end > begin) {
      this.times.push(Number(end - begin) / 1e6);
      if (this.times.length > TIMING_WINDOW) {
        this.times.shift();
      }
    }
  }

  medianMs() {
    if (this.times.length === 0) {
      return null;
    }
    return median([...this.times].sort((a, b) => a - b));
  }
}

// site.json: the option table and the GPU interface.
async function loadSite() {
  let response;
  try {
    response = await fetch(new URL('site.json', location.href), { cache: 'no-store' });
  } catch (error) {
    throw new Error(`cannot load site.json (${error.message}): serve this folder over HTTP, for example with ` +
      '`python3 -m http.server` in it, and open http://127.0.0.1:8000/');
  }
  if (!response.ok) {
    throw new Error(`cannot load site.json (HTTP ${response.status}): the folder is not a whole site; ` +
      'write it again with `spheres export-web DIR`');
  }
  return response.json();
}

async function createDevice() {
  if (window.isSecureContext === false) {
    throw new Error(`WebGPU needs a secure origin, and ${location.origin} is none: open the page over https://, ` +
      'or on this machine over http://127.0.0.1 or http://localhost.');
  }
  if (!navigator.gpu) {
    throw new Error('This browser has no WebGPU (navigator.gpu is missing). Open the page in a browser with WebGPU ' +
      'enabled (Chrome or Edge 113+, Firefox 141+, Safari 26+), over http://127.0.0.1 or https.');
  }
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) {
    throw new Error('WebGPU is present but offers no adapter: the GPU may be blocked for this browser ' +
      '(see chrome://gpu), or no driver is installed.');
  }
  const timestamps = adapter.features.has('timestamp-query');
  const device = await adapter.requestDevice({ requiredFeatures: timestamps ? ['timestamp-query'] : [] });
  device.lost.then((info) => {
    if (info.reason !== 'destroyed') {
      fail(`The GPU device was lost (${info.message || info.reason}); reload the page.`);
    }
  });
  // A software adapter (SwiftShader) is a CPU's SIMD, for which the shader
  // has faster code (CPU_ADAPTER in shaders/raytracer/interface.wgsl), as
  // the native host picks for lavapipe.
  const info = adapter.info || {};
  const cpu = Boolean(info.isFallbackAdapter ?? adapter.isFallbackAdapter);
  return { device, timestamps, cpu };
}

// The shader module, compiled once: a change of options builds new
// pipelines from it, not a new module.
async function loadShader(device) {
  const response = await fetch(new URL('raytracer.wgsl', location.href), { cache: 'no-store' });
  if (!response.ok) {
    throw new Error(`cannot load raytracer.wgsl (HTTP ${response.status}): the folder is not a whole site; ` +
      'write it again with `spheres export-web DIR`');
  }
  const module = device.createShaderModule({ label: 'raytracer.wgsl', code: await response.text() });
  const errors = (await module.getCompilationInfo()).messages.filter((message) => message.type === 'error');
  if (errors.length > 0) {
    throw new Error('raytracer.wgsl does not compile:\n' +
      errors.map((message) => `${message.lineNum}:${message.linePos}: ${message.message}`).join('\n'));
  }
  return module;
}

// The raytracer's passes for `state` and `format`, one pipeline each, as
// site.json's interface lists them: the grid's one pass, or adaptive
// antialiasing's probes, cheap half (which marks in a depth buffer the quads
// of pixels that need the full path) and full path (whose depth test reads
// those marks), as src/render/adaptive.rs builds them from the same list.
// Built asynchronously, so that an animation goes on while they compile.
async function createPasses(device, module, site, state, format, cpu) {
  const gpu = site.interface;
  const constants = { ...state.constants, [site.cpuAdapterConstant]: cpu ? 1 : 0 };
  try {
    return await Promise.all(gpu.tracers[state.tracer].map(async (pass) => {
      const entries = pass.bindings.map(({ slot }) => layoutEntry(gpu.bindings.find((b) => b.binding === slot)));
      const layout = device.createBindGroupLayout({ label: pass.entry, entries });
      const onto = pass.onto === 'frame' ? format : gpu.textures[pass.onto].format;
      return {
        ...pass,
        layout,
        pipeline: await device.createRenderPipelineAsync({
          label: pass.entry,
          layout: device.createPipelineLayout({ bindGroupLayouts: [layout] }),
          vertex: { module, entryPoint: gpu.vertexEntry, constants },
          fragment: { module, entryPoint: pass.entry, constants, targets: [{ format: onto }] },
          primitive: { topology: 'triangle-list' },
          depthStencil: pass.depthStencil ?? undefined,
        }),
      };
    }));
  } catch (error) {
    throw new Error(`WebGPU refused the pipeline: ${error.message}`);
  }
}

// A binding's GPUBindGroupLayoutEntry as site.json writes it, its stages'
// names as GPUShaderStage flags.
function layoutEntry(binding) {
  const { variable, resource, visibility, ...entry } = binding;
  return { ...entry, visibility: visibility.reduce((flags, stage) => flags | GPUShaderStage[stage.toUpperCase()], 0) };
}

// The median of sorted values, by the native app's rule (src/statistics.rs):
// the middle one, or the mean of the two in the middle.
function median(sorted) {
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 === 1 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
}

// Everything one frame needs besides its target.
class Raytracer {
  constructor(device, site, state, passes, timer) {
    this.device = device;
    this.gpu = site.interface;
    this.period = site.animationPeriod;
    this.live = state.live;
    this.passes = passes;
    this.timer = timer;
    this.size = [0, 0];
    this.uniforms = device.createBuffer({
      size: this.gpu.uniforms.bytes,
      usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
  }

  // New passes (other pipeline constants or another tracer): their bind
  // groups are made on the next frame.
  setPasses(passes) {
    this.passes = passes;
    this.size = [0, 0];
  }

  // The textures between the passes that the passes use (site.json's
  // textures, with the usages the native app gives them) and each pass's
  // bind group, for `size`.
  resize(size) {
    if (size[0] === this.size[0] && size[1] === this.size[1]) {
      return;
    }
    this.size = size;
    const uses = new Set(this.passes.flatMap((pass) => [pass.onto, pass.depthAttachment?.texture,
      ...pass.bindings.map(({ resource }) => resource)]));
    const views = {};
    for (const [name, texture] of Object.entries(this.gpu.textures)) {
      if (uses.has(name)) {
        const usage = texture.usage.reduce((flags, name) => flags | GPUTextureUsage[name], 0);
        views[name] = this.device.createTexture({ size, format: texture.format, usage }).createView();
      }
    }
    this.views = views;
    this.bindGroups = this.passes.map((pass) => this.device.createBindGroup({
      layout: pass.layout,
      entries: pass.bindings.map(({ slot, resource }) => ({
        binding: slot,
        resource: resource === 'frameUniforms' ? { buffer: this.uniforms } : views[resource],
      })),
    }));
  }

  // The uniform block at the interface's offsets: the frame's inputs, then
  // the live options.
  writeUniforms([width, height], time, mouse) {
    const layout = this.gpu.uniforms;
    const data = new Float32Array(layout.bytes / 4);
    data.set([width, height], layout.resolution / 4);
    data[layout.time / 4] = shaderTime(time, this.period);
    data[layout.aspect / 4] = width / height;
    data.set(mouse, layout.mouse / 4);
    data.set([0, 0], layout.jitter / 4);
    data.set(this.live, layout.options / 4);
    this.device.queue.writeBuffer(this.uniforms, 0, data);
  }

  // Records one frame into `view`; returns whether it is being timed.
  encode(encoder, view, size, time, mouse) {
    this.writeUniforms(size, time, mouse);
    this.resize(size);
    this.passes.forEach(({ pipeline, onto, colorLoadOp, depthAttachment }, index) => {
      const { texture, ...depth } = depthAttachment || {};
      const pass = encoder.beginRenderPass({
        colorAttachments: [{
          view: onto === 'frame' ? view : this.views[onto],
          loadOp: colorLoadOp,
          storeOp: 'store',
          clearValue: [0, 0, 0, 1],
        }],
        depthStencilAttachment: depthAttachment ? { ...depth, view: this.views[texture] } : undefined,
        timestampWrites: this.timer ? this.timer.passWrites(index, this.passes.length) : undefined,
      });
      pass.setPipeline(pipeline);
      pass.setBindGroup(0, this.bindGroups[index]);
      pass.draw(3);
      pass.end();
    });
    return this.timer ? this.timer.record(encoder) : false;
  }
}

// Frames rendered into a texture, read back and put into the canvas through
// a 2D context: exact 8-bit pixels, and it works where presenting a WebGPU
// canvas does not (headless browsers). Used for ?time=T and ?present=copy.
class CopyPresenter {
  constructor(device, format) {
    this.device = device;
    this.format = format;
    this.size = [0, 0];
    this.context = canvas.getContext('2d');
  }

  // Texture and readback buffer for `size`, made again when it changes.
  resize(size) {
    if (size[0] === this.size[0] && size[1] === this.size[1]) {
      return;
    }
    this.size = size;
    [canvas.width, canvas.height] = size;
    this.texture = this.device.createTexture({
      size,
      format: this.format,
      usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC,
    });
    this.bytesPerRow = Math.ceil((size[0] * 4) / ROW_ALIGNMENT) * ROW_ALIGNMENT;
    this.readback = this.device.createBuffer({
      size: this.bytesPerRow * size[1],
      usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ,
    });
    this.pixels = new ImageData(size[0], size[1]);
  }

  // Draws one frame and shows it; resolves once it is on the canvas.
  async present(raytracer, size, time, mouse) {
    this.resize(size);
    const [width, height] = size;
    this.device.pushErrorScope('validation');
    const encoder = this.device.createCommandEncoder();
    const timed = raytracer.encode(encoder, this.texture.createView(), size, time, mouse);
    encoder.copyTextureToBuffer({ texture: this.texture }, { buffer: this.readback, bytesPerRow: this.bytesPerRow }, size);
    this.device.queue.submit([encoder.finish()]);
    const error = await this.device.popErrorScope();
    if (error) {
      throw new Error(`WebGPU refused the frame: ${error.message}`);
    }
    await this.readback.mapAsync(GPUMapMode.READ);
    const padded = new Uint8Array(this.readback.getMappedRange());
    for (let row = 0; row < height; row += 1) {
      const start = row * this.bytesPerRow;
      this.pixels.data.set(padded.subarray(start, start + width * 4), row * width * 4);
    }
    this.readback.unmap();
    this.context.putImageData(this.pixels, 0, 0);
    if (timed) {
      await raytracer.timer.collect();
    }
  }
}

// ?time=T: one frame, and the page says it is done.
async function drawStill(device, raytracer, format, time, mouse) {
  await new CopyPresenter(device, format).present(raytracer, physicalSize(), time, mouse);
  // Nothing over the frame: a screenshot of the window is exactly the frame.
  status.hidden = true;
  window.spheresFrameMs = raytracer.timer ? raytracer.timer.medianMs() : null;
  document.title = 'rendered';
}

// The URL's query, written as the options change but at most every
// URL_WRITE_MS (browsers limit how often a page may rewrite its address,
// and a dragged slider changes it every frame); the last one is always
// written.
const URL_WRITE_MS = 250;

class UrlWriter {
  constructor() {
    this.latest = null;
    this.timer = null;
  }

  write(search) {
    this.latest = search;
    if (this.timer === null) {
      this.timer = setTimeout(() => this.flush(), URL_WRITE_MS);
    }
  }

  flush() {
    this.timer = null;
    try {
      history.replaceState(null, '', this.latest ? `?${this.latest}` : location.pathname);
    } catch (error) {
      // Refused (too often): the next change writes it again.
      console.warn(`the address was not updated: ${error.message}`);
    }
  }
}

// No time given: the animation, steered by dragging, with the frame time
// shown and the options panel; presented through the WebGPU canvas, or with
// ?present=copy through a 2D canvas.
function animate(device, raytracer, format, site, state, rebuild) {
  let presentFrame;
  if (state.present === 'copy') {
    const presenter = new CopyPresenter(device, format);
    presentFrame = (size, time, mouse) => presenter.present(raytracer, size, time, mouse);
  } else {
    const context = canvas.getContext('webgpu');
    context.configure({ device, format, alphaMode: 'opaque' });
    presentFrame = (size, time, mouse) => {
      if (canvas.width !== size[0] || canvas.height !== size[1]) {
        [canvas.width, canvas.height] = size;
      }
      const encoder = device.createCommandEncoder();
      const timed = raytracer.encode(encoder, context.getCurrentTexture().createView(), size, time, mouse);
      device.queue.submit([encoder.finish()]);
      if (timed) {
        raytracer.timer.collect();
      }
    };
  }
  const mouse = new ShadertoyMouse(state.mouseMode, state.mouse || [0, 0, 0, 0]);
  canvas.addEventListener('pointerdown', (event) => {
    if (event.button === 0) {
      canvas.setPointerCapture(event.pointerId);
      mouse.press(pointerPosition(event));
    }
  });
  canvas.addEventListener('pointermove', (event) => mouse.move(pointerPosition(event)));
  canvas.addEventListener('pointerup', () => mouse.release());
  canvas.addEventListener('pointercancel', () => mouse.release());

  // The panel's changes: checked as the URL is (they go into it). The live
  // block takes one at once; other pipeline constants or another tracer
  // are built while the old pipelines go on drawing, and swapped in when
  // ready (only the latest of several asked for meanwhile is built next).
  // A build WebGPU refuses puts back the options that last built.
  const urlWriter = new UrlWriter();
  let drawn = { ...state, search: location.search.slice(1) };
  let current = drawn;
  let pending = null;
  let building = false;
  const buildLatest = async () => {
    building = true;
    while (pending) {
      const wanted = pending;
      pending = null;
      try {
        raytracer.setPasses(await rebuild(wanted));
        drawn = wanted;
      } catch (error) {
        if (!pending) {
          current = drawn;
          raytracer.live = drawn.live;
          mouse.setMode(drawn.mouseMode);
          urlWriter.write(drawn.search);
          panel.restore(drawn.values, drawn.search, `${error.message}; drawing on with the options that last built`);
        }
      }
    }
    building = false;
  };
  const panel = new OptionsPanel(site, drawn.values, drawn.search, (search) => {
    const next = pageState(site, search);
    if (next.error) {
      return next.error;
    }
    next.search = search;
    urlWriter.write(search);
    mouse.setMode(next.mouseMode);
    raytracer.live = next.live;
    const rebuilt = next.tracer !== current.tracer
      || Object.keys(next.constants).some((key) => next.constants[key] !== current.constants[key]);
    current = next;
    if (rebuilt) {
      pending = next;
      if (!building) {
        buildLatest();
      }
    }
    return null;
  });
  window.addEventListener('keydown', (event) => {
    const typing = event.target instanceof HTMLSelectElement
      || (event.target instanceof HTMLInputElement && event.target.type === 'number');
    const plain = !event.ctrlKey && !event.metaKey && !event.altKey && !event.repeat;
    if ((event.key === 'p' || event.key === 'P') && plain && !typing) {
      panel.toggle();
    }
  });

  const start = performance.now();
  const intervals = [];
  let last = start;
  let shownAt = 0;
  const frame = async (now) => {
    const size = physicalSize();
    try {
      await presentFrame(size, (now - start) / 1000, mouse.uniform());
    } catch (error) {
      fail(error.message);
      return;
    }
    mouse.frameDrawn();
    window.spheresFramesDrawn = (window.spheresFramesDrawn || 0) + 1;
    intervals.push(now - last);
    if (intervals.length > TIMING_WINDOW) {
      intervals.shift();
    }
    last = now;
    if (now - shownAt > 500) {
      shownAt = now;
      const gpuMs = raytracer.timer ? raytracer.timer.medianMs() : null;
      const intervalMs = median([...intervals].sort((a, b) => a - b));
      const timing = gpuMs === null
        ? `${intervalMs.toFixed(1)} ms per frame (time between frames; this browser has no GPU timestamps)`
        : `${gpuMs.toFixed(2)} ms GPU per frame, ${intervalMs.toFixed(1)} ms between frames`;
      const compiling = building ? ' · building pipelines…' : '';
      show(`${timing}${compiling}\n${size[0]}×${size[1]} · ${current.options}\n` +
        'drag to steer the camera · P options');
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

async function main() {
  const site = await loadSite();
  const state = pageState(site, location.search);
  if (state.error) {
    throw new Error(state.error);
  }
  const { device, timestamps, cpu } = await createDevice();
  const still = state.time !== null;
  // Frames read back into a 2D canvas are drawn in the 8-bit RGBA format of
  // the native app's PNGs, whose bytes ImageData takes as they are.
  const format = still || state.present === 'copy' ? site.interface.frameFormat : navigator.gpu.getPreferredCanvasFormat();
  const module = await loadShader(device);
  const rebuild = (wanted) => createPasses(device, module, site, wanted, format, cpu);
  const raytracer = new Raytracer(device, site, state, await rebuild(state), timestamps ? new PassTimer(device) : null);
  if (still) {
    await drawStill(device, raytracer, format, state.time, state.mouse || [0, 0, 0, 0]);
  } else {
    animate(device, raytracer, format, site, state, rebuild);
  }
}

main().catch((error) => fail(error.message));
