// The page served at GET /: the MJPEG stream in an <img>, a panel with a row per robot
// (its heading stream's rate and age, when the camera last saw it, where) and the view's
// counters, polled from /status.json once a second; the raw status line is folded away.
// The token of the page's own URL (?token=) is passed on to the stream and /status.json.
// Once the first frame has been decoded, the page sets
// document.title = "twinsight live view: streaming WxH" and <body
// data-frame-width="W" data-frames-served="N">: markers for headless-browser
// tests (tests/blackbox/live_view_blackbox_test.cpp).
#include "twinsight/liveview/server.hpp"

namespace twinsight::liveview {

namespace {

/// The page from <!doctype> to </head>: title and style.
constexpr const char* kHead = R"HTML(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>twinsight live view: waiting</title>
<style>
  body { background: #15181c; color: #d8dde3; font: 14px/1.4 monospace; margin: 12px; }
  h1 { font-size: 16px; margin: 0 0 8px 0; }
  img { display: block; max-width: 100%; border: 1px solid #3a4048; background: #000;
        min-width: 320px; min-height: 180px; }
  #state { margin: 6px 0; color: #9fd49f; }
  #status { white-space: pre-wrap; margin: 0; color: #b8c0c8; }
  #robots { border-collapse: collapse; margin: 8px 0; }
  #robots th, #robots td { border: 1px solid #3a4048; padding: 2px 10px; text-align: right; }
  #robots th { color: #9aa4ae; font-weight: normal; }
  #robots td.stale { color: #ff7b72; }
  #robots td.fresh { color: #9fd49f; }
  #summary { white-space: pre-wrap; color: #b8c0c8; }
  .legend span { margin-right: 14px; }
</style>
</head>
)HTML";

/// The body: the stream, the robot panel, the counters.
constexpr const char* kBody = R"HTML(<body data-frame-width="0" data-frames-served="0">
<h1>twinsight live view</h1>
<img id="view" alt="live view (waiting for the first frame)">
<div id="state">waiting for the first frame&hellip;</div>
<div class="legend"><span style="color:#ffe600">&#9650; seen heading</span><span
 style="color:#00dcff">&#9650; broadcast heading</span><span style="color:#ff00ff">&#9679;
 foot point (field green)</span><span style="color:#ff8c00">&#9679; foot point (box bottom)</span></div>
<table id="robots"><thead><tr><th>robot</th><th>heading stream</th><th>newest heading</th>
<th>last seen</th><th>position x, y (m)</th><th>label</th></tr></thead><tbody></tbody></table>
<div id="summary"></div>
<details><summary>status line</summary><pre id="status"></pre></details>
)HTML";

/// The script polling /status.json, and the closing tags.
constexpr const char* kScript = R"HTML(<script>
"use strict";
const img = document.getElementById("view");
const state = document.getElementById("state");
const statusText = document.getElementById("status");
const summary = document.getElementById("summary");
const rows = document.querySelector("#robots tbody");
const token = new URLSearchParams(location.search).get("token");
function withToken(path) {
  return token ? path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token)
               : path;
}
img.src = withToken("/stream.mjpg");
function ms(v) { return v < 1000 ? v.toFixed(0) + " ms" : (v / 1000).toFixed(1) + " s"; }
function cell(tr, text, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
}
// One row per robot: the daemon's heading streams joined with what the camera saw.
function showRobots(d) {
  const byId = new Map();
  for (const h of (d && d.heading_streams) || []) byId.set(h.robot_id, {stream: h});
  for (const r of (d && d.robots) || []) {
    const e = byId.get(r.robot_id) || {};
    e.seen = r;
    byId.set(r.robot_id, e);
  }
  rows.replaceChildren();
  for (const id of [...byId.keys()].sort((a, b) => a - b)) {
    const e = byId.get(id), h = e.stream, r = e.seen;
    const tr = document.createElement("tr");
    cell(tr, String(id));
    if (!h) { cell(tr, "not configured"); cell(tr, "-"); }
    else if (h.state === "never") { cell(tr, "never heard", "stale"); cell(tr, "-", "stale"); }
    else {
      cell(tr, h.rate_hz.toFixed(1) + " Hz", h.state);
      cell(tr, ms(h.age_ms) + (h.state === "stale" ? " (stale)" : ""), h.state);
    }
    if (!r || r.seen_age_ms === null) { cell(tr, "never"); cell(tr, "-"); cell(tr, r ? r.state : "-"); }
    else {
      cell(tr, ms(r.seen_age_ms) + " ago");
      cell(tr, r.x_m.toFixed(2) + ", " + r.y_m.toFixed(2));
      cell(tr, r.state);
    }
    rows.appendChild(tr);
  }
}
function checkFrame() {
  if (img.naturalWidth > 0) {
    document.body.dataset.frameWidth = String(img.naturalWidth);
    document.title = "twinsight live view: streaming " + img.naturalWidth + "x" + img.naturalHeight;
    state.textContent = "streaming " + img.naturalWidth + "x" + img.naturalHeight;
  } else {
    setTimeout(checkFrame, 100);
  }
}
img.addEventListener("error", () => {
  state.textContent = "stream unavailable (daemon stopped or max_clients reached); retrying";
  setTimeout(() => { img.src = withToken("/stream.mjpg?retry=" + Date.now()); }, 2000);
});
async function poll() {
  try {
    const r = await fetch(withToken("/status.json"), {cache: "no-store"});
    if (r.status === 403) throw new Error("403: open the URL with ?token= the daemon logged");
    const s = await r.json();
    const v = s.live_view;
    const d = s.daemon;
    document.body.dataset.framesServed = String(v.frames_served);
    showRobots(d);
    summary.textContent = (d ? "fps " + d.fps_in.toFixed(1) + " in, " + d.fps_out.toFixed(1) +
        " out; datagrams in " + d.packets.in + ", bad " + d.packets.bad + ", unknown senders " +
        d.packets.unknown + " (last status period)\n" : "(no status from the daemon yet)\n") +
        "live view: clients " + v.clients + ", frames rendered " + v.frames_rendered +
        ", served " + v.frames_served + ", skipped (slow client) " + v.frames_skipped_slow_client +
        ", render " + v.render_ms_last.toFixed(1) + " ms, max " + s.max_fps + " fps";
    statusText.textContent = s.status_line || "(no status line yet)";
  } catch (e) {
    summary.textContent = "status unavailable: " + e;
  }
  setTimeout(poll, 1000);
}
checkFrame();
poll();
</script>
</body>
</html>
)HTML";

}  // namespace

const std::string& index_html() {
  static const std::string kPage = std::string(kHead) + kBody + kScript;
  return kPage;
}

}  // namespace twinsight::liveview
