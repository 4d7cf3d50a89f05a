// choreo preview player. Plays a dance (24 SMPL joints) in 3D on a Canvas 2D with its own
// perspective projection, depth sorting and shading, in sync with the embedded song.
// The renderer is hand-written on purpose: three.js (WebGL) was tried on 2026-12-24 and drew the
// same page, but in headless Chromium's software WebGL (SwiftShader) it took 20-43 ms a frame
// against 1.6-2.7 ms here and played a 5-minute dance at 15-21 fps on a busy machine (24-40 on a
// quieter one) where this page holds 60, so the browser test's 30 fps would pass or fail with the
// load; it also added 0.56 MB and a bundler to the build (docs/preview.md, "three.js instead of
// the hand-written renderer").
// Data (see docs/preview.md): #choreo-meta (JSON), #choreo-motion (base64: root positions as
// float32 metres, then every other joint relative to the root as int16 millimetres), #choreo-song
// (base64 audio, optional). URL: #t=SECONDS[&play][&speed=S][&yaw=DEG&pitch=DEG&dist=M];
// ?bench[=SECONDS] measures the frame rate and reports it in #bench and the title.
(function () {
  'use strict';

  const $ = (id) => document.getElementById(id);

  function fail(message) {
    const box = $('message');
    box.textContent = message;
    box.hidden = false;
    throw new Error(message);
  }

  function decodeBase64(text) {
    const binary = atob(text.replace(/\s+/g, ''));
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  // ---------------------------------------------------------------- data
  const meta = JSON.parse($('choreo-meta').textContent);
  const J = meta.joints;
  const N = meta.frames;
  const fps = meta.fps;
  const duration = N > 1 ? (N - 1) / fps : 0;
  const parents = meta.parents;
  const side = meta.side;  // -1 right, 0 centre, 1 left
  const floorY = meta.floor_y;

  const motionBytes = decodeBase64($('choreo-motion').textContent);
  const rootBytes = N * 3 * 4;
  const offsetBytes = N * (J - 1) * 3 * 2;
  if (motionBytes.length !== rootBytes + offsetBytes) {
    fail('choreo preview: motion data has ' + motionBytes.length + ' bytes, expected ' +
         (rootBytes + offsetBytes));
  }
  const roots = new Float32Array(motionBytes.buffer, 0, N * 3);
  const offsets = new Int16Array(motionBytes.buffer, rootBytes, N * (J - 1) * 3);

  // The camera target follows the root, smoothed over +-1 s so the view does not shake; a pure
  // function of the frame, so a seek always shows the same picture.
  const follow = new Float32Array(N * 2);
  (function smoothRoot() {
    const half = Math.max(1, Math.round(fps));
    const px = new Float64Array(N + 1);
    const pz = new Float64Array(N + 1);
    for (let f = 0; f < N; ++f) {
      px[f + 1] = px[f] + roots[3 * f];
      pz[f + 1] = pz[f] + roots[3 * f + 2];
    }
    for (let f = 0; f < N; ++f) {
      const a = Math.max(0, f - half);
      const b = Math.min(N, f + half + 1);
      follow[2 * f] = (px[b] - px[a]) / (b - a);
      follow[2 * f + 1] = (pz[b] - pz[a]) / (b - a);
    }
  })();
  let centreX = 0;
  let centreZ = 0;
  for (let f = 0; f < N; ++f) {
    centreX += roots[3 * f] / N;
    centreZ += roots[3 * f + 2] / N;
  }

  const beats = Float64Array.from(meta.beats || []);
  const segments = meta.segments || [];
  const segmentStarts = Float64Array.from(segments.map((s) => s.start_frame / fps));

  // ---------------------------------------------------------------- time and song
  const audio = new Audio();
  let songReady = false;
  let songFailed = false;
  const songText = $('choreo-song').textContent;
  if (meta.song && songText.length > 0) {
    const blob = new Blob([decodeBase64(songText)], {type: meta.song.mime});
    audio.preload = 'auto';
    audio.addEventListener('loadedmetadata', () => { songReady = true; markReady(); });
    audio.addEventListener('error', () => {
      songFailed = true;
      showMessage('the song could not be decoded by this browser; playing without sound');
      markReady();
    });
    audio.src = URL.createObjectURL(blob);
  }
  const hasSong = () => songReady && !songFailed;

  let time = 0;
  let playing = false;
  let speed = 1;
  let lastNow = performance.now();
  let audioClock = null;  // {media, now}: the last distinct audio.currentTime and when it was read
  let dirty = true;

  function clampTime(t) { return Math.min(Math.max(t, 0), duration); }

  // Audio drives the clock while it plays; between its (coarse) currentTime updates the clock
  // runs on performance.now() so the motion stays smooth.
  function audioTime(now) {
    const media = audio.currentTime;
    if (!audioClock || media !== audioClock.media) audioClock = {media: media, now: now};
    return audioClock.media + Math.min(0.25, (now - audioClock.now) / 1000 * speed);
  }

  function songCovers(t) { return hasSong() && t < audio.duration - 1e-3; }

  function play() {
    if (playing) return;
    if (time >= duration) time = 0;
    playing = true;
    lastNow = performance.now();
    if (songCovers(time)) {
      audio.currentTime = time;
      audio.playbackRate = speed;
      audioClock = null;
      const started = audio.play();
      if (started) {
        started.catch(() => {
          showMessage('the browser blocked the sound: press play to hear it');
          audio.pause();
        });
      }
    }
    $('play').innerHTML = '&#10074;&#10074;';
    dirty = true;
  }

  function pause() {
    playing = false;
    if (hasSong()) audio.pause();
    $('play').innerHTML = '&#9654;';
    dirty = true;
  }

  function seek(t) {
    time = clampTime(t);
    if (hasSong()) {
      audio.currentTime = Math.min(time, audio.duration || 0);
      audioClock = null;
      if (playing && !songCovers(time)) audio.pause();
      else if (playing && audio.paused) audio.play().catch(() => {});
    }
    render();
  }

  function setSpeed(s) {
    speed = s;
    if (hasSong()) audio.playbackRate = s;
    audioClock = null;
    $('speed').value = String(s);
  }

  function advance(now) {
    const dt = (now - lastNow) / 1000;
    lastNow = now;
    if (!playing) return;
    if (songCovers(time) && !audio.paused) {
      time = audioTime(now);
    } else {
      time += dt * speed;
    }
    if (time >= duration) {
      time = duration;
      pause();
    }
    dirty = true;
  }

  // ---------------------------------------------------------------- pose
  const pose = new Float64Array(J * 3);

  function poseAt(t) {
    const x = Math.min(Math.max(t * fps, 0), N - 1);
    const f0 = Math.floor(x);
    const f1 = Math.min(f0 + 1, N - 1);
    const w = x - f0;
    for (let k = 0; k < 3; ++k) pose[k] = roots[3 * f0 + k] * (1 - w) + roots[3 * f1 + k] * w;
    const o0 = f0 * (J - 1) * 3;
    const o1 = f1 * (J - 1) * 3;
    for (let i = 0; i < (J - 1) * 3; ++i) {
      pose[3 + i] = pose[i % 3] + 0.001 * (offsets[o0 + i] * (1 - w) + offsets[o1 + i] * w);
    }
    return f0 + (w >= 0.5 && f1 > f0 ? 1 : 0);
  }

  // ---------------------------------------------------------------- camera
  const canvas = $('view');
  const ctx = canvas.getContext('2d', {alpha: false});  // opaque: cheaper to composite
  const kFov = 40 * Math.PI / 180;
  const camera = {yaw: 0, pitch: 0.28, dist: 4.2, tx: 0, ty: 0, tz: 0};
  let followOn = true;
  const view = {ex: 0, ey: 0, ez: 0, r: [1, 0, 0], u: [0, 1, 0], f: [0, 0, 1], focal: 1, cx: 0, cy: 0};
  let width = 1;
  let height = 1;
  let scale = 1;

  // Default view: in front of the dancer's first pose, turned 25 degrees to show depth.
  function defaultYaw() {
    const lhip = meta.left_hip;
    const rhip = meta.right_hip;
    const hx = offsets[3 * (lhip - 1)] - offsets[3 * (rhip - 1)];
    const hz = offsets[3 * (lhip - 1) + 2] - offsets[3 * (rhip - 1) + 2];
    // forward = (lhip - rhip) x up = (-hz, 0, hx)
    return Math.atan2(-hz, hx) + 25 * Math.PI / 180;
  }
  function resetCamera() {
    camera.yaw = defaultYaw();
    camera.pitch = 0.28;
    camera.dist = 4.2;
    dirty = true;
  }
  resetCamera();

  function updateView(frame) {
    if (followOn) {
      camera.tx = follow[2 * frame];
      camera.tz = follow[2 * frame + 1];
    } else {
      camera.tx = centreX;
      camera.tz = centreZ;
    }
    camera.ty = floorY + 0.9;
    const cp = Math.cos(camera.pitch);
    view.ex = camera.tx + camera.dist * cp * Math.sin(camera.yaw);
    view.ey = camera.ty + camera.dist * Math.sin(camera.pitch);
    view.ez = camera.tz + camera.dist * cp * Math.cos(camera.yaw);
    const f = normalize([camera.tx - view.ex, camera.ty - view.ey, camera.tz - view.ez]);
    const r = normalize(cross(f, [0, 1, 0]));
    const u = cross(r, f);
    view.f = f;
    view.r = r;
    view.u = u;
    view.focal = (height / 2) / Math.tan(kFov / 2);
    view.cx = width / 2;
    view.cy = height / 2;
  }

  function normalize(v) {
    const n = Math.hypot(v[0], v[1], v[2]) || 1;
    return [v[0] / n, v[1] / n, v[2] / n];
  }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }

  // World point to camera space: x right, y up, z depth along the view direction.
  function toCamera(x, y, z, out) {
    const dx = x - view.ex;
    const dy = y - view.ey;
    const dz = z - view.ez;
    out[0] = dx * view.r[0] + dy * view.r[1] + dz * view.r[2];
    out[1] = dx * view.u[0] + dy * view.u[1] + dz * view.u[2];
    out[2] = dx * view.f[0] + dy * view.f[1] + dz * view.f[2];
    return out;
  }
  const kNear = 0.05;
  function screenX(c) { return view.cx + c[0] * view.focal / c[2]; }
  function screenY(c) { return view.cy - c[1] * view.focal / c[2]; }

  // ---------------------------------------------------------------- drawing
  const kColours = {
    '-1': [245, 166, 35],   // right side: orange
    '0': [216, 221, 230],   // spine and head: light grey
    '1': [74, 144, 226],    // left side: blue
  };
  // Key light from the upper left, in camera space (fixed to the viewer so the figure always
  // reads well as the user orbits), with a little fill light.
  const kLight = normalize([-0.45, 0.65, -0.6]);
  const kHalf = normalize([kLight[0], kLight[1], kLight[2] - 1]);
  const kAmbient = 0.32;
  const kDiffuse = 0.78;

  function boneRadius(child) {
    const name = meta.names[child];
    if (/hand|toes|wrist/.test(name)) return 0.022;
    if (/elbow|shoulder/.test(name)) return 0.032;
    if (/head|neck/.test(name)) return 0.035;
    return 0.045;
  }
  const radii = Array.from({length: J}, (_, j) => boneRadius(j));

  function shade(base, nx, ny, nz) {
    const diffuse = Math.max(0, nx * kLight[0] + ny * kLight[1] + nz * kLight[2]);
    const spec = Math.pow(Math.max(0, nx * kHalf[0] + ny * kHalf[1] + nz * kHalf[2]), 28) * 0.55;
    const k = kAmbient + kDiffuse * diffuse;
    const r = Math.min(255, base[0] * k + 255 * spec);
    const g = Math.min(255, base[1] * k + 255 * spec);
    const b = Math.min(255, base[2] * k + 255 * spec);
    return 'rgb(' + (r | 0) + ',' + (g | 0) + ',' + (b | 0) + ')';
  }

  const cam = Array.from({length: J}, () => new Float64Array(3));
  const prims = [];
  for (let j = 0; j < J; ++j) prims.push({kind: 0, j: j, depth: 0});  // joints
  for (let j = 1; j < J; ++j) prims.push({kind: 1, j: j, depth: 0});  // bone parent(j) -> j
  const headPrim = {kind: 2, j: meta.head, depth: 0};
  prims.push(headPrim);
  const headCam = new Float64Array(3);

  function drawBone(j) {
    const a = cam[parents[j]];
    const b = cam[j];
    if (a[2] < kNear || b[2] < kNear) return;
    const ax = screenX(a), ay = screenY(a), bx = screenX(b), by = screenY(b);
    const zMid = (a[2] + b[2]) / 2;
    const w = 2 * radii[j] * view.focal / zMid;
    // Across the cylinder the normal sweeps from one silhouette edge (s = -1) through the side
    // facing the viewer (s = 0) to the other (s = 1); shade five samples into a gradient.
    let px = -(by - ay), py = bx - ax;
    const pl = Math.hypot(px, py);
    if (pl < 1e-6) { px = 1; py = 0; } else { px /= pl; py /= pl; }
    const d = normalize([b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
    let s3 = [px, -py, 0];
    const sd = s3[0] * d[0] + s3[1] * d[1];
    s3 = normalize([s3[0] - sd * d[0], s3[1] - sd * d[1], -sd * d[2]]);
    const m = normalize([-(a[0] + b[0]), -(a[1] + b[1]), -(a[2] + b[2])]);  // towards the eye
    const md = m[0] * d[0] + m[1] * d[1] + m[2] * d[2];
    let front = [m[0] - md * d[0], m[1] - md * d[1], m[2] - md * d[2]];
    const fs = front[0] * s3[0] + front[1] * s3[1] + front[2] * s3[2];
    front = normalize([front[0] - fs * s3[0], front[1] - fs * s3[1], front[2] - fs * s3[2]]);
    const mx = (ax + bx) / 2, my = (ay + by) / 2;
    const g = ctx.createLinearGradient(mx - px * w / 2, my - py * w / 2, mx + px * w / 2, my + py * w / 2);
    const base = kColours[side[j]];
    for (let i = 0; i <= 4; ++i) {
      const s = -1 + i / 2;
      const c = Math.sqrt(Math.max(0, 1 - s * s));
      g.addColorStop(i / 4, shade(base, s * s3[0] + c * front[0], s * s3[1] + c * front[1],
                                  s * s3[2] + c * front[2]));
    }
    ctx.strokeStyle = g;
    ctx.lineWidth = w;
    ctx.beginPath();
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
  }

  function drawSphere(c, radius, base) {
    if (c[2] < kNear) return;
    const x = screenX(c), y = screenY(c);
    const r = radius * view.focal / c[2];
    const g = ctx.createRadialGradient(x + kLight[0] * r * 0.45, y - kLight[1] * r * 0.45, r * 0.1,
                                       x, y, r);
    g.addColorStop(0, shade(base, kHalf[0], kHalf[1], -Math.abs(kHalf[2])));
    g.addColorStop(0.55, shade(base, kLight[0] * 0.6, kLight[1] * 0.6, -0.55));
    g.addColorStop(1, shade(base, -kLight[0], -kLight[1], -0.1));
    ctx.fillStyle = g;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fill();
  }

  let skyGradient = null;
  function drawBackground() {
    if (!skyGradient) {
      skyGradient = ctx.createLinearGradient(0, 0, 0, height);
      skyGradient.addColorStop(0, '#232b3a');
      skyGradient.addColorStop(1, '#0c0f15');
    }
    ctx.fillStyle = skyGradient;
    ctx.fillRect(0, 0, width, height);
  }

  // Clips the segment (a, b) in camera space to z >= kNear; returns false if nothing is left.
  const clipA = new Float64Array(3);
  const clipB = new Float64Array(3);
  function clipSegment(a, b) {
    if (a[2] < kNear && b[2] < kNear) return false;
    clipA.set(a);
    clipB.set(b);
    if (a[2] < kNear) lerpTo(clipA, a, b, (kNear - a[2]) / (b[2] - a[2]));
    if (b[2] < kNear) lerpTo(clipB, b, a, (kNear - b[2]) / (a[2] - b[2]));
    return true;
  }
  function lerpTo(out, from, to, w) {
    for (let k = 0; k < 3; ++k) out[k] = from[k] + (to[k] - from[k]) * w;
  }

  const kTile = 0.5;
  const kFloorHalf = 6;  // metres of floor around the target
  const tmpA = new Float64Array(3);
  const tmpB = new Float64Array(3);
  function drawFloor(beatPulse) {
    const gx = Math.round(camera.tx / kTile) * kTile;
    const gz = Math.round(camera.tz / kTile) * kTile;
    // The floor itself: one clipped polygon.
    const corners = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(
      ([sx, sz]) => toCamera(gx + sx * kFloorHalf, floorY, gz + sz * kFloorHalf, new Float64Array(3)));
    const poly = [];
    for (let i = 0; i < 4; ++i) {
      const a = corners[i], b = corners[(i + 1) % 4];
      if (a[2] >= kNear) poly.push(a);
      if ((a[2] >= kNear) !== (b[2] >= kNear)) {
        const p = new Float64Array(3);
        lerpTo(p, a, b, (kNear - a[2]) / (b[2] - a[2]));
        poly.push(p);
      }
    }
    if (poly.length >= 3) {
      ctx.fillStyle = '#1f2531';
      ctx.beginPath();
      ctx.moveTo(screenX(poly[0]), screenY(poly[0]));
      for (let i = 1; i < poly.length; ++i) ctx.lineTo(screenX(poly[i]), screenY(poly[i]));
      ctx.closePath();
      ctx.fill();
    }
    // Grid lines, fading with distance from the dancer: one stroke per ring of lines at the
    // same distance (+i and -i on both axes).
    ctx.lineWidth = 1;
    const lines = Math.round(kFloorHalf / kTile);
    for (let ring = 0; ring <= lines; ++ring) {
      const alpha = 0.55 * (1 - ring / (lines + 1));
      ctx.strokeStyle = 'rgba(110,124,150,' + alpha.toFixed(3) + ')';
      ctx.beginPath();
      for (const i of ring === 0 ? [0] : [-ring, ring]) {
        for (let axis = 0; axis < 2; ++axis) {
          if (axis === 0) {
            toCamera(gx + i * kTile, floorY, gz - kFloorHalf, tmpA);
            toCamera(gx + i * kTile, floorY, gz + kFloorHalf, tmpB);
          } else {
            toCamera(gx - kFloorHalf, floorY, gz + i * kTile, tmpA);
            toCamera(gx + kFloorHalf, floorY, gz + i * kTile, tmpB);
          }
          if (clipSegment(tmpA, tmpB)) {
            ctx.moveTo(screenX(clipA), screenY(clipA));
            ctx.lineTo(screenX(clipB), screenY(clipB));
          }
        }
      }
      ctx.stroke();
    }
    // A ring under the dancer that pulses on the beat.
    if (beatPulse > 0.02) {
      ctx.strokeStyle = 'rgba(255,209,102,' + (0.6 * beatPulse).toFixed(3) + ')';
      ctx.lineWidth = 2;
      ctx.beginPath();
      const radius = 0.55 + 0.25 * (1 - beatPulse);
      for (let i = 0; i <= 48; ++i) {
        const a = i / 48 * 2 * Math.PI;
        toCamera(pose[0] + radius * Math.cos(a), floorY, pose[2] + radius * Math.sin(a), tmpA);
        if (tmpA[2] < kNear) continue;
        if (i === 0) ctx.moveTo(screenX(tmpA), screenY(tmpA));
        else ctx.lineTo(screenX(tmpA), screenY(tmpA));
      }
      ctx.stroke();
    }
  }

  // Shadow: every bone projected straight down onto the floor, one stroke so overlaps do not
  // darken twice.
  function drawShadow() {
    toCamera(pose[0], floorY, pose[2], tmpA);
    if (tmpA[2] < kNear) return;
    ctx.strokeStyle = 'rgba(0,0,0,0.35)';
    ctx.lineCap = 'round';
    ctx.lineWidth = 0.09 * view.focal / tmpA[2];
    ctx.beginPath();
    for (let j = 1; j < J; ++j) {
      const p = parents[j];
      toCamera(pose[3 * p], floorY, pose[3 * p + 2], tmpA);
      toCamera(pose[3 * j], floorY, pose[3 * j + 2], tmpB);
      if (!clipSegment(tmpA, tmpB)) continue;
      ctx.moveTo(screenX(clipA), screenY(clipA));
      ctx.lineTo(screenX(clipB), screenY(clipB));
    }
    ctx.stroke();
  }

  function drawFigure() {
    for (let j = 0; j < J; ++j) toCamera(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2], cam[j]);
    // The head: a sphere above the head joint, along the neck -> head direction.
    const h = meta.head, n = parents[meta.head];
    const dx = pose[3 * h] - pose[3 * n], dy = pose[3 * h + 1] - pose[3 * n + 1],
          dz = pose[3 * h + 2] - pose[3 * n + 2];
    const dl = Math.hypot(dx, dy, dz) || 1;
    toCamera(pose[3 * h] + 0.09 * dx / dl, pose[3 * h + 1] + 0.09 * dy / dl,
             pose[3 * h + 2] + 0.09 * dz / dl, headCam);
    for (const p of prims) {
      if (p.kind === 0) p.depth = cam[p.j][2];
      else if (p.kind === 1) p.depth = (cam[p.j][2] + cam[parents[p.j]][2]) / 2;
      else p.depth = headCam[2];
    }
    prims.sort((a, b) => b.depth - a.depth);  // painter's algorithm: far to near
    ctx.lineCap = 'round';
    for (const p of prims) {
      if (p.kind === 1) drawBone(p.j);
      else if (p.kind === 0) drawSphere(cam[p.j], radii[p.j] * 1.2, kColours[side[p.j]]);
      else drawSphere(headCam, 0.1, kColours[0]);
    }
  }

  // ---------------------------------------------------------------- timeline
  const timeline = $('timeline');
  const tctx = timeline.getContext('2d');
  let timelineLayer = null;
  const kTrackColours = new Map();
  function trackColour(track) {
    if (!kTrackColours.has(track)) {
      let h = 0;
      for (let i = 0; i < track.length; ++i) h = (h * 31 + track.charCodeAt(i)) >>> 0;
      kTrackColours.set(track, 'hsl(' + (h % 360) + ',35%,32%)');
    }
    return kTrackColours.get(track);
  }
  function timelineX(t, w) { return duration > 0 ? 8 + (w - 16) * t / duration : 8; }

  function buildTimelineLayer() {
    const w = timeline.width, h = timeline.height;
    const layer = document.createElement('canvas');
    layer.width = w;
    layer.height = h;
    const c = layer.getContext('2d');
    c.fillStyle = '#161b24';
    c.fillRect(0, 0, w, h);
    c.fillStyle = '#283041';
    c.fillRect(8, h * 0.3, w - 16, h * 0.4);
    for (let i = 0; i < segments.length; ++i) {  // segments coloured by source track
      const s = segments[i];
      const x0 = timelineX(s.start_frame / fps, w), x1 = timelineX(s.end_frame / fps, w);
      c.fillStyle = trackColour(String(s.track));
      c.fillRect(x0, h * 0.3, Math.max(1, x1 - x0), h * 0.4);
    }
    c.fillStyle = 'rgba(255,209,102,0.75)';  // beats
    for (const b of beats) c.fillRect(Math.round(timelineX(b, w)), h * 0.22, Math.max(1, scale), h * 0.56);
    c.fillStyle = '#ff6b6b';  // seams
    for (const s of segments) {
      if (!s.seam) continue;
      const x = Math.round(timelineX(s.start_frame / fps, w));
      c.fillRect(x - scale, 0, 2 * scale, h);
    }
    timelineLayer = layer;
  }

  function drawTimeline() {
    const w = timeline.width, h = timeline.height;
    if (!timelineLayer) buildTimelineLayer();
    tctx.drawImage(timelineLayer, 0, 0);
    const x = timelineX(time, w);
    tctx.fillStyle = 'rgba(255,255,255,0.18)';
    tctx.fillRect(8, h * 0.3, x - 8, h * 0.4);
    tctx.fillStyle = '#ffffff';
    tctx.fillRect(x - scale, 0, 2 * scale, h);
  }

  // ---------------------------------------------------------------- text
  function formatTime(t) {
    const m = Math.floor(t / 60);
    const s = t - 60 * m;
    return m + ':' + (s < 10 ? '0' : '') + s.toFixed(2);
  }
  // The last index i with values[i] <= x, or -1.
  function lastAtOrBefore(values, x) {
    let lo = 0, hi = values.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (values[mid] <= x) lo = mid + 1; else hi = mid;
    }
    return lo - 1;
  }

  let shownSegment = -2;
  function updateText(frame) {
    $('time').textContent = formatTime(time) + ' / ' + formatTime(duration);
    $('frame').textContent = 'frame ' + frame + ' / ' + (N - 1);
    if (segments.length > 0) {
      const i = lastAtOrBefore(segmentStarts, time + 0.5 / fps);
      if (i !== shownSegment) {
        shownSegment = i;
        const box = $('segment');
        box.hidden = false;
        box.textContent = '';
        if (i < 0) {
          box.textContent = 'before the first beat';
        } else {
          const s = segments[i];
          const lines = ['segment ' + (i + 1) + ' / ' + segments.length + ': ' + s.track,
            'source frames ' + s.source_first_frame + '\u2013' + s.source_last_frame +
            (s.stretch ? ', stretch ' + Number(s.stretch).toFixed(2) + '\u00d7' : '')];
          box.appendChild(document.createTextNode(lines.join('\n')));
          if (s.seam) {
            const seam = document.createElement('div');
            seam.className = 'seam';
            seam.textContent = s.transition ? 'seam: entered through a blended transition'
                                            : 'seam: entered by a jump in the source';
            box.appendChild(seam);
          }
        }
      }
    }
  }

  // ---------------------------------------------------------------- frame
  let lastRenderMs = 0;
  function beatPulseAt(t) {
    const i = lastAtOrBefore(beats, t);
    return i < 0 ? 0 : Math.exp(-(t - beats[i]) / 0.12);
  }

  function render() {
    const start = performance.now();
    const frame = poseAt(time);
    updateView(frame);
    const pulse = beatPulseAt(time);
    drawBackground();
    drawFloor(pulse);
    drawShadow();
    drawFigure();
    drawTimeline();
    updateText(frame);
    $('beat-dot').style.opacity = (0.15 + 0.85 * pulse).toFixed(3);
    dirty = false;
    lastRenderMs = performance.now() - start;
    return frame;
  }

  function resize() {
    scale = Math.min(2, window.devicePixelRatio || 1);
    const rect = canvas.getBoundingClientRect();
    width = Math.max(1, Math.round(rect.width * scale));
    height = Math.max(1, Math.round(rect.height * scale));
    canvas.width = width;
    canvas.height = height;
    const trect = timeline.getBoundingClientRect();
    timeline.width = Math.max(1, Math.round(trect.width * scale));
    timeline.height = Math.max(1, Math.round(trect.height * scale));
    skyGradient = null;
    timelineLayer = null;
    dirty = true;
  }

  const frameListeners = [];
  function tick(now) {
    advance(now);
    if (dirty) render();
    for (const listener of frameListeners.slice()) listener(now);
    requestAnimationFrame(tick);
  }

  // ---------------------------------------------------------------- input
  const pointers = new Map();
  let pinch = 0;
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    canvas.classList.add('dragging');
    if (pointers.size === 2) pinch = pinchDistance();
  });
  canvas.addEventListener('pointermove', (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    if (pointers.size === 1) {
      camera.yaw -= (e.clientX - last.x) * 0.008;
      camera.pitch = Math.min(1.45, Math.max(0.03, camera.pitch + (e.clientY - last.y) * 0.006));
    }
    last.x = e.clientX;
    last.y = e.clientY;
    if (pointers.size === 2) {
      const d = pinchDistance();
      if (pinch > 0 && d > 0) zoom(pinch / d);
      pinch = d;
    }
    dirty = true;
  });
  function endPointer(e) {
    pointers.delete(e.pointerId);
    if (pointers.size === 0) canvas.classList.remove('dragging');
    pinch = pointers.size === 2 ? pinchDistance() : 0;
  }
  canvas.addEventListener('pointerup', endPointer);
  canvas.addEventListener('pointercancel', endPointer);
  function pinchDistance() {
    const [a, b] = Array.from(pointers.values());
    return Math.hypot(a.x - b.x, a.y - b.y);
  }
  function zoom(factor) {
    camera.dist = Math.min(25, Math.max(1.2, camera.dist * factor));
    dirty = true;
  }
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(Math.exp(e.deltaY * 0.0012));
  }, {passive: false});
  canvas.addEventListener('dblclick', resetCamera);

  let scrubbing = false;
  function scrubTo(e) {
    const rect = timeline.getBoundingClientRect();
    const x = (e.clientX - rect.left) * scale;
    seek((x - 8) / Math.max(1, timeline.width - 16) * duration);
  }
  timeline.addEventListener('pointerdown', (e) => {
    scrubbing = true;
    timeline.setPointerCapture(e.pointerId);
    scrubTo(e);
  });
  timeline.addEventListener('pointermove', (e) => { if (scrubbing) scrubTo(e); });
  timeline.addEventListener('pointerup', () => { scrubbing = false; });
  timeline.addEventListener('pointercancel', () => { scrubbing = false; });

  $('play').addEventListener('click', () => (playing ? pause() : play()));
  $('speed').addEventListener('change', (e) => setSpeed(Number(e.target.value)));
  $('follow').addEventListener('change', (e) => { followOn = e.target.checked; dirty = true; });
  $('reset').addEventListener('click', resetCamera);
  function stepBeat(direction) {
    if (beats.length === 0) return seek(time + 2 * direction);
    const i = lastAtOrBefore(beats, time + (direction > 0 ? 1e-3 : -1e-3));
    const target = direction > 0 ? beats[Math.min(beats.length - 1, i + 1)] : beats[Math.max(0, i)];
    seek(target === undefined ? time : target);
  }
  window.addEventListener('keydown', (e) => {
    // Form controls keep their own keys (space on a focused button already clicks it).
    if (e.target instanceof HTMLSelectElement || e.target instanceof HTMLInputElement ||
        (e.target instanceof HTMLButtonElement && (e.key === ' ' || e.key === 'Enter'))) return;
    if (e.key === ' ') { e.preventDefault(); playing ? pause() : play(); }
    else if (e.key === 'ArrowRight') stepBeat(1);
    else if (e.key === 'ArrowLeft') stepBeat(-1);
    else if (e.key === 'Home') seek(0);
    else if (e.key === 'End') seek(duration);
  });
  window.addEventListener('resize', resize);

  // #t=12.5&play&speed=0.5&yaw=30&pitch=15&dist=5
  function applyHash() {
    const params = new URLSearchParams(location.hash.replace(/^#/, ''));
    if (params.has('speed')) setSpeed(Number(params.get('speed')) || 1);
    if (params.has('yaw')) camera.yaw = Number(params.get('yaw')) * Math.PI / 180;
    if (params.has('pitch')) camera.pitch = Number(params.get('pitch')) * Math.PI / 180;
    if (params.has('dist')) camera.dist = Number(params.get('dist')) || camera.dist;
    if (params.has('t')) seek(Number(params.get('t')) || 0);
    if (params.has('play')) play();
    dirty = true;
  }
  window.addEventListener('hashchange', () => { applyHash(); render(); });

  function showMessage(text) {
    const box = $('message');
    box.textContent = text;
    box.hidden = false;
    setTimeout(() => { box.hidden = true; }, 4000);
  }

  // ---------------------------------------------------------------- bench
  // ?bench=SECONDS: a second after loading, plays from the start for that long counting the frames
  // the browser presents, then renders 200 seeks spread over the dance to time drawing and raster
  // alone; reports JSON in #bench and the title.
  function runBench(seconds) {
    setSpeed(1);
    seek(0);
    play();
    const stamps = [];
    const renderMs = [];
    const listener = (now) => {
      stamps.push(now);
      renderMs.push(lastRenderMs);
      if (now - stamps[0] < seconds * 1000) return;
      frameListeners.splice(frameListeners.indexOf(listener), 1);
      pause();
      const playedTo = time;
      // Reading a pixel back makes the canvas rasterise now, so this times drawing and raster.
      const seekMs = [];
      for (let i = 0; i < 200; ++i) {
        const t0 = performance.now();
        seek(duration * ((i * 0.618034) % 1));
        ctx.getImageData(0, 0, 1, 1);
        seekMs.push(performance.now() - t0);
      }
      seekMs.sort((a, b) => a - b);
      renderMs.sort((a, b) => a - b);
      const elapsed = (stamps[stamps.length - 1] - stamps[0]) / 1000;
      const result = {
        fps: (stamps.length - 1) / elapsed,
        frames_presented: stamps.length,
        seconds: elapsed,
        played_to: playedTo,
        render_ms_median: renderMs[renderMs.length >> 1],
        render_ms_p95: renderMs[Math.floor(renderMs.length * 0.95)],
        seek_render_ms_median: seekMs[seekMs.length >> 1],
        seek_render_ms_max: seekMs[seekMs.length - 1],
        dance_frames: N,
        dance_seconds: duration,
        song: hasSong(),
        canvas: [width, height],
      };
      const box = $('bench');
      box.textContent = JSON.stringify(result);
      box.hidden = false;
      document.title = 'bench fps=' + result.fps.toFixed(1);
      document.documentElement.dataset.bench = 'done';
    };
    frameListeners.push(listener);
  }

  // ---------------------------------------------------------------- start
  let readyParts = meta.song && songText.length > 0 ? 2 : 1;
  function markReady() {
    if (--readyParts > 0) return;
    applyHash();
    render();
    document.documentElement.dataset.ready = '1';
    const bench = new URLSearchParams(location.search).get('bench');
    // Let the page settle (garbage from decoding the data, compilation) before measuring.
    if (bench !== null) setTimeout(() => runBench(Number(bench) || 5), 1000);
  }

  const legend = $('legend');
  legend.innerHTML = '<i style="background:#4a90e2"></i>left<i style="background:#f5a623"></i>right' +
      (beats.length ? '<i style="background:#ffd166"></i>beat' : '') +
      (segments.some((s) => s.seam) ? '<i style="background:#ff6b6b"></i>seam' : '');

  window.choreo = {
    seek: seek, play: play, pause: pause, setSpeed: setSpeed,
    state: () => ({time: time, frame: poseAt(time), playing: playing, speed: speed,
                   duration: duration, song: hasSong(), segment: shownSegment,
                   song_time: hasSong() ? audio.currentTime : null,
                   song_paused: hasSong() ? audio.paused : null,
                   song_ready_state: audio.readyState,
                   camera: Object.assign({}, camera)}),
  };

  resize();
  markReady();
  requestAnimationFrame(tick);
})();
