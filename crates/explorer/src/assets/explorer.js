// rowdyn rigging explorer: the page of `rowdyn serve`. Hand-written, no
// build step, nothing loaded from anywhere but the server. Every number on
// the page comes from POST /api/evaluate (the library's rigging model); this
// file only draws it. Changes are kept in whole millimetres so that the
// values sent are exactly the decimals a sweep file would hold.
"use strict";

(() => {
  const SVG = "http://www.w3.org/2000/svg";
  const COLOURS = ["#1f5fbf", "#d9480f", "#2b8a3e", "#862e9c", "#c2255c", "#087f8c", "#e67700", "#5c7cfa"];
  const SEAT_PITCH_M = 1.45; // nominal: the session does not record seat spacing
  const BLADE_LENGTH_M = 0.45;

  const state = {
    session: null,
    mode: null,
    changesMm: {}, // seat → key → mm
    baselines: {}, // mode → answer with no change
    answer: null,
    inFlight: false,
    dirty: false,
    evaluations: 0,
    phase: 0,
  };

  const $ = (id) => document.getElementById(id);
  const el = (tag, attrs = {}, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const svgEl = (tag, attrs = {}, text) => {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v) ? "—" : v.toFixed(d));
  const signed = (v, d) => (v === null || v === undefined || !isFinite(v) ? "—" : (v >= 0 ? "+" : "−") + Math.abs(v).toFixed(d));
  const deg = (rad) => (rad * 180) / Math.PI;
  const colour = (i) => COLOURS[i % COLOURS.length];

  function setState(s, message) {
    document.body.dataset.state = s;
    if (message !== undefined) $("status").textContent = message;
  }

  async function api(path, body) {
    const init = body === undefined ? {} : { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
    const response = await fetch(path, init);
    const text = await response.text();
    if (!response.ok) {
      let message = text;
      try { message = JSON.parse(text).error; } catch (_) { /* not JSON */ }
      throw new Error(`${path}: ${response.status} ${message}`);
    }
    return { text, response };
  }

  // ---- the rigging the page holds ----------------------------------------

  function request(withChanges = true) {
    const changes = [];
    if (withChanges) {
      for (const r of state.session.rowers) {
        const c = { seat: r.seat };
        // Lengths in mm, factors in ‰ of the session's value.
        for (const p of state.session.parameters) c[p.key] = (p.unit === "factor" ? 1 : 0) + (state.changesMm[r.seat][p.key] || 0) / 1000;
        changes.push(c);
      }
    }
    return { mode: state.mode, changes };
  }

  // The session's value (m), or 1 for a factor (shown as 100 %).
  function baseValueM(rower, key) {
    if (key === "blade_area" || key === "power") return 1;
    return { inboard_m: rower.inboard_m, oar_length_m: rower.oar_length_m, span_m: rower.span_m, foot_stretcher_m: rower.foot_stretcher_m }[key];
  }

  function changed() {
    state.dirty = true;
    setState("busy");
    if (!state.inFlight) evaluate();
  }

  async function evaluate() {
    state.inFlight = true;
    while (state.dirty) {
      state.dirty = false;
      const body = request();
      try {
        if (!state.baselines[state.mode]) {
          state.baselines[state.mode] = JSON.parse((await api("/api/evaluate", request(false))).text);
        }
        const answer = JSON.parse((await api("/api/evaluate", body)).text);
        state.answer = answer;
        state.evaluations += 1;
        document.body.dataset.evaluations = String(state.evaluations);
        render();
        $("status").textContent = "";
      } catch (e) {
        state.inFlight = false;
        setState("error", String(e.message || e));
        return;
      }
    }
    state.inFlight = false;
    setState("ready");
  }

  // ---- controls -----------------------------------------------------------

  function buildControls() {
    const s = state.session;
    const rowers = $("rowers");
    rowers.textContent = "";
    if (s.rowers.length > 1) rowers.append(crewCard(s));
    s.rowers.forEach((r, i) => {
      state.changesMm[r.seat] = {};
      const card = el("div", { class: "rower", id: `rower-${r.seat}` });
      const h = el("h3");
      const title = el("span");
      title.append(el("span", { class: "swatch", style: `background:${colour(i)}` }));
      title.append(document.createTextNode(`Seat ${r.seat} · ${r.name}${r.side ? " · " + r.side.toLowerCase() : ""}`));
      const reset = el("button", { type: "button", id: `reset-r${r.seat}` }, "reset");
      reset.addEventListener("click", () => {
        for (const p of s.parameters) setChange(r.seat, p.key, 0);
        changed();
      });
      h.append(title, reset);
      card.append(h);
      for (const p of s.parameters) {
        const id = `r${r.seat}-${p.key}`;
        const row = el("div", { class: "param", id });
        const name = p.key === "span_m" ? (s.boat.sculling ? "span" : "spread") : p.label;
        const unit = p.unit === "factor" ? "%" : "cm";
        const label = el("label", { for: `${id}-number` }, `${name} (${unit})`);
        const range = el("input", {
          type: "range", id: `${id}-range`, min: String(Math.round(p.min_change_m * 1000)), max: String(Math.round(p.max_change_m * 1000)),
          step: String(Math.max(1, Math.round(p.step_m * 1000))), value: "0", "aria-label": `seat ${r.seat} ${p.label} change (${p.unit === "factor" ? "‰" : "mm"})`,
        });
        const number = el("input", { type: "number", id: `${id}-number`, step: "0.1", value: (baseValueM(r, p.key) * 100).toFixed(1) });
        const delta = el("span", { class: "delta", id: `${id}-delta` }, `±0.0 ${unit}`);
        const wrap = el("span");
        wrap.append(number);
        range.addEventListener("input", () => {
          setChange(r.seat, p.key, Number(range.value), "range");
          changed();
        });
        const typed = () => {
          const v = Number(number.value);
          if (number.value.trim() === "" || !isFinite(v)) return;
          setChange(r.seat, p.key, Math.round((v - baseValueM(r, p.key) * 100) * 10), "number");
          changed();
        };
        number.addEventListener("input", typed);
        number.addEventListener("change", typed);
        row.append(label, range, wrap, delta);
        row.append(el("div", { class: "warn", id: `warn-${id}` }));
        card.append(row);
      }
      card.append(el("div", { class: "warn", id: `warn-r${r.seat}` }));
      card.append(el("div", { class: "stats", id: `stats-r${r.seat}` }));
      rowers.append(card);
    });
    const mode = $("mode");
    mode.textContent = "";
    for (const m of s.modes) mode.append(el("option", { value: m }, m));
    mode.value = s.default_mode;
    state.mode = s.default_mode;
    mode.addEventListener("change", () => {
      state.mode = mode.value;
      changed();
    });
    $("reset").addEventListener("click", () => {
      for (const r of s.rowers) for (const p of s.parameters) setChange(r.seat, p.key, 0);
      resetCrewControls();
      changed();
    });
    $("save").addEventListener("click", save);
    const phase = $("phase");
    phase.max = String(s.samples - 1);
    phase.addEventListener("input", () => {
      state.phase = Number(phase.value);
      drawBoat();
      drawSpeed();
    });
  }

  // The whole crew's controls: one slider per parameter that sets every
  // seat's change to its value, as a sweep file's `Axis(rower: All, …)`.
  function crewCard(s) {
    const card = el("div", { class: "crew", id: "crew" });
    const h = el("h3");
    h.append(el("span", {}, "Whole crew · every seat moved together"));
    card.append(h);
    for (const p of s.parameters) {
      const id = `crew-${p.key}`;
      const row = el("div", { class: "param", id });
      const name = p.key === "span_m" ? (s.boat.sculling ? "span" : "spread") : p.label;
      const unit = p.unit === "factor" ? "%" : "cm";
      const range = el("input", {
        type: "range", id: `${id}-range`, min: String(Math.round(p.min_change_m * 1000)), max: String(Math.round(p.max_change_m * 1000)),
        step: String(Math.max(1, Math.round(p.step_m * 1000))), value: "0", "aria-label": `every seat's ${p.label} change (${p.unit === "factor" ? "‰" : "mm"})`,
      });
      const delta = el("span", { class: "delta", id: `${id}-delta` }, `±0.0 ${unit}`);
      range.addEventListener("input", () => {
        const mm = Number(range.value);
        for (const r of s.rowers) setChange(r.seat, p.key, mm);
        delta.textContent = mm === 0 ? `±0.0 ${unit}` : `${signed(mm / 10, 1)} ${unit}`;
        changed();
      });
      row.append(el("label", { for: `${id}-range` }, `${name} (${unit}), all`), range, el("span"), delta);
      card.append(row);
    }
    return card;
  }

  function resetCrewControls() {
    for (const p of state.session.parameters) {
      const range = $(`crew-${p.key}-range`);
      if (!range) continue;
      range.value = "0";
      $(`crew-${p.key}-delta`).textContent = `±0.0 ${p.unit === "factor" ? "%" : "cm"}`;
    }
  }

  // Sets one change (mm) and mirrors it into the slider, field and delta,
  // leaving alone the control the user is typing in.
  function setChange(seat, key, mm, from) {
    state.changesMm[seat][key] = mm;
    const r = state.session.rowers.find((x) => x.seat === seat);
    const id = `r${seat}-${key}`;
    if (from !== "range") $(`${id}-range`).value = String(mm);
    if (from !== "number") $(`${id}-number`).value = ((baseValueM(r, key) * 1000 + mm) / 10).toFixed(1);
    const unit = key === "blade_area" || key === "power" ? "%" : "cm";
    $(`${id}-delta`).textContent = mm === 0 ? `±0.0 ${unit}` : `${signed(mm / 10, 1)} ${unit}`;
  }

  async function save() {
    try {
      const { text, response } = await api("/api/sweep-file", request());
      const disposition = response.headers.get("Content-Disposition") || "";
      const name = (disposition.match(/filename="([^"]+)"/) || [null, "rigging.ron"])[1];
      const url = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
      const a = el("a", { href: url, download: name });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10000);
      document.body.dataset.saved = name;
      $("status").textContent = `saved ${name}: run it with rowdyn sweep ${name}`;
    } catch (e) {
      setState("error", String(e.message || e));
    }
  }

  // ---- numbers and warnings ----------------------------------------------

  function render() {
    const a = state.answer;
    const s = state.session;
    const base = state.baselines[state.mode];
    $("numbers").classList.toggle("infeasible", !a.feasible);
    $("mean-speed").textContent = a.feasible ? fmt(a.mean_speed_mps, 4) : "—";
    const ch = $("mean-speed-change");
    ch.className = "change";
    if (a.feasible && a.mean_speed_change_mps !== null) {
      ch.textContent = `${signed(a.mean_speed_change_mps, 4)} m/s from the baseline ${fmt(a.baseline_mean_speed_mps, 4)}`;
      const band = a.mean_speed_change_band;
      if (band) {
        // The speed is estimated: the change re-solved at its band's ends
        // (green or red only when the band leaves its sign known).
        ch.textContent += ` · band ${signed(band.low_mps, 4)} to ${signed(band.high_mps, 4)} m/s` + (a.resolved ? "" : " (not resolved)");
        if (a.resolved && band.low_mps > 0) ch.classList.add("up");
        if (a.resolved && band.high_mps < 0) ch.classList.add("down");
      } else {
        if (a.mean_speed_change_mps > 5e-5) ch.classList.add("up");
        if (a.mean_speed_change_mps < -5e-5) ch.classList.add("down");
      }
    } else {
      ch.textContent = a.feasible ? "" : "no speed: this set-up cannot be rowed";
    }
    const split = (v) => (v && v > 0 ? 500 / v : null);
    const t = a.feasible ? split(a.mean_speed_mps) : null;
    $("split").textContent = t === null ? "—" : `${Math.floor(t / 60)}:${(t % 60).toFixed(1).padStart(4, "0")}`;
    const tb = base && base.feasible ? split(base.mean_speed_mps) : null;
    $("split-change").textContent = t !== null && tb !== null ? `${signed(t - tb, 1)} s` : "";

    // Work table.
    const body = $("work-table").querySelector("tbody");
    body.textContent = "";
    s.rowers.forEach((r, i) => {
      const tr = el("tr", { id: `work-r${r.seat}` });
      const rc = a.feasible ? a.rowers[i] : null;
      tr.append(el("td", {}, `${r.seat} ${r.name}`));
      tr.append(el("td", { class: "work" }, rc ? fmt(rc.work_j, 1) : "—"));
      tr.append(el("td", { class: "work-change" }, rc && a.handle_work_change_j ? signed(a.handle_work_change_j[i], 1) : "—"));
      tr.append(el("td", {}, rc ? fmt(rc.peak_power_w, 0) : "—"));
      tr.append(el("td", {}, rc ? `${fmt(deg(rc.catch_rad), 1)}° / ${fmt(deg(rc.finish_rad), 1)}°` : "—"));
      tr.append(el("td", {}, rc ? fmt(rc.force_scale, 4) : "—"));
      body.append(tr);
      const stats = $(`stats-r${r.seat}`);
      stats.textContent = rc
        ? `work ${fmt(rc.work_j, 1)} J (${a.handle_work_change_j ? signed(a.handle_work_change_j[i], 1) : "—"}) · arc ${fmt(deg(rc.catch_rad), 1)}° to ${fmt(deg(rc.finish_rad), 1)}°`
        : "";
    });

    renderAudit(a, base);

    // Warnings in place: at the field, at the rower, for the crew.
    for (const r of s.rowers) {
      $(`warn-r${r.seat}`).textContent = "";
      for (const p of s.parameters) {
        $(`warn-r${r.seat}-${p.key}`).textContent = "";
        $(`r${r.seat}-${p.key}`).classList.remove("invalid");
      }
    }
    const crew = $("warnings");
    crew.textContent = "";
    for (const reason of a.reasons) {
      const line = () => el("div", { class: "reason" }, reason.message);
      if (reason.seats.length === 0) crew.append(line());
      for (const seat of reason.seats) {
        const target = reason.field ? $(`warn-r${seat}-${reason.field}`) : $(`warn-r${seat}`);
        if (target) target.append(line());
        if (reason.field && $(`r${seat}-${reason.field}`)) $(`r${seat}-${reason.field}`).classList.add("invalid");
      }
    }
    if (a.reasons.length > 0) {
      crew.prepend(el("div", { class: "summary" }, `${a.reasons.length} limit${a.reasons.length === 1 ? "" : "s"} crossed: no speed is shown for this set-up`));
    }
    drawBoat();
    drawForceAngle();
    drawSpeed();
  }

  // The energy audit of one stroke (docs/model.md §8), when the model gives one.
  const AUDIT_ROWS = [
    ["w_handle_j", "W_handle: the rowers' work on the handles"],
    ["w_slip_j", "W_slip: lost at the blades"],
    ["w_prop_j", "W_prop: propulsive work of the blades"],
    ["w_drag_j", "W_drag: hull drag"],
    ["w_crew_j", "W_crew: exchanged by the rowers' motion"],
    ["implied_slip_j", "implied slip W_handle − W_drag − W_crew"],
    ["closure_j", "closure W_handle − W_slip − W_drag − W_crew"],
  ];

  function renderAudit(a, base) {
    const table = $("audit-table");
    const audit = a.feasible ? a.audit : null;
    table.hidden = !audit;
    const body = table.querySelector("tbody");
    body.textContent = "";
    if (!audit) return;
    const before = base && base.feasible ? base.audit : null;
    for (const [key, label] of AUDIT_ROWS) {
      if (typeof audit[key] !== "number") continue;
      const tr = el("tr", { id: `audit-${key}` });
      tr.append(el("td", {}, label), el("td", {}, fmt(audit[key], 1)), el("td", {}, before && typeof before[key] === "number" ? signed(audit[key] - before[key], 1) : "—"));
      body.append(tr);
    }
    if (typeof audit.blade_law_ratio === "number") {
      const tr = el("tr", { id: "audit-blade_law_ratio" });
      tr.append(el("td", {}, "blade-law ratio (≈ 1: the water can give this blade force)"), el("td", {}, fmt(audit.blade_law_ratio, 3)), el("td", {}, before && typeof before.blade_law_ratio === "number" ? signed(audit.blade_law_ratio - before.blade_law_ratio, 3) : "—"));
      body.append(tr);
    }
    if (audit.creates_energy) {
      const tr = el("tr", { id: "audit-creates-energy", class: "warn" });
      tr.append(el("td", { colspan: "3" }, "this set-up creates energy (negative implied slip): the model's speed is not paid for"));
      body.append(tr);
    }
  }

  // ---- the schematic top view ---------------------------------------------

  function geometry(r, change) {
    const inboard = r.inboard_m + change.inboard_m;
    const length = r.oar_length_m + change.oar_length_m;
    const span = r.span_m + change.span_m;
    return { inboard, length, outboard: length - inboard, inboardStar: inboard - r.handle_center_m, outboardStar: length - inboard - r.blade_center_m, half: state.session.boat.sculling ? span / 2 : span };
  }

  function pinX(i, n) {
    return ((n - 1) / 2 - i) * SEAT_PITCH_M; // seat 1 (bow) furthest forward
  }

  // The oar's ends on one side (+1 port, −1 starboard) at angle θ (docs/model.md §0:
  // θ < 0 at the catch, handle towards the stern, blade towards the bow).
  function oarPoints(x, g, side, theta) {
    const y = side * g.half;
    const [sn, cs] = [Math.sin(theta), Math.cos(theta)];
    return {
      handle: [x + g.inboard * sn, y - side * g.inboard * cs],
      handleCentre: [x + g.inboardStar * sn, y - side * g.inboardStar * cs],
      pin: [x, y],
      bladeStart: [x - (g.outboard - BLADE_LENGTH_M) * sn, y + side * (g.outboard - BLADE_LENGTH_M) * cs],
      blade: [x - g.outboard * sn, y + side * g.outboard * cs],
      bladeCentre: [x - g.outboardStar * sn, y + side * g.outboardStar * cs],
    };
  }

  function sides(r) {
    if (state.session.boat.sculling) return [["port", 1], ["stbd", -1]];
    return r.side === "Starboard" ? [["stbd", -1]] : [["port", 1]];
  }

  function drawBoat() {
    const s = state.session;
    const a = state.answer;
    const base = state.baselines[state.mode];
    const svg = $("boat");
    svg.textContent = "";
    const L = s.boat.length_m;
    const n = s.rowers.length;
    // Room for every oar at the session's rigging and at the changed one
    // (within reason: a typed 3 m inboard is not worth shrinking the boat for).
    let reach = 0;
    let along = 0;
    for (const r of s.rowers) {
      const mm = state.changesMm[r.seat];
      for (const c of [{ inboard_m: 0, oar_length_m: 0, span_m: 0 }, { inboard_m: (mm.inboard_m || 0) / 1000, oar_length_m: (mm.oar_length_m || 0) / 1000, span_m: (mm.span_m || 0) / 1000 }]) {
        const g = geometry(r, c);
        reach = Math.min(Math.max(reach, g.half + g.outboard), 6);
        along = Math.min(Math.max(along, g.outboard, g.inboard), 6);
      }
    }
    const W = Math.max(L, (n - 1) * SEAT_PITCH_M + 2 * along) + 0.5;
    const H = 2 * reach + 0.3;
    svg.setAttribute("viewBox", `${-W / 2} ${-H / 2} ${W} ${H}`);
    const P = ([x, y]) => `${x.toFixed(4)},${(-y).toFixed(4)}`; // world y (port) up
    const w = s.boat.hull_width_m;
    svg.append(svgEl("path", {
      d: `M ${P([-L / 2, 0])} Q ${P([-L / 4, w / 2])} ${P([0, w / 2])} Q ${P([L / 4, w / 2])} ${P([L / 2, 0])} Q ${P([L / 4, -w / 2])} ${P([0, -w / 2])} Q ${P([-L / 4, -w / 2])} ${P([-L / 2, 0])} Z`,
      fill: "#ffffff", stroke: "#56637a", "stroke-width": 0.02, id: "hull",
    }));
    svg.append(svgEl("text", { x: L / 2 - 0.1, y: -w / 2 - 0.1, "font-size": 0.22, "text-anchor": "end", fill: "#56637a" }, "bow →"));
    const stroke = 0.018;
    s.rowers.forEach((r, i) => {
      const x = pinX(i, n);
      const mm = state.changesMm[r.seat];
      const change = { inboard_m: (mm.inboard_m || 0) / 1000, oar_length_m: (mm.oar_length_m || 0) / 1000, span_m: (mm.span_m || 0) / 1000, foot_stretcher_m: (mm.foot_stretcher_m || 0) / 1000 };
      const g = geometry(r, change);
      const g0 = geometry(r, { inboard_m: 0, oar_length_m: 0, span_m: 0 });
      const rc = a && a.feasible ? a.rowers[i] : null;
      const rb = base && base.feasible ? base.rowers[i] : null;
      const group = svgEl("g", { id: `boat-r${r.seat}` });
      // Foot-stretcher: sternward of the pin by the limit's distance, moved by the change.
      const xf = x - s.limits.stretcher_stern_of_pin_m + change.foot_stretcher_m;
      group.append(svgEl("line", { x1: xf, y1: -w * 0.4, x2: xf, y2: w * 0.4, stroke: "#333", "stroke-width": 0.04, id: `stretcher-r${r.seat}` }));
      group.append(svgEl("text", { x: x, y: 0.09, "font-size": 0.2, "text-anchor": "middle", fill: colour(i) }, String(r.seat)));
      for (const [name, side] of sides(r)) {
        // Rigger from the hull to the pin.
        group.append(svgEl("line", { x1: x, y1: -side * w / 2, x2: x, y2: -side * g.half, stroke: "#8892a2", "stroke-width": 0.025 }));
        // Baseline catch and finish (dashed).
        if (rb) {
          for (const theta of [rb.catch_rad, rb.finish_rad]) {
            const o = oarPoints(x, g0, side, theta);
            group.append(svgEl("line", { x1: o.handle[0], y1: -o.handle[1], x2: o.blade[0], y2: -o.blade[1], stroke: "#9aa3b1", "stroke-width": stroke, "stroke-dasharray": "0.08 0.05" }));
          }
        }
        if (!rc) continue;
        // Handle path (whole stroke) and blade path (the drive), relative to the boat.
        const handlePath = rc.angle_rad.map((t) => P(oarPoints(x, g, side, t).handleCentre)).join(" ");
        group.append(svgEl("polyline", { points: handlePath, fill: "none", stroke: colour(i), "stroke-width": 0.03, opacity: 0.7, class: "handle-path", id: `handle-path-r${r.seat}-${name}` }));
        const drive = rc.angle_rad.slice(0, rc.finish_index + 1).map((t) => P(oarPoints(x, g, side, t).bladeCentre)).join(" ");
        group.append(svgEl("polyline", { points: drive, fill: "none", stroke: colour(i), "stroke-width": 0.03, opacity: 0.7, class: "blade-path", id: `blade-path-r${r.seat}-${name}` }));
        // New catch and finish.
        for (const [theta, what] of [[rc.catch_rad, "catch"], [rc.finish_rad, "finish"]]) {
          const o = oarPoints(x, g, side, theta);
          group.append(svgEl("line", { x1: o.handle[0], y1: -o.handle[1], x2: o.blade[0], y2: -o.blade[1], stroke: colour(i), "stroke-width": stroke, opacity: 0.45, class: `oar-${what}` }));
        }
        // The oar at the Drive/Recovery slider's sample.
        const k = Math.min(state.phase, rc.angle_rad.length - 1);
        const o = oarPoints(x, g, side, rc.angle_rad[k]);
        group.append(svgEl("line", {
          x1: o.handle[0].toFixed(4), y1: (-o.handle[1]).toFixed(4), x2: o.blade[0].toFixed(4), y2: (-o.blade[1]).toFixed(4),
          stroke: colour(i), "stroke-width": 0.045, "stroke-linecap": "round", id: `oar-r${r.seat}-${name}`, "data-angle-deg": deg(rc.angle_rad[k]).toFixed(3),
        }));
        group.append(svgEl("line", { x1: o.bladeStart[0], y1: -o.bladeStart[1], x2: o.blade[0], y2: -o.blade[1], stroke: colour(i), "stroke-width": 0.16, "stroke-linecap": "round" }));
        group.append(svgEl("circle", { cx: o.pin[0], cy: -o.pin[1], r: 0.04, fill: "#333" }));
      }
      svg.append(group);
    });
    const label = $("phase-label");
    const ref = a && a.feasible ? a.rowers[a.rowers.length - 1] : null;
    if (ref) {
      const k = Math.min(state.phase, ref.angle_rad.length - 1);
      const part = k === 0 ? "catch" : k < ref.finish_index ? "drive" : k === ref.finish_index ? "finish" : "recovery";
      label.textContent = `${part} · t = ${(k * s.dt_s).toFixed(2)} s · ${fmt(deg(ref.angle_rad[k]), 1)}°`;
      label.dataset.part = part;
    } else {
      label.textContent = "—";
    }
  }

  // ---- charts -------------------------------------------------------------

  function ticks(lo, hi, count) {
    const span = hi - lo || 1;
    const raw = span / count;
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= raw) || raw;
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return out;
  }

  // A line chart: series = [{x: [], y: [], colour, dashed, id}].
  function chart(svg, series, xLabel, yLabel, marker) {
    svg.textContent = "";
    const Wd = 480, Ht = 360, m = { l: 56, r: 12, t: 12, b: 42 };
    svg.setAttribute("viewBox", `0 0 ${Wd} ${Ht}`);
    const xs = series.flatMap((s) => s.x), ys = series.flatMap((s) => s.y);
    if (xs.length === 0) {
      svg.append(svgEl("text", { x: Wd / 2, y: Ht / 2, "text-anchor": "middle", fill: "#b3261e", "font-size": 14 }, "no curve: this set-up cannot be rowed"));
      return;
    }
    let [x0, x1] = [Math.min(...xs), Math.max(...xs)];
    let [y0, y1] = [Math.min(...ys), Math.max(...ys)];
    const pad = (y1 - y0) * 0.06 || 1;
    y0 -= pad; y1 += pad;
    const X = (v) => m.l + ((v - x0) / (x1 - x0 || 1)) * (Wd - m.l - m.r);
    const Y = (v) => Ht - m.b - ((v - y0) / (y1 - y0 || 1)) * (Ht - m.t - m.b);
    const grid = svgEl("g", { class: "grid" });
    const axis = svgEl("g", { class: "axis" });
    for (const v of ticks(x0, x1, 6)) {
      grid.append(svgEl("line", { x1: X(v), x2: X(v), y1: m.t, y2: Ht - m.b }));
      axis.append(svgEl("text", { x: X(v), y: Ht - m.b + 15, "text-anchor": "middle" }, String(+v.toFixed(6))));
    }
    for (const v of ticks(y0, y1, 6)) {
      grid.append(svgEl("line", { x1: m.l, x2: Wd - m.r, y1: Y(v), y2: Y(v) }));
      axis.append(svgEl("text", { x: m.l - 6, y: Y(v) + 4, "text-anchor": "end" }, String(+v.toFixed(6))));
    }
    axis.append(svgEl("path", { d: `M ${m.l} ${m.t} V ${Ht - m.b} H ${Wd - m.r}`, fill: "none" }));
    axis.append(svgEl("text", { x: (m.l + Wd - m.r) / 2, y: Ht - 6, "text-anchor": "middle" }, xLabel));
    axis.append(svgEl("text", { x: 14, y: (m.t + Ht - m.b) / 2, "text-anchor": "middle", transform: `rotate(-90 14 ${(m.t + Ht - m.b) / 2})` }, yLabel));
    svg.append(grid, axis);
    for (const s of series) {
      const pts = s.x.map((x, k) => `${X(x).toFixed(2)},${Y(s.y[k]).toFixed(2)}`).join(" ");
      const attrs = { points: pts, fill: "none", stroke: s.colour, "stroke-width": s.dashed ? 1.3 : 2, id: s.id, "data-points": String(s.x.length) };
      if (s.dashed) attrs["stroke-dasharray"] = "5 3";
      svg.append(svgEl("polyline", attrs));
    }
    if (marker !== undefined && marker >= x0 && marker <= x1) {
      svg.append(svgEl("line", { x1: X(marker), x2: X(marker), y1: m.t, y2: Ht - m.b, stroke: "#333", "stroke-width": 1, "stroke-dasharray": "2 2", id: "phase-marker" }));
    }
  }

  function drawForceAngle() {
    const a = state.answer;
    const base = state.baselines[state.mode];
    const series = [];
    state.session.rowers.forEach((r, i) => {
      const close = (v) => v.concat([v[0]]);
      if (base && base.feasible) {
        const b = base.rowers[i];
        series.push({ x: close(b.angle_rad.map(deg)), y: close(b.handle_force_n), colour: colour(i), dashed: true, id: `force-angle-base-r${r.seat}` });
      }
      if (a.feasible) {
        const c = a.rowers[i];
        series.push({ x: close(c.angle_rad.map(deg)), y: close(c.handle_force_n), colour: colour(i), dashed: false, id: `force-angle-r${r.seat}` });
      }
    });
    if (!a.feasible) series.length = 0;
    chart($("force-angle"), series, "oar angle θ (°), catch < 0", "handle force ⊥ oar (N)");
  }

  function drawSpeed() {
    const a = state.answer;
    if (!a) return;
    const base = state.baselines[state.mode];
    const dt = state.session.dt_s;
    const series = [];
    if (a.feasible && base && base.feasible) {
      series.push({ x: base.boat_velocity_mps.map((_, k) => k * dt), y: base.boat_velocity_mps, colour: "#8a94a3", dashed: true, id: "speed-base" });
    }
    if (a.feasible) {
      series.push({ x: a.boat_velocity_mps.map((_, k) => k * dt), y: a.boat_velocity_mps, colour: "#1f5fbf", dashed: false, id: "speed-new" });
    }
    chart($("speed-curve"), series, "time from the catch (s)", "boat speed (m/s)", state.phase * dt);
  }

  // ---- start --------------------------------------------------------------

  async function start() {
    try {
      state.session = JSON.parse((await api("/api/session")).text);
    } catch (e) {
      setState("error", String(e.message || e));
      return;
    }
    const s = state.session;
    $("session-line").textContent =
      `${s.name} · ${s.boat.class} · ${s.rowers.length} rower${s.rowers.length === 1 ? "" : "s"} · ${s.rate_spm.toFixed(1)} str/min · ` +
      (s.rower_motion === "crew"
        ? "gate sensors only: the rowers' motion from the boat (method crew)"
        : `foot forces calibrated (${s.calibration.objective}: gains ${s.calibration.gain.map((g) => g.toFixed(3)).join(" / ")})`) +
      (s.speed_band && s.speed_band.low_mps !== null
        ? ` · mean speed estimated: band ${s.speed_band.low_mps.toFixed(3)}–${s.speed_band.high_mps.toFixed(3)} m/s`
        : s.speed_band && s.speed_band.skipped
          ? ` · mean speed estimated, no band: ${s.speed_band.skipped}`
          : "");
    buildControls();
    window.rowdynExplorer = { state, request };
    changed();
  }

  start();
})();
