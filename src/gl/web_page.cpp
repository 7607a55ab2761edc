// The WebGL 2 twin of gl::SceneDraw (scene_draw.cpp): the same programs, blocks, uniforms and
// fixed state, drawn into the page's canvas; plus orbit controls that move the camera about its
// centre (drag to rotate, wheel to zoom, double-click to return to the scene's camera).
#include "gl/web_page.h"

namespace glint::gl {

const char* const kWebPageTemplate = R"glint(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>@TITLE@</title>
<style>
html, body { margin: 0; padding: 0; background: #000; overflow: hidden; }
canvas { display: block; cursor: grab; }
pre { color: #f66; margin: 8px; }
</style>
</head>
<body>
<canvas id="glint" title="drag: rotate about the camera's centre; wheel: zoom; double-click: the scene's camera"></canvas>
<script type="application/json" id="glint-data">@DATA@</script>
<script type="application/octet-stream" id="glint-buffer">@BUFFER@</script>
<script>
"use strict";
(function () {
  function fail(message) {
    const p = document.createElement("pre");
    p.textContent = "glint: " + message;
    document.body.appendChild(p);
    throw new Error(message);
  }
  const data = JSON.parse(document.getElementById("glint-data").textContent);
  const U = data.uniforms, P = data.page;
  const W = U.image.width, H = U.image.height;
  const canvas = document.getElementById("glint");
  canvas.width = W;
  canvas.height = H;
  canvas.style.width = W + "px";
  canvas.style.height = H + "px";
  // An RGBA8 + depth colour buffer without multisampling, like the gl backend's framebuffer.
  const gl = canvas.getContext("webgl2", {antialias: false, alpha: false, depth: true, stencil: false,
                                          premultipliedAlpha: false, preserveDrawingBuffer: true});
  if (!gl) fail("WebGL 2 is not available in this browser");
  if (P.exposureNotApplied) console.warn("glint: image.exposure is not applied to lit objects in this page");

  const text = atob(document.getElementById("glint-buffer").textContent.replace(/\s+/g, ""));
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  const buffer = bytes.buffer;

  // Programs, with their blocks bound as the gl backend binds them (Lights 0, Materials 1).
  function shader(type, source, name) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) fail(name + ": " + gl.getShaderInfoLog(s));
    return s;
  }
  const programs = U.programs.map(function (p) {
    const src = P.shaders.find(function (s) { return s.name === p.name; });
    const prog = gl.createProgram();
    gl.attachShader(prog, shader(gl.VERTEX_SHADER, src.vertex, p.vertex));
    gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, src.fragment, p.fragment));
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) fail(p.name + ": " + gl.getProgramInfoLog(prog));
    const sizes = {};
    p.blocks.forEach(function (b) {
      sizes[b.name] = b.size;
      const index = gl.getUniformBlockIndex(prog, b.name);
      if (index !== gl.INVALID_INDEX) gl.uniformBlockBinding(prog, index, b.binding);
    });
    return {program: prog, sizes: sizes};
  });

  function blockImage(size, uniforms, block) {
    const f = new Float32Array(size / 4);
    uniforms.forEach(function (u) { if (u.block === block) f.set(u.value, u.offset / 4); });
    return f;
  }
  function uniformBuffer(data) {
    const b = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, b);
    gl.bufferData(gl.UNIFORM_BUFFER, data, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.UNIFORM_BUFFER, null);
    return b;
  }

  // The lights: one block shared by every program.
  let lightsSize = 0;
  programs.forEach(function (p) { lightsSize = Math.max(lightsSize, p.sizes.Lights || 0); });
  const lightsUbo = lightsSize > 0 ? uniformBuffer(blockImage(lightsSize, U.uniforms, "Lights")) : null;

  // Meshes: GL buffers once per mesh; a vertex array per object (its program's layout).
  const meshBuffers = P.meshes.map(function (m) {
    function array(offset, components) {
      if (offset < 0) return null;
      const b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(buffer, offset, m.vertices * components), gl.STATIC_DRAW);
      return b;
    }
    const r = {positions: array(m.positions, 3), normals: array(m.normals, 3), materialIndex: array(m.materialIndex, 1),
               colors: array(m.colors, 4), texcoords: array(m.texcoords, 2), tangents: array(m.tangents, 4), count: m.count};
    r.indices = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, r.indices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(buffer, m.indices, m.count), gl.STATIC_DRAW);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, null);
    return r;
  });
  // Textures: each image once with every level glint built (never generateMipmap), as the gl
  // backend uploads them; the filters and wraps are set per draw from uniforms.json.
  const textures = P.textures.map(function (t) {
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    t.levels.forEach(function (l, k) {
      gl.texImage2D(gl.TEXTURE_2D, k, gl.RGBA8, l.width, l.height, 0, gl.RGBA, gl.UNSIGNED_BYTE,
                    new Uint8Array(buffer, l.offset, l.width * l.height * 4));
    });
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_BASE_LEVEL, 0);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, t.levels.length - 1);
    gl.bindTexture(gl.TEXTURE_2D, null);
    return tex;
  });
  const filters = {nearest: gl.NEAREST, linear: gl.LINEAR, nearest_mipmap_nearest: gl.NEAREST_MIPMAP_NEAREST,
                   linear_mipmap_nearest: gl.LINEAR_MIPMAP_NEAREST, nearest_mipmap_linear: gl.NEAREST_MIPMAP_LINEAR,
                   linear_mipmap_linear: gl.LINEAR_MIPMAP_LINEAR};
  const wraps = {repeat: gl.REPEAT, clamp_to_edge: gl.CLAMP_TO_EDGE, mirrored_repeat: gl.MIRRORED_REPEAT};
  const draws = [];
  U.objects.forEach(function (o, i) {
    const meshIndex = P.objectMesh[i];
    if (meshIndex < 0) return;
    const m = meshBuffers[meshIndex];
    const pi = U.programs.findIndex(function (p) { return p.name === o.program; });
    const prog = programs[pi];
    const lit = !o.program.startsWith("unlit");
    const colored = !lit || o.program.includes("_color_material");  // reads the color attribute
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    function attribute(b, location, components) {
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.vertexAttribPointer(location, components, gl.FLOAT, false, 0, 0);
      gl.enableVertexAttribArray(location);
    }
    attribute(m.positions, 0, 3);
    if (lit) attribute(m.normals, 1, 3);
    if (lit && o.mesh_materials) attribute(m.materialIndex, 2, 1);
    if (colored && o.mesh_colors) attribute(m.colors, 3, 4);
    const textured = o.textures !== undefined;  // a _textured program: the texcoord attribute
    if (textured && m.texcoords) attribute(m.texcoords, 4, 2);
    const mapped = o.program.includes("_mapped");  // GGX material maps: the tangent attribute
    if (mapped && m.tangents) attribute(m.tangents, 5, 4);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, m.indices);
    gl.bindVertexArray(null);
    const size = prog.sizes.Materials || 0;
    const plain = o.uniforms.filter(function (u) { return !u.block; }).map(function (u) {
      return {name: u.name, type: u.type, value: new Float32Array(u.value), location: gl.getUniformLocation(prog.program, u.name)};
    });
    // Material runs of a textured object: its texture bound, textureEnv set (uniforms.json's
    // "textures" entry for the run's material).
    const runs = !textured ? null : P.objectRuns[i].map(function (r) {
      const t = o.textures[r.material];
      return {first: r.first, count: r.count, env: t.textureEnv, texture: r.texture >= 0 ? textures[r.texture] : null,
              cutoff: o.alpha ? o.alpha.cutoffs[r.material] : -1,
              matrix: new Float32Array(t.textureMatrix || [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
              min: t.min_filter ? filters[t.min_filter] : 0, mag: t.mag_filter ? filters[t.mag_filter] : 0,
              wrapS: t.wrap_s ? wraps[t.wrap_s] : 0, wrapT: t.wrap_t ? wraps[t.wrap_t] : 0,
              // The emission texture on unit 1 and its factor (0 without one).
              emission: r.emission >= 0 ? textures[r.emission] : null, emissionFactor: new Float32Array(t.emissionFactor),
              emissionParams: !t.emission ? null : [filters[t.emission.min_filter], filters[t.emission.mag_filter],
                                                    wraps[t.emission.wrap_s], wraps[t.emission.wrap_t]],
              // The material maps on units 2 to 4, with mapFlags and mapScales (uniforms.json's "maps").
              maps: !t.maps ? null : ["metallic_roughness", "normal", "occlusion"].map(function (key, k) {
                const e = t.maps[key];
                return !e || r.maps[k] < 0 ? null : {texture: textures[r.maps[k]], params: [filters[e.min_filter], filters[e.mag_filter],
                                                                                             wraps[e.wrap_s], wraps[e.wrap_t]]};
              }),
              mapFlags: t.maps ? new Float32Array(t.maps.mapFlags) : null, mapScales: t.maps ? new Float32Array(t.maps.mapScales) : null};
    });
    if (textured) {
      gl.useProgram(prog.program);
      gl.uniform1i(gl.getUniformLocation(prog.program, "tex"), 0);
      gl.uniform1i(gl.getUniformLocation(prog.program, "emissionTex"), 1);
      ["metallicRoughnessTex", "normalTex", "occlusionTex"].forEach(function (name, k) {
        const loc = gl.getUniformLocation(prog.program, name);
        if (loc !== null) gl.uniform1i(loc, 2 + k);
      });
      gl.useProgram(null);
    }
    draws.push({program: pi, vao: vao, count: m.count, uniforms: plain, runs: runs,
                textureEnv: textured ? gl.getUniformLocation(prog.program, "textureEnv") : null,
                textureMatrix: textured ? gl.getUniformLocation(prog.program, "textureMatrix") : null,
                emissionFactor: textured ? gl.getUniformLocation(prog.program, "emissionFactor") : null,
                mapFlags: mapped ? gl.getUniformLocation(prog.program, "mapFlags") : null,
                mapScales: mapped ? gl.getUniformLocation(prog.program, "mapScales") : null,
                materialsUbo: size > 0 ? uniformBuffer(blockImage(size, o.uniforms, "Materials")) : null,
                color: colored && !o.mesh_colors ? new Float32Array(o.color) : null,
                // Alpha (uniforms.json lists the objects in the first frame's drawing order).
                blend: !!o.alpha && o.alpha.mode === "blend", cutoff: o.alpha ? o.alpha.cutoffs[0] : -1,
                alphaCutoff: gl.getUniformLocation(prog.program, "alphaCutoff")});
  });

  // Matrices (column-major, in doubles until they are uploaded).
  function mul(a, b) {
    const r = new Float64Array(16);
    for (let c = 0; c < 4; ++c)
      for (let k = 0; k < 4; ++k) {
        let s = 0;
        for (let j = 0; j < 4; ++j) s += a[j * 4 + k] * b[c * 4 + j];
        r[c * 4 + k] = s;
      }
    return r;
  }
  function translation(x, y, z) { const m = identity(); m[12] = x; m[13] = y; m[14] = z; return m; }
  function identity() { const m = new Float64Array(16); m[0] = m[5] = m[10] = m[15] = 1; return m; }
  function rotation(axis, angle) {  // about a unit axis (Rodrigues)
    const x = axis[0], y = axis[1], z = axis[2], c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
    const m = identity();
    m[0] = t * x * x + c;     m[4] = t * x * y - s * z; m[8] = t * x * z + s * y;
    m[1] = t * x * y + s * z; m[5] = t * y * y + c;     m[9] = t * y * z - s * x;
    m[2] = t * x * z - s * y; m[6] = t * y * z + s * x; m[10] = t * z * z + c;
    return m;
  }
  function transform(m, v) {  // m * (x, y, z, w)
    const r = [0, 0, 0, 0];
    for (let k = 0; k < 4; ++k) r[k] = m[k] * v[0] + m[4 + k] * v[1] + m[8 + k] * v[2] + m[12 + k] * v[3];
    return r;
  }
  function normalize(v) { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; }

  // The orbit: the scene turned about the camera's centre (on the eye's -z axis at `distance`),
  // first about the camera's up axis (yaw), then about the eye's x axis (pitch); the wheel moves
  // the eye along its axis (perspective) or scales the view (orthographic). At rest the page
  // draws the exported values untouched, so the first frame is the gl backend's.
  const cam = P.camera;
  const orbit = {yaw: 0, pitch: 0, zoom: 1};
  function moved() { return orbit.yaw !== 0 || orbit.pitch !== 0 || orbit.zoom !== 1; }
  function eyeFromEye0() {
    const d0 = cam.distance, d = cam.projection === "perspective" ? d0 * orbit.zoom : d0;
    let m = translation(0, 0, d0);
    m = mul(rotation(normalize(cam.up), orbit.yaw), m);
    m = mul(rotation([1, 0, 0], orbit.pitch), m);
    return mul(translation(0, 0, -d), m);
  }
  function clipFromEye() {
    if (cam.projection === "perspective") return Float64Array.from(cam.clipFromEye);
    const s = identity();
    s[0] = s[5] = 1 / orbit.zoom;
    return mul(s, Float64Array.from(cam.clipFromEye));
  }
  function upper3(m) { return [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]]; }
  function mul3(a, b) {
    const r = new Float64Array(9);
    for (let c = 0; c < 3; ++c)
      for (let k = 0; k < 3; ++k) r[c * 3 + k] = a[k] * b[c * 3] + a[3 + k] * b[c * 3 + 1] + a[6 + k] * b[c * 3 + 2];
    return r;
  }

  // Uniform values for the current orbit: lights fixed in the world turn with the scene.
  function updateUniforms() {
    if (!moved()) {
      if (lightsUbo) {
        gl.bindBuffer(gl.UNIFORM_BUFFER, lightsUbo);
        gl.bufferSubData(gl.UNIFORM_BUFFER, 0, blockImage(lightsSize, U.uniforms, "Lights"));
      }
      draws.forEach(function (d) {
        d.current = d.uniforms.map(function (u) { return u.value; });
      });
      return;
    }
    const M = eyeFromEye0(), C = clipFromEye(), R = upper3(M);
    if (lightsUbo) {
      const values = U.uniforms.map(function (u) {
        const m = /^lights\[(\d+)\]\.(\w+)$/.exec(u.name);
        if (!m || !P.worldLights[+m[1]]) return u;
        const v = u.value;
        if (m[2] === "position") return {block: u.block, offset: u.offset, value: transform(M, v)};
        if (m[2] === "spotDirection") {
          const t = transform(M, [v[0], v[1], v[2], 0]);
          return {block: u.block, offset: u.offset, value: [t[0], t[1], t[2], v[3]]};
        }
        if (m[2] === "halfInfinite") {
          const position = U.uniforms.find(function (q) { return q.name === "lights[" + m[1] + "].position"; }).value;
          const l = transform(M, position);
          return {block: u.block, offset: u.offset, value: normalize([l[0], l[1], l[2] + 1]).concat([v[3]])};
        }
        return u;
      });
      gl.bindBuffer(gl.UNIFORM_BUFFER, lightsUbo);
      gl.bufferSubData(gl.UNIFORM_BUFFER, 0, blockImage(lightsSize, values, "Lights"));
    }
    draws.forEach(function (d) {
      const original = {};
      d.uniforms.forEach(function (u) { original[u.name] = u.value; });
      // Unlit objects have no eyeFromObject: theirs is clipFromObject with the projection removed.
      let eyeFromObject0 = original.eyeFromObject;
      if (!eyeFromObject0) eyeFromObject0 = mul(inverse(Float64Array.from(cam.clipFromEye)), Float64Array.from(original.clipFromObject));
      const eyeFromObject = mul(M, Float64Array.from(eyeFromObject0));
      d.current = d.uniforms.map(function (u) {
        if (u.name === "clipFromObject") return new Float32Array(mul(C, eyeFromObject));
        if (u.name === "eyeFromObject") return new Float32Array(eyeFromObject);
        if (u.name === "normalFromObject") return new Float32Array(mul3(R, u.value));
        return u.value;
      });
    });
  }
  function inverse(m) {  // general 4x4 inverse (cofactors)
    const a = m, r = new Float64Array(16);
    r[0] = a[5]*a[10]*a[15] - a[5]*a[11]*a[14] - a[9]*a[6]*a[15] + a[9]*a[7]*a[14] + a[13]*a[6]*a[11] - a[13]*a[7]*a[10];
    r[4] = -a[4]*a[10]*a[15] + a[4]*a[11]*a[14] + a[8]*a[6]*a[15] - a[8]*a[7]*a[14] - a[12]*a[6]*a[11] + a[12]*a[7]*a[10];
    r[8] = a[4]*a[9]*a[15] - a[4]*a[11]*a[13] - a[8]*a[5]*a[15] + a[8]*a[7]*a[13] + a[12]*a[5]*a[11] - a[12]*a[7]*a[9];
    r[12] = -a[4]*a[9]*a[14] + a[4]*a[10]*a[13] + a[8]*a[5]*a[14] - a[8]*a[6]*a[13] - a[12]*a[5]*a[10] + a[12]*a[6]*a[9];
    r[1] = -a[1]*a[10]*a[15] + a[1]*a[11]*a[14] + a[9]*a[2]*a[15] - a[9]*a[3]*a[14] - a[13]*a[2]*a[11] + a[13]*a[3]*a[10];
    r[5] = a[0]*a[10]*a[15] - a[0]*a[11]*a[14] - a[8]*a[2]*a[15] + a[8]*a[3]*a[14] + a[12]*a[2]*a[11] - a[12]*a[3]*a[10];
    r[9] = -a[0]*a[9]*a[15] + a[0]*a[11]*a[13] + a[8]*a[1]*a[15] - a[8]*a[3]*a[13] - a[12]*a[1]*a[11] + a[12]*a[3]*a[9];
    r[13] = a[0]*a[9]*a[14] - a[0]*a[10]*a[13] - a[8]*a[1]*a[14] + a[8]*a[2]*a[13] + a[12]*a[1]*a[10] - a[12]*a[2]*a[9];
    r[2] = a[1]*a[6]*a[15] - a[1]*a[7]*a[14] - a[5]*a[2]*a[15] + a[5]*a[3]*a[14] + a[13]*a[2]*a[7] - a[13]*a[3]*a[6];
    r[6] = -a[0]*a[6]*a[15] + a[0]*a[7]*a[14] + a[4]*a[2]*a[15] - a[4]*a[3]*a[14] - a[12]*a[2]*a[7] + a[12]*a[3]*a[6];
    r[10] = a[0]*a[5]*a[15] - a[0]*a[7]*a[13] - a[4]*a[1]*a[15] + a[4]*a[3]*a[13] + a[12]*a[1]*a[7] - a[12]*a[3]*a[5];
    r[14] = -a[0]*a[5]*a[14] + a[0]*a[6]*a[13] + a[4]*a[1]*a[14] - a[4]*a[2]*a[13] - a[12]*a[1]*a[6] + a[12]*a[2]*a[5];
    r[3] = -a[1]*a[6]*a[11] + a[1]*a[7]*a[10] + a[5]*a[2]*a[11] - a[5]*a[3]*a[10] - a[9]*a[2]*a[7] + a[9]*a[3]*a[6];
    r[7] = a[0]*a[6]*a[11] - a[0]*a[7]*a[10] - a[4]*a[2]*a[11] + a[4]*a[3]*a[10] + a[8]*a[2]*a[7] - a[8]*a[3]*a[6];
    r[11] = -a[0]*a[5]*a[11] + a[0]*a[7]*a[9] + a[4]*a[1]*a[11] - a[4]*a[3]*a[9] - a[8]*a[1]*a[7] + a[8]*a[3]*a[5];
    r[15] = a[0]*a[5]*a[10] - a[0]*a[6]*a[9] - a[4]*a[1]*a[10] + a[4]*a[2]*a[9] + a[8]*a[1]*a[6] - a[8]*a[2]*a[5];
    const det = a[0] * r[0] + a[1] * r[4] + a[2] * r[8] + a[3] * r[12];
    for (let i = 0; i < 16; ++i) r[i] /= det;
    return r;
  }

  // The gl backend's fixed state (SceneDraw::draw); WebGL has the last-vertex provoking
  // convention only, glint's.
  const clear = U.state.clear_color;
  function draw() {
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, W, H);
    gl.depthRange(0, 1);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.depthMask(true);
    gl.colorMask(true, true, true, true);
    gl.disable(gl.BLEND);
    gl.disable(gl.DITHER);
    gl.disable(gl.SCISSOR_TEST);
    gl.frontFace(gl.CCW);
    if (U.state.cull_face === "none") {
      gl.disable(gl.CULL_FACE);
    } else {
      gl.enable(gl.CULL_FACE);
      gl.cullFace(U.state.cull_face === "GL_FRONT" ? gl.FRONT : gl.BACK);
    }
    gl.vertexAttrib1f(2, 0);  // objects without mesh materials: material 0
    gl.vertexAttrib2f(4, 0, 0);  // meshes without texture coordinates: (0, 0)
    gl.vertexAttrib4f(5, 0, 0, 0, 1);  // meshes without tangents: no normal map
    gl.activeTexture(gl.TEXTURE0);
    gl.clearColor(clear[0], clear[1], clear[2], clear[3]);
    gl.clearDepth(1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (lightsUbo) gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, lightsUbo);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    draws.forEach(function (d) {
      gl.useProgram(programs[d.program].program);
      if (d.blend) gl.enable(gl.BLEND);
      else gl.disable(gl.BLEND);
      gl.depthMask(!d.blend);
      if (d.alphaCutoff !== null) gl.uniform1f(d.alphaCutoff, d.cutoff);
      d.uniforms.forEach(function (u, k) {
        if (u.location === null) return;
        const v = d.current[k];
        if (u.type === "mat4") gl.uniformMatrix4fv(u.location, false, v);
        else if (u.type === "mat3") gl.uniformMatrix3fv(u.location, false, v);
        else gl.uniform4fv(u.location, v);
      });
      if (d.materialsUbo) gl.bindBufferBase(gl.UNIFORM_BUFFER, 1, d.materialsUbo);
      if (d.color) gl.vertexAttrib4fv(3, d.color);
      gl.bindVertexArray(d.vao);
      if (!d.runs) {
        gl.drawElements(gl.TRIANGLES, d.count, gl.UNSIGNED_INT, 0);
        return;
      }
      d.runs.forEach(function (r) {
        gl.bindTexture(gl.TEXTURE_2D, r.texture);
        if (r.texture) {
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, r.min);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, r.mag);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, r.wrapS);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, r.wrapT);
        }
        gl.activeTexture(gl.TEXTURE1);
        gl.bindTexture(gl.TEXTURE_2D, r.emission);
        if (r.emission) {
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, r.emissionParams[0]);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, r.emissionParams[1]);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, r.emissionParams[2]);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, r.emissionParams[3]);
        }
        if (r.maps) {
          r.maps.forEach(function (m, k) {
            gl.activeTexture(gl.TEXTURE2 + k);
            gl.bindTexture(gl.TEXTURE_2D, m ? m.texture : null);
            if (!m) return;
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, m.params[0]);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, m.params[1]);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, m.params[2]);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, m.params[3]);
          });
          gl.uniform4fv(d.mapFlags, r.mapFlags);
          gl.uniform2fv(d.mapScales, r.mapScales);
        }
        gl.activeTexture(gl.TEXTURE0);
        if (d.emissionFactor !== null) gl.uniform3fv(d.emissionFactor, r.emissionFactor);
        gl.uniform1f(d.textureEnv, r.env);
        if (d.alphaCutoff !== null) gl.uniform1f(d.alphaCutoff, r.cutoff);
        gl.uniformMatrix4fv(d.textureMatrix, false, r.matrix);
        gl.drawElements(gl.TRIANGLES, r.count, gl.UNSIGNED_INT, r.first * 4);
      });
    });
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    gl.bindTexture(gl.TEXTURE_2D, null);
    gl.bindVertexArray(null);
    const error = gl.getError();
    if (error !== gl.NO_ERROR) fail("WebGL error 0x" + error.toString(16));
  }
  let pending = false;
  function redraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(function () { pending = false; updateUniforms(); draw(); });
  }

  let drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = {x: e.clientX, y: e.clientY};
    canvas.setPointerCapture(e.pointerId);
    canvas.style.cursor = "grabbing";
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    const limit = Math.PI / 2 - 1e-3;
    // As glint view: 0.5 degrees per pixel; right turns the scene right, down shows it from above.
    orbit.yaw += (e.clientX - drag.x) * Math.PI / 360;
    orbit.pitch = Math.max(-limit, Math.min(limit, orbit.pitch + (e.clientY - drag.y) * Math.PI / 360));
    drag = {x: e.clientX, y: e.clientY};
    redraw();
  });
  function endDrag() { drag = null; canvas.style.cursor = "grab"; }
  canvas.addEventListener("pointerup", endDrag);
  canvas.addEventListener("pointercancel", endDrag);
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    // As glint view: the distance (orthographic: the window) times 0.9 per notch (100 pixels) towards the scene.
    const notches = e.deltaMode === 1 ? e.deltaY / 3 : e.deltaMode === 2 ? e.deltaY * 10 : e.deltaY / 100;
    orbit.zoom = Math.max(1e-3, Math.min(1e3, orbit.zoom * Math.pow(0.9, -notches)));
    redraw();
  }, {passive: false});
  canvas.addEventListener("dblclick", function () { orbit.yaw = orbit.pitch = 0; orbit.zoom = 1; redraw(); });

  // The first frame, at once (the scene's camera: the exported values as they are).
  updateUniforms();
  draw();
  document.title += " (drawn)";
})();
</script>
</body>
</html>
)glint";

}  // namespace glint::gl
