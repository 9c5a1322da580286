// swarm-dvf dashboard: polls /api/state (robots, new series rows) and /api/map (on a new map version)
// and draws the swarm like the run directory's snapshots (docs/dashboard.md).
"use strict";

const pollMs = 100;        // up to 10 updates a second
const series = [];         // [tick, coverage, entropy_normalized, converged, alive, loss]
let map = null;            // {version, width, height, runs, boundary}
let mapImage = null;       // the area drawn once per version
let lastTick = -1;
let updates = [];          // times of the last second's updates

function drawMapImage() {
  const image = document.createElement("canvas");
  image.width = map.width;
  image.height = map.height;
  const context = image.getContext("2d");
  const pixels = context.createImageData(map.width, map.height);
  const maxLevel = Math.max(1, ...map.runs.map(r => r[0]));
  let cell = 0;
  for (const [level, count] of map.runs) {
    const grey = level === 0 ? 58 : (maxLevel <= 1 ? 240 : 240 - 70 * (level - 1) / (maxLevel - 1));
    for (let k = 0; k < count; ++k, ++cell) {
      pixels.data.set([grey, grey, grey, 255], 4 * cell);
    }
  }
  context.putImageData(pixels, 0, 0);
  mapImage = image;
}

function drawSwarm(state) {
  const canvas = document.getElementById("map");
  const context = canvas.getContext("2d");
  context.fillStyle = "#3a3a3a";
  context.fillRect(0, 0, canvas.width, canvas.height);
  if (!map || !mapImage) return;
  const scale = Math.min(canvas.width / map.width, canvas.height / map.height);
  context.imageSmoothingEnabled = false;
  context.drawImage(mapImage, 0, 0, map.width * scale, map.height * scale);
  context.fillStyle = "rgb(242,140,26)";
  for (const [x, y] of map.boundary) {
    context.fillRect(x * scale - 1, y * scale - 1, 2, 2);
  }
  context.fillStyle = "rgba(38,90,230,0.13)";
  for (const [, x, y, flags] of state.robots) {
    if (flags & 1) {
      context.beginPath();
      context.arc(x * scale, y * scale, state.r_cov * scale, 0, 2 * Math.PI);
      context.fill();
    }
  }
  const dot = Math.max(2, 0.8 * scale);
  context.font = Math.max(9, 1.4 * scale) + "px sans-serif";
  for (const [id, x, y, flags] of state.robots) {
    const px = x * scale, py = y * scale;
    if (!(flags & 1)) {
      context.strokeStyle = "rgb(217,26,26)";
      context.lineWidth = 2;
      context.beginPath();
      context.moveTo(px - dot, py - dot); context.lineTo(px + dot, py + dot);
      context.moveTo(px - dot, py + dot); context.lineTo(px + dot, py - dot);
      context.stroke();
      continue;
    }
    context.fillStyle = (flags & 2) ? "rgb(26,153,51)" : "rgb(26,51,178)";
    context.beginPath();
    context.arc(px, py, dot, 0, 2 * Math.PI);
    context.fill();
    if (scale >= 4) {
      context.fillStyle = "#111";
      context.fillText(String(id), px + dot, py - dot);
    }
  }
}

function drawPlot(id, title, column, scale, yMax) {
  const canvas = document.getElementById(id);
  const context = canvas.getContext("2d");
  context.clearRect(0, 0, canvas.width, canvas.height);
  context.fillStyle = "#222";
  context.font = "12px sans-serif";
  const last = series.length ? series[series.length - 1][column] * scale : NaN;
  context.fillText(title + (series.length ? ": " + last.toFixed(2) : ""), 8, 14);
  if (series.length < 2) return;
  const left = 40, top = 22, width = canvas.width - 50, height = canvas.height - 40;
  const t0 = series[0][0], t1 = series[series.length - 1][0];
  const top_ = yMax !== undefined ? yMax : Math.max(1e-9, ...series.map(r => r[column] * scale));
  context.strokeStyle = "#bbb";
  context.strokeRect(left, top, width, height);
  context.fillText(top_.toFixed(top_ < 10 ? 2 : 0), 2, top + 8);
  context.fillText("0", 2, top + height);
  context.fillText("tick " + t1, left + width - 60, top + height + 14);
  context.strokeStyle = "rgb(31,120,181)";
  context.lineWidth = 2;
  context.beginPath();
  series.forEach((r, i) => {
    const x = left + (t1 > t0 ? (r[0] - t0) / (t1 - t0) : 0) * width;
    const y = top + height - Math.min(1, r[column] * scale / top_) * height;
    if (i === 0) context.moveTo(x, y); else context.lineTo(x, y);
  });
  context.stroke();
}

async function poll() {
  try {
    const state = await (await fetch("api/state?since=" + lastTick, {cache: "no-store"})).json();
    if (state.map_version >= 0 && (!map || map.version !== state.map_version)) {
      map = await (await fetch("api/map", {cache: "no-store"})).json();
      drawMapImage();
    }
    if (state.series.length && state.series[0][0] <= lastTick) series.length = 0;  // a replay started again
    for (const row of state.series) series.push(row);
    if (series.length) lastTick = series[series.length - 1][0];
    document.getElementById("title").textContent = state.title;
    document.getElementById("tick").textContent = state.tick;
    document.getElementById("agents").textContent = state.robots.length;
    document.getElementById("alive").textContent = state.robots.filter(r => r[3] & 1).length;
    document.getElementById("converged").textContent = state.robots.filter(r => r[3] & 2).length;
    if (series.length) {
      const latest = series[series.length - 1];
      document.getElementById("coverage").textContent = (100 * latest[1]).toFixed(2) + " %";
      document.getElementById("loss").textContent = (100 * latest[5]).toFixed(1) + " %";
    }
    drawSwarm(state);
    drawPlot("plot-coverage", "coverage (%)", 1, 100, 100);
    drawPlot("plot-entropy", "entropy H / ln n", 2, 1, 1);
    drawPlot("plot-converged", "converged robots", 3, 1);
    drawPlot("plot-loss", "measured beacon loss (%)", 5, 100);
    const now = performance.now();
    updates.push(now);
    updates = updates.filter(t => now - t <= 1000);
    document.getElementById("ups").textContent = updates.length;
  } catch (e) {
    // The server went away (the run ended): keep the last picture.
  }
  setTimeout(poll, pollMs);
}

poll();
