// OptoNav Planner page script: draws the server-built Plotly figures, keeps the form tidy, and runs
// the collapsible navigation and the skip links.
// No inline scripts anywhere (the Content-Security-Policy forbids them): figures arrive as JSON.
(function () {
  "use strict";

  // "Share chart..." would send the plan's data to Plotly's cloud: not from this page.
  const PLOT_CONFIG = { responsive: false, displaylogo: false, modeBarButtonsToRemove: ["lasso2d", "select2d", "sendChartToCloud"] };

  let generation = 0;
  let lastHolder = null;

  // A fragment carries the figures of its first plots only; the others come from their own URL
  // (data-src, /<page>/figures/<id>.json?<plan>), all asked for at once when the fragment arrives.
  function figureOf(el, figures) {
    const id = el.dataset.plot;
    if (figures[id] || !el.dataset.src) return Promise.resolve(figures[id]);
    return fetch(el.dataset.src, { headers: { Accept: "application/json" } })
      .then(function (r) { return r.ok ? r.json() : null; })
      .then(function (fig) { if (fig) figures[id] = fig; return fig; })
      .catch(function () { return null; });
  }

  // Drawn once with the figure's own margins, then again if plotly.js widened them past what the
  // texts were wrapped for, or if the plot area came out of another height than the figure asks.
  // Narrower than this, a box is not laid out yet (hidden, or its grid still settling): no wrapping for it.
  const MIN_WIDTH_PX = 160;

  // What a plot settled on at a width (its height and plotly.js' margins), by plot id: the fragment a
  // change swaps in draws each plot afresh, and starting from these its texts are wrapped for the right
  // margins and its height is already the one that keeps the plot area, so one draw does.
  const settled = new Map();

  function lineCounts(fig) {
    const count = function (text) { return text ? String(text).split("<br>").length : 0; };
    const l = fig.layout;
    const parts = [l.title && l.title.text, l.xaxis && l.xaxis.title && l.xaxis.title.text, l.yaxis && l.yaxis.title && l.yaxis.title.text];
    return parts.map(count).join(",") + "|" + fig.data.map(function (d) { return count(d.name); }).join(",");
  }

  // The width of a plot's box: given by the caller that read every box at once (a read after a draw
  // makes the browser lay the page out again), else read here. Resolves true when it drew.
  function render(el, source, boxWidth, again) {
    // the angles in the unit the page's picker chose (static/units.js)
    const fig = window.optonavUnits ? window.optonavUnits.figure(source) : source;
    const width = boxWidth === undefined ? Math.round(el.getBoundingClientRect().width) : boxWidth;
    const known = width >= MIN_WIDTH_PX;
    // a plot kept from the fragment before, drawn from the same figure in the same unit at the same
    // width, already shows what this draw would (a new plan changes a few of a page's figures): it is
    // left as it is, its box untouched
    const drawnAs = JSON.stringify(fig) + "|" + width;
    if (el.optonavDrawnAs === drawnAs && el._fullLayout) return Promise.resolve(false);
    el.optonavDrawnAs = null;
    const wanted = fig.layout.meta && fig.layout.meta.plot_area_px;
    const key = el.dataset.plot + "|" + width;
    const before = settled.get(key);
    const margin = before || fig.layout.margin || {};
    let height = Number(el.dataset.figureHeight) || (before && before.height) || fig.layout.height;
    let out = known ? window.optonavFigureText.fitted(fig, width, margin.l || 0, margin.r || 0) : { data: fig.data, layout: Object.assign({}, fig.layout) };
    // the same texts in the same lines as when it settled: its margins hold, and plotly.js need not
    // work them out again (an automargin costs plotly.js a second layout pass per axis)
    const lines = known ? lineCounts(out) : "";
    if (before && before.lines === lines) {
      out.layout.margin = Object.assign({}, out.layout.margin, { l: before.l, r: before.r, t: before.t, b: before.b });
      ["xaxis", "yaxis"].forEach(function (name) {
        if (out.layout[name]) out.layout[name] = Object.assign({}, out.layout[name], { automargin: false });
      });
      if (out.layout.title) out.layout.title = Object.assign({}, out.layout.title, { automargin: false });
    }
    function react() {
      if (known) out.layout.width = width;
      out.layout.height = height;
      return window.Plotly.react(el, out.data, out.layout, PLOT_CONFIG);
    }
    return react().then(function () {
      const size = el._fullLayout && el._fullLayout._size;
      if (!size || !known) return null;
      settled.set(key, {
        height: height + (wanted ? Math.round(wanted - size.h) : 0), l: size.l, r: size.r, t: size.t, b: size.b, lines: lines,
      });
      const next = window.optonavFigureText.fitted(fig, width, size.l, size.r);
      const rewrapped = next.layout.xaxis && out.layout.xaxis && next.layout.xaxis.title.text !== out.layout.xaxis.title.text;
      const off = wanted ? wanted - size.h : 0;
      if (!rewrapped && Math.abs(off) < 2) return null;
      out = next;
      height = Math.round(height + off);
      return react();
    }).then(function () {
      el.dataset.figureHeight = String(height);
      el.dataset.width = String(known ? width : 0);
      el.style.minHeight = height + "px";
      el.optonavDrawnAs = drawnAs;
      // the box changed width while it was drawn (or had none yet): once more at the width it has now,
      // as the resize observer last saw it (it sees every box after each layout, at no cost)
      const now = el.optonavBoxWidth;
      if (!again && el.isConnected && now >= MIN_WIDTH_PX && Math.abs(now - width) > 1) {
        delete el.dataset.figureHeight;
        return render(el, source, now, true);
      }
      return true;
    });
  }

  function draw(el, figure, width) {
    return figure.then(function (fig) {
      if (!fig || !el.isConnected) return null;
      if (fig.layout && fig.layout.height && !el.dataset.drawn) el.style.minHeight = fig.layout.height + "px";
      el.optonavFigure = fig;
      return render(el, fig, width).then(function (drew) {
        if (!drew) return false;
        // the mode bar's buttons are for the mouse: 17 plots would add 120 tab stops before the next field
        el.querySelectorAll(".modebar-btn, .modebar a").forEach(function (b) { b.setAttribute("tabindex", "-1"); });
        el.dataset.drawn = String((Number(el.dataset.drawn) || 0) + 1);
        return true;
      });
    });
  }

  // A card changes width with the window and when the grid reflows (the form column collapses): each
  // drawn plot follows its own box, its texts wrapped again for the new width.
  const resizer = window.ResizeObserver ? new ResizeObserver(function (entries) {
    entries.forEach(function (entry) {
      const el = entry.target;
      const width = Math.round(el.getBoundingClientRect().width);
      el.optonavBoxWidth = width;
      if (!el.isConnected || !el.dataset.drawn || !el.optonavFigure || Math.abs(Number(el.dataset.width) - width) <= 1) return;
      delete el.dataset.figureHeight;
      render(el, el.optonavFigure, width);
    });
  }) : null;

  // Every plot shows a "Drawing…" box of its figure's height until it is drawn (templates/_macros.html).
  // Plots in view are drawn first; the others follow one at a time, yielding to the browser between
  // them, and at each step a plot the user has scrolled to goes before the rest of the queue.
  // body[data-plots-drawn-at] marks the plots in view drawn, body[data-all-plots-drawn-at] all of them.
  function drawPlots(root) {
    const holder = root.querySelector("#figures") || document.getElementById("figures");
    // htmx signals a swap once per swapped element (the out-of-band field messages too): draw each
    // new set of figures once.
    if (!holder || !window.Plotly || holder === lastHolder) return;
    lastHolder = holder;
    const figures = JSON.parse(holder.textContent);
    const mine = ++generation;
    const all = Array.from(root.querySelectorAll("[data-plot]"));
    if (resizer) all.forEach(function (el) { resizer.observe(el); });
    // every figure asked for before the new fragment is laid out, those that were in view before
    // the swap first: they arrive while the browser lays the page out
    const order = all.filter(function (el) { return wasInView.has(el.dataset.plot); })
      .concat(all.filter(function (el) { return !wasInView.has(el.dataset.plot); }));
    const asked = new Map(order.map(function (el) { return [el, figureOf(el, figures)]; }));
    wasInView.clear();
    // every box read in one go, before anything is drawn: one layout of the page
    // (and where they are as the page scrolls, from how far it has scrolled since)
    const boxes = new Map(all.map(function (el) { return [el, el.getBoundingClientRect()]; }));
    const scrolled = window.scrollY;
    const inView = function (el) {
      const r = boxes.get(el), by = window.scrollY - scrolled;
      return r.bottom - by > 0 && r.top - by < window.innerHeight;
    };
    const widthOf = function (el) { return Math.round(boxes.get(el).width); };
    const first = all.filter(inView);
    const rest = all.filter(function (el) { return first.indexOf(el) < 0; });
    Promise.all(first.map(function (el) { return draw(el, asked.get(el), widthOf(el)); })).then(function () {
      if (mine !== generation) return;
      document.body.dataset.plotsDrawnAt = String(performance.now());
      (function next() {
        if (mine !== generation) return;
        if (!rest.length) { document.body.dataset.allPlotsDrawnAt = String(performance.now()); return; }
        const seen = rest.findIndex(inView);
        const el = rest.splice(seen < 0 ? 0 : seen, 1)[0];
        // after a draw the browser shows it before the next; a plot left as it was goes straight on
        draw(el, asked.get(el), widthOf(el)).then(function (drew) { if (drew) setTimeout(next, 0); else next(); });
      })();
    });
  }

  // The navigation collapses behind a disclosure button on narrow screens; Escape closes it.
  function setUpNavigation() {
    const button = document.querySelector("[data-nav-toggle]");
    const nav = button && document.getElementById(button.getAttribute("aria-controls"));
    if (!nav) return;
    button.hidden = false;
    button.addEventListener("click", function () {
      button.setAttribute("aria-expanded", String(button.getAttribute("aria-expanded") !== "true"));
    });
    nav.parentElement.addEventListener("keydown", function (event) {
      if (event.key !== "Escape" || button.getAttribute("aria-expanded") !== "true") return;
      button.setAttribute("aria-expanded", "false");
      button.focus();
    });
  }

  // A skip link puts the focus on the first field of the form (or on the results), so the next Tab
  // goes on from there; the browser alone would only scroll.
  function setUpSkipLinks() {
    document.querySelectorAll("[data-skip-link]").forEach(function (link) {
      link.addEventListener("click", function (event) {
        const target = document.getElementById(link.getAttribute("href").slice(1));
        if (!target) return;
        event.preventDefault();
        const field = target.matches("form") && target.querySelector("input:not([type=hidden]):not([disabled]), select:not([disabled]), textarea:not([disabled])");
        if (field) { field.focus(); return; }
        if (!target.hasAttribute("tabindex")) target.setAttribute("tabindex", "-1");
        target.focus();
      });
    });
  }

  // A typed wave height overrides the sea state: say so beside the selector, as the results do.
  function syncSeaState(form) {
    const wave = form.querySelector("input[name=wave_height_m]");
    const select = form.querySelector("select[name=sea_state]");
    if (!wave || !select) return;
    const field = select.closest(".field");
    const typed = wave.value.trim() !== "";
    field.classList.toggle("overridden", typed);
    let note = field.querySelector("[data-override-note]");
    if (!note) {
      note = document.createElement("span");
      note.className = "help";
      note.dataset.overrideNote = "";
      select.after(note);
    }
    note.textContent = typed ? "not in force: the wave height typed below is used" : "";
  }

  function syncCameraFields(form) {
    const select = form.querySelector("[data-camera-select]");
    if (!select) return;
    const custom = form.querySelector("[data-custom-camera]");
    const option = select.selectedOptions[0];
    if (custom) custom.hidden = select.value !== "custom";
    const range = form.querySelector("[data-focal-range]");
    const focal = form.querySelector("input[name=focal_length_mm]");
    if (!range || !option) return;
    if (select.value === "custom") {
      range.textContent = "";
      if (focal) { focal.removeAttribute("min"); focal.removeAttribute("max"); }
    } else if (option.dataset.zoom === "true") {
      range.textContent = "Zoom range " + option.dataset.fMin + "–" + option.dataset.fMax + " mm";
      if (focal) { focal.min = option.dataset.fMin; focal.max = option.dataset.fMax; }
    } else {
      range.textContent = "Fixed lens " + option.dataset.fMin + " mm";
      if (focal) { focal.removeAttribute("min"); focal.removeAttribute("max"); }
    }
  }

  // Each field says whether it is in error to assistive technology, as its message says it on screen
  // (the messages arrive out of band with each fragment).
  function syncInvalid(form) {
    form.querySelectorAll("input[id^='f-'], select[id^='f-']").forEach(function (input) {
      const message = document.getElementById("err-" + input.id.slice(2));
      if (message && message.textContent.trim()) input.setAttribute("aria-invalid", "true");
      else input.removeAttribute("aria-invalid");
    });
  }

  // On a phone the results come first and the form far below: a control that stays in view goes to it.
  function setUpEditPlan() {
    const form = document.getElementById("plan");
    if (!form || document.querySelector(".edit-plan")) return;
    const link = document.createElement("a");
    link.className = "edit-plan";
    link.href = "#plan";
    link.textContent = "Edit plan";
    link.addEventListener("click", function (event) {
      event.preventDefault();
      form.scrollIntoView({ block: "start" });
      const first = form.querySelector("input, select");
      if (first) first.focus({ preventScroll: true });
    });
    document.body.appendChild(link);
  }

  document.addEventListener("htmx:afterSettle", function () {
    document.querySelectorAll("form[hx-get]").forEach(syncInvalid);
  });

  // Another angle unit picked: every drawn plot again in it.
  document.addEventListener("optonav:units", function () {
    const drawn = Array.from(document.querySelectorAll("[data-plot]")).filter(function (el) { return el.dataset.drawn && el.optonavFigure; });
    const widths = drawn.map(function (el) { return Math.round(el.getBoundingClientRect().width); });
    drawn.forEach(function (el, i) { render(el, el.optonavFigure, widths[i]); });
  });

  document.addEventListener("DOMContentLoaded", function () {
    setUpNavigation();
    setUpSkipLinks();
    setUpEditPlan();
    document.querySelectorAll("form[hx-get]").forEach(function (form) {
      syncCameraFields(form);
      syncSeaState(form);
      // captured, so it runs before htmx reads the form: a new camera brings its own lens, and a focal
      // length typed for the old one no longer applies
      form.addEventListener("change", function (event) {
        const focal = form.querySelector("input[name=focal_length_mm]");
        if (event.target.matches("[data-camera-select]") && focal) focal.value = "";
      }, true);
      form.addEventListener("change", function () { syncCameraFields(form); });
      form.addEventListener("input", function () { syncSeaState(form); });
    });
    drawPlots(document);
  });

  document.addEventListener("htmx:beforeRequest", function (event) {
    const form = event.detail.elt;
    if (form && form.querySelectorAll) form.querySelectorAll(".field-error").forEach(function (el) { el.textContent = ""; });
  });

  // A swap keeps the drawn plots where they are: the new fragment goes in around them, each drawn plot
  // standing in for the new box of the same id, and plotly.js redraws it from the plot it already has
  // (Plotly.react on a drawn plot keeps its frame, axes and mode bar), or not at all when its figure did
  // not change. Swapping them out and in again cost the browser a new style and layout of their
  // thousands of SVG nodes (four fifths of a fragment's), and htmx a walk over each to clean it up.
  // It is an htmx extension's swap (hx-ext="keep-plots" on the body) for the innerHTML swaps of a
  // target that holds drawn plots; htmx does the others.
  function swapAroundPlots(target, fragment) {
    const drawn = new Map();
    target.querySelectorAll("[data-plot]").forEach(function (el) { if (el._fullLayout) drawn.set(el.dataset.plot, el); });
    if (!drawn.size) return false;
    // each new box with its drawn namesake, and each of its ancestors with the plot's at the same depth
    const twin = new Map(), taken = new Set();
    fragment.querySelectorAll("[data-plot]").forEach(function (box) {
      const pairs = [];
      let a = box, b = drawn.get(box.dataset.plot);
      const free = function () { return twin.has(a) || taken.has(b) ? twin.get(a) === b : true; };
      while (b && a !== fragment && b !== target && a.tagName === b.tagName && free()) {
        pairs.push([a, b]);
        a = a.parentNode;
        b = b.parentNode;
      }
      if (a !== fragment || b !== target) return;
      pairs.forEach(function (pair) { twin.set(pair[0], pair[1]); taken.add(pair[1]); });
      drawn.delete(box.dataset.plot);
    });
    const added = [];
    (function rebuild(old, fresh) {
      const list = Array.from(fresh.childNodes).map(function (node) {
        const keep = twin.get(node);
        if (!keep) { added.push(node); return node; }
        const names = keep.dataset.plot !== undefined ? PLOT_ATTRIBUTES : Array.from(node.attributes, function (a) { return a.name; })
          .concat(Array.from(keep.attributes, function (a) { return a.name; }));
        names.forEach(function (name) {
          if (node.hasAttribute(name)) keep.setAttribute(name, node.getAttribute(name));
          else keep.removeAttribute(name);
        });
        if (keep.dataset.plot === undefined) rebuild(keep, node);
        return keep;
      });
      const kept = new Set(list);
      Array.from(old.childNodes).forEach(function (node) { if (!kept.has(node)) old.removeChild(node); });
      let next = old.firstChild;
      list.forEach(function (node) {
        if (node === next) next = next.nextSibling;
        else old.insertBefore(node, next);
      });
    })(target, fragment);
    drawn.forEach(function (el) { window.Plotly.purge(el); });
    return added;
  }

  // What a drawn plot takes from the new box it stands in for (the rest is plotly.js' and this script's).
  const PLOT_ATTRIBUTES = ["aria-label", "role", "data-src", "data-height"];

  if (window.htmx) {
    window.htmx.defineExtension("keep-plots", {
      handleSwap: function (style, target, fragment) { return style === "innerHTML" && window.Plotly && swapAroundPlots(target, fragment); },
    });
  }

  // Where the plots were before a swap: their figures are asked for first.
  const wasInView = new Set();
  document.addEventListener("htmx:beforeSwap", function (event) {
    const target = event.detail.target;
    if (!target || !target.querySelectorAll) return;
    target.querySelectorAll("[data-plot]").forEach(function (el) {
      const r = el.getBoundingClientRect();
      if (r.bottom > 0 && r.top < window.innerHeight) wasInView.add(el.dataset.plot);
    });
  });

  // Drawn as soon as htmx has put the fragment in, not when it settles it (a task later): once htmx
  // is done with the response (its other swaps, and other scripts' afterSwap work on the figures:
  // static/bearing.js), in the same task.
  document.addEventListener("htmx:afterSwap", function (event) {
    const target = event.detail.target;
    if (target && target.querySelector && target.querySelector("[data-plot]")) queueMicrotask(function () { drawPlots(target); });
  });
})();
