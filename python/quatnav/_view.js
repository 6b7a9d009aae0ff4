// quatnav view: replays the recorded attitude. Plotly draws everything; this script
// only moves the body and the plots' cursors, and wires the controls.
(function () {
  "use strict";
  const spec = JSON.parse(document.getElementById("quatnav-data").textContent);
  const float64 = (text) => {
    const bytes = atob(text);
    const out = new Uint8Array(bytes.length);
    for (let i = 0; i < bytes.length; i++) out[i] = bytes.charCodeAt(i);
    return new Float64Array(out.buffer);
  };
  const t = float64(spec.t);
  // per sample, its body axes x, y, z in NED (quatnav.to_ref(q, eye(3))), row by row
  const axes = float64(spec.axes);
  const columns = spec.columns.map(float64);
  const n = t.length;
  const scene = document.getElementById("scene");
  const plots = document.getElementById("plots");
  const slider = document.getElementById("slider");
  const button = document.getElementById("play");
  const readout = document.getElementById("readout");

  spec.plots.data.forEach((trace, c) => {
    trace.x = t;
    trace.y = columns[c];
  });
  Plotly.newPlot(scene, spec.scene.data, spec.scene.layout, spec.config);
  Plotly.newPlot(plots, spec.plots.data, spec.plots.layout, spec.config);

  let time = t[0];
  let sample = -1;
  let speed = 1;
  let playing = false;
  let last = null;

  // the cursors: lines over the plots, placed from each subplot's x range and area
  // (a plotly shape would redraw every plotted sample at each move)
  const cursors = spec.subplots.map(([subplot, axis]) => {
    const line = document.createElement("div");
    line.className = "cursor";
    document.body.appendChild(line);
    return { line, subplot, axis };
  });

  function drawCursors() {
    for (const c of cursors) {
      const box = plots.querySelector(`.nsewdrag[data-subplot="${c.subplot}"]`).getBoundingClientRect();
      const [lo, hi] = plots.layout[c.axis].range;
      const x = box.left + ((time - lo) / (hi - lo)) * box.width;
      c.line.style.display = x >= box.left && x <= box.right ? "block" : "none";
      c.line.style.left = `${x + window.scrollX}px`;
      c.line.style.top = `${box.top + window.scrollY}px`;
      c.line.style.height = `${box.height}px`;
    }
  }

  // the time a cursor marks, read back from where it is drawn
  function cursorTime(c) {
    const box = plots.querySelector(`.nsewdrag[data-subplot="${c.subplot}"]`).getBoundingClientRect();
    const [lo, hi] = plots.layout[c.axis].range;
    const x = parseFloat(c.line.style.left) - window.scrollX;
    return lo + ((x - box.left) / box.width) * (hi - lo);
  }

  // the last sample at or before `at` (the first sample before the first time)
  function sampleAt(at) {
    let lo = 0;
    let hi = n - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (t[mid] <= at) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  // a body point p is drawn at p[0] x + p[1] y + p[2] z, its body axes in NED
  function place(k) {
    const a = axes.subarray(9 * k, 9 * k + 9);
    const update = { x: [], y: [], z: [] };
    for (const part of spec.body) {
      const ned = [[], [], []];
      for (const p of part.points) {
        for (let j = 0; j < 3; j++) ned[j].push(p[0] * a[j] + p[1] * a[3 + j] + p[2] * a[6 + j]);
      }
      update.x.push(ned[0]);
      update.y.push(ned[1]);
      update.z.push(ned[2]);
    }
    Plotly.restyle(scene, update, spec.body.map((part) => part.trace));
  }

  function seek(at) {
    time = Math.min(Math.max(Number(at), t[0]), t[n - 1]);
    const k = sampleAt(time);
    if (k !== sample) {
      sample = k;
      place(k);
    }
    drawCursors();
    slider.value = time;
    readout.textContent =
      `t ${time.toFixed(3)} s  ` +
      spec.names.map((name, c) => `${name} ${columns[c][k].toFixed(2)}${spec.units[c]}`).join("  ");
  }

  function frame(now) {
    if (!playing) return;
    if (last !== null) {
      const next = time + ((now - last) / 1000) * speed;
      seek(next);
      if (next >= t[n - 1]) {
        pause();
        return;
      }
    }
    last = now;
    requestAnimationFrame(frame);
  }

  function play() {
    if (playing) return;
    if (time >= t[n - 1]) seek(t[0]);
    playing = true;
    last = null;
    button.textContent = "pause";
    requestAnimationFrame(frame);
  }

  function pause() {
    playing = false;
    button.textContent = "play";
  }

  slider.min = t[0];
  slider.max = t[n - 1];
  slider.addEventListener("input", () => seek(slider.value));
  button.addEventListener("click", () => (playing ? pause() : play()));
  document.getElementById("speed").addEventListener("change", (e) => {
    speed = Number(e.target.value);
  });
  plots.on("plotly_click", (e) => seek(e.points[0].x));
  plots.on("plotly_afterplot", drawCursors); // after a zoom, a pan or a resize
  seek(t[0]);

  // for scripts and tests: the replay's time and sample, and the body as drawn
  window.quatnavView = {
    seek,
    play,
    pause,
    speed: (x) => {
      speed = Number(x);
    },
    state: () => ({
      time,
      sample,
      playing,
      cursors: cursors.map(cursorTime),
      body: spec.body.map((part) => {
        const d = scene.data[part.trace];
        return { points: part.points, x: Array.from(d.x), y: Array.from(d.y), z: Array.from(d.z) };
      }),
    }),
  };
})();
