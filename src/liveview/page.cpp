// The page served at GET /: the MJPEG stream in an <img>, the daemon's status
// line and the view's counters (polled from /status.json once a second).
// Once the first frame has been decoded, the page sets
// document.title = "twinsight live view: streaming WxH" and <body
// data-frame-width="W" data-frames-served="N">: markers for headless-browser
// tests (tests/blackbox/live_view_blackbox_test.cpp).
#include "twinsight/liveview/server.hpp"

namespace twinsight::liveview {

const std::string& index_html() {
  static const std::string kPage = R"HTML(<!doctype html>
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
  .legend span { margin-right: 14px; }
</style>
</head>
<body data-frame-width="0" data-frames-served="0">
<h1>twinsight live view</h1>
<img id="view" src="/stream.mjpg" alt="live view (waiting for the first frame)">
<div id="state">waiting for the first frame&hellip;</div>
<div class="legend"><span style="color:#ffe600">&#9650; seen heading</span><span
 style="color:#00dcff">&#9650; broadcast heading</span><span style="color:#ff00ff">&#9679;
 foot point (field green)</span><span style="color:#ff8c00">&#9679; foot point (box bottom)</span></div>
<pre id="status"></pre>
<script>
"use strict";
const img = document.getElementById("view");
const state = document.getElementById("state");
const statusText = document.getElementById("status");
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
  setTimeout(() => { img.src = "/stream.mjpg?retry=" + Date.now(); }, 2000);
});
async function poll() {
  try {
    const r = await fetch("/status.json", {cache: "no-store"});
    const s = await r.json();
    const v = s.live_view;
    document.body.dataset.framesServed = String(v.frames_served);
    statusText.textContent = (s.status_line || "(no status line yet)") + "\n" +
        "live view: clients " + v.clients + ", frames rendered " + v.frames_rendered +
        ", served " + v.frames_served + ", skipped (slow client) " + v.frames_skipped_slow_client +
        ", render " + v.render_ms_last.toFixed(1) + " ms, max " + s.max_fps + " fps";
  } catch (e) {
    statusText.textContent = "status unavailable: " + e;
  }
  setTimeout(poll, 1000);
}
checkFrame();
poll();
</script>
</body>
</html>
)HTML";
  return kPage;
}

}  // namespace twinsight::liveview
