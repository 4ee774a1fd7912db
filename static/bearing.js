// /bearing page: pick the camera position on the plan view. A click on the plan's plot area fills
// the observer X/Y inputs and fires an input event, so htmx recomputes the plan. The plan's figure
// gets dragmode off before app.js draws it (this deferred script runs before DOMContentLoaded; after a
// swap, app.js draws in a microtask queued from its htmx:afterSwap listener, which runs once htmx's
// dispatch of that event, this listener included, has returned), so a click is a pick, not a zoom box.
(function () {
  "use strict";

  function noDrag(root) {
    const holder = (root && root.querySelector && root.querySelector("#figures")) || document.getElementById("figures");
    if (!holder || holder.dataset.patched) return;
    const figures = JSON.parse(holder.textContent);
    if (!figures.plan_view) return;
    figures.plan_view.layout.dragmode = false;
    holder.textContent = JSON.stringify(figures);
    holder.dataset.patched = "1";
  }

  function setField(name, value) {
    const input = document.querySelector("#plan input[name=" + name + "]");
    if (!input) return;
    input.value = String(Math.round(value));
    input.dispatchEvent(new Event("input", { bubbles: true }));
  }

  function pick(event) {
    const gd = event.target.closest && event.target.closest("[data-plot=plan_view]");
    const full = gd && gd._fullLayout;
    const box = gd && gd.querySelector(".nsewdrag");
    if (!full || !full.xaxis || !box) return;
    const rect = box.getBoundingClientRect();
    const px = event.clientX - rect.left, py = event.clientY - rect.top;
    if (px < 0 || py < 0 || px > rect.width || py > rect.height) return;
    setField("observer_x_m", full.xaxis.p2d(px));
    setField("observer_y_m", full.yaxis.p2d(py));
  }

  noDrag(document);
  document.addEventListener("htmx:afterSwap", function (event) { noDrag(event.detail.target); });
  document.addEventListener("click", pick);
})();
