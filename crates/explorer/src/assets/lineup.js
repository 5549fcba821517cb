// rowdyn explorer: the line-up panel (virtual seat racing). Candidates and
// seats come from GET /api/lineup; every complete line-up is posted to
// POST /api/lineup, which evaluates it with the engine of `rowdyn lineup`.
// This file only draws the answer: it computes no speed, and a rower who
// cannot row in her seat is shown with the server's reason, never hidden.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const el = (tag, attrs = {}, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v) ? "—" : v.toFixed(d));
  const signed = (v, d) => (v === null || v === undefined || !isFinite(v) ? "—" : (v >= 0 ? "+" : "−") + Math.abs(v).toFixed(d));
  const sideName = (s) => (s === "Port" ? "port" : s === "Starboard" ? "starboard" : "");

  const panel = {
    info: null,
    seats: [], // seat index → candidate name or null
    answer: null,
    asked: 0, // requests sent
    shown: 0, // the latest request answered
    evaluations: 0,
  };

  function setState(s, message) {
    $("lineup").dataset.state = s;
    if (message !== undefined) $("lineup-status").textContent = message;
  }

  async function post(body) {
    const response = await fetch("/api/lineup", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
    const text = await response.text();
    let json = null;
    try { json = JSON.parse(text); } catch (_) { /* not JSON */ }
    if (!response.ok) throw new Error(`${response.status}: ${json && json.error ? json.error : text}`);
    return json;
  }

  // ---- the line-up the panel holds ---------------------------------------

  function place(name, seatIndex) {
    const from = panel.seats.indexOf(name);
    const before = panel.seats[seatIndex];
    // A seated rower dragged to another seat swaps with whoever sits there.
    if (from >= 0) panel.seats[from] = from === seatIndex ? name : before;
    panel.seats[seatIndex] = name;
    changed();
  }

  function clearSeat(seatIndex) {
    panel.seats[seatIndex] = null;
    changed();
  }

  async function changed() {
    renderSeats();
    renderCandidates();
    const filled = panel.seats.filter((s) => s !== null).length;
    if (filled < panel.seats.length) {
      panel.answer = null;
      renderAnswer();
      setState("incomplete", `${filled} of ${panel.seats.length} seats filled: fill every seat for a predicted speed`);
      return;
    }
    const body = { seats: panel.seats.slice(), keep_timing: $("lineup-keep-timing").checked };
    const rate = $("lineup-rate").value.trim();
    if (rate !== "") {
      body.rate_spm = Number(rate);
      if (!isFinite(body.rate_spm)) {
        panel.answer = null;
        renderAnswer();
        $("lineup-errors").replaceChildren(el("div", {}, `common rate: \`${rate}\` is not a number of str/min`));
        setState("error", "the line-up was not sent");
        return;
      }
    }
    const id = ++panel.asked;
    setState("busy", "simulating the line-up to its periodic stroke…");
    try {
      const answer = await post(body);
      if (id !== panel.asked) return; // a newer line-up is on its way
      panel.answer = answer;
      panel.evaluations += 1;
      $("lineup").dataset.evaluations = String(panel.evaluations);
      renderSeats();
      renderAnswer();
      setState("ready", answer.lineup ? `mode Hydrodynamic at ${fmt(answer.rate_spm, 1)} str/min, the engine of rowdyn lineup` : "no speed: see the seats marked");
    } catch (e) {
      if (id !== panel.asked) return;
      panel.answer = null;
      renderAnswer();
      $("lineup-errors").replaceChildren(el("div", {}, String(e.message || e)));
      setState("error", "the line-up was refused");
    }
  }

  // ---- drawing -------------------------------------------------------------

  function renderCandidates() {
    const body = $("lineup-candidates").querySelector("tbody");
    body.replaceChildren();
    panel.info.candidates.forEach((c, i) => {
      const tr = el("tr", { id: `lineup-cand-${i}`, draggable: "true", "data-name": c.name, tabindex: "0" });
      if (panel.seats.includes(c.name)) tr.classList.add("seated");
      if (c.unavailable) {
        tr.classList.add("unavailable");
        tr.title = c.unavailable;
      }
      tr.append(
        el("td", {}, c.name),
        el("td", {}, `${c.session} · ${c.seat}`),
        el("td", {}, sideName(c.side) || "sculls"),
        el("td", {}, fmt(c.rate_spm, 1)),
        el("td", {}, fmt(c.mass_kg, 1)),
        el("td", {}, fmt(c.work_j, 0)),
      );
      tr.addEventListener("dragstart", (ev) => {
        ev.dataTransfer.setData("text/plain", c.name);
        ev.dataTransfer.effectAllowed = "move";
      });
      body.append(tr);
    });
    const out = panel.info.unavailable_sessions.map((u) => el("div", {}, `${u.name}: no candidates: ${u.reason}`));
    $("lineup-unavailable").replaceChildren(...out);
  }

  function seatOf(k) {
    return panel.answer && panel.answer.seats ? panel.answer.seats[k] : null;
  }

  function renderSeats() {
    const list = $("lineup-seats");
    list.replaceChildren();
    const answered = panel.answer && panel.answer.seats && panel.answer.seats.every((s, k) => s.rower === panel.seats[k]);
    panel.info.seats.forEach((seat, k) => {
      const n = seat.seat;
      const li = el("li", { id: `lineup-seat-${n}`, "data-seat": String(n) });
      const label = el("label", { for: `lineup-seat-${n}-select` }, `seat ${n}${n === 1 ? " (bow)" : n === panel.info.seats.length ? " (stroke)" : ""}${seat.side ? ` · ${sideName(seat.side)}` : ""}`);
      const select = el("select", { id: `lineup-seat-${n}-select`, "aria-label": `rower in seat ${n}` });
      select.append(el("option", { value: "" }, "— empty —"));
      for (const c of panel.info.candidates) {
        const o = el("option", { value: c.name }, `${c.name}${c.side ? ` (${sideName(c.side)})` : ""}`);
        if (panel.seats[k] === c.name) o.selected = true;
        select.append(o);
      }
      select.addEventListener("change", () => (select.value === "" ? clearSeat(k) : place(select.value, k)));
      const contribution = el("span", { id: `lineup-seat-${n}-contribution`, class: "contribution" });
      const problem = el("div", { id: `lineup-seat-${n}-problem`, class: "warn" });
      const check = answered ? seatOf(k) : null;
      if (panel.seats[k] !== null) li.classList.add("filled");
      if (check && check.problem) {
        li.classList.add("invalid");
        problem.append(el("div", {}, check.problem));
      }
      if (answered && panel.answer.lineup) {
        const l = panel.answer.lineup;
        contribution.textContent = `${signed(l.contribution_mps[k], 4)} m/s`;
        contribution.title = `her contribution: the speed lost when she is replaced by the squad's average rower · ${fmt(l.work_j[k], 0)} J per stroke`;
      }
      li.addEventListener("dragover", (ev) => {
        ev.preventDefault();
        li.classList.add("over");
      });
      li.addEventListener("dragleave", () => li.classList.remove("over"));
      li.addEventListener("drop", (ev) => {
        ev.preventDefault();
        li.classList.remove("over");
        const name = ev.dataTransfer.getData("text/plain");
        if (panel.info.candidates.some((c) => c.name === name)) place(name, k);
      });
      // A seated rower can be dragged on to another seat (a swap).
      li.draggable = panel.seats[k] !== null;
      li.addEventListener("dragstart", (ev) => ev.dataTransfer.setData("text/plain", panel.seats[k] || ""));
      li.append(label, select, contribution, problem);
      list.append(li);
    });
  }

  function renderAnswer() {
    const a = panel.answer;
    const l = a && a.lineup;
    $("lineup-speed").textContent = l ? fmt(l.mean_speed_mps, 4) : "—";
    const parts = [];
    if (l && l.band_mps) parts.push(`band ${fmt(l.band_mps[0], 3)}–${fmt(l.band_mps[1], 3)} m/s (the sessions' speed bands)`);
    if (l && l.asynchrony_cost_mps !== null && l.asynchrony_cost_mps !== undefined) parts.push(`the kept timing costs ${fmt(l.asynchrony_cost_mps, 4)} m/s`);
    if (l) parts.push(`500 m in ${split(l.mean_speed_mps)}`);
    $("lineup-band").textContent = parts.join(" · ");
    const errors = [];
    if (a && a.problem) errors.push(el("div", {}, a.problem));
    if (a && a.seats) for (const s of a.seats) if (s.problem) errors.push(el("div", {}, `seat ${s.seat}: ${s.problem}`));
    $("lineup-errors").replaceChildren(...errors);
    const out = a && a.excluded && a.excluded.length ? `left out of the squad's average rowers: ${a.excluded.map((x) => `${x.name} (${x.reason})`).join("; ")}` : "";
    $("lineup-excluded").textContent = out;
  }

  function split(v) {
    if (!(v > 0)) return "—";
    const s = 500 / v;
    const m = Math.floor(s / 60);
    return `${m}:${(s - 60 * m).toFixed(1).padStart(4, "0")}`;
  }

  // ---- start --------------------------------------------------------------

  async function start() {
    try {
      const response = await fetch("/api/lineup");
      panel.info = await response.json();
      if (!response.ok) throw new Error(panel.info.error || String(response.status));
    } catch (e) {
      setState("error", `the line-up panel: ${e.message || e}`);
      return;
    }
    const info = panel.info;
    if (!info.enabled) {
      $("lineup-note").textContent = info.note;
      setState("disabled");
      return;
    }
    $("lineup-line").textContent =
      `a ${info.class} from ${info.candidates.length} candidates · drag rowers into seats (or pick them in each seat's list) · ` +
      `rates within ±${fmt(info.max_rate_difference_spm, 1)} str/min of the common rate`;
    if (info.rate_spm !== null) $("lineup-rate").value = String(info.rate_spm);
    panel.seats = info.seats.map(() => null);
    $("lineup-body").hidden = false;
    $("lineup-rate").addEventListener("change", changed);
    $("lineup-keep-timing").addEventListener("change", changed);
    $("lineup-clear").addEventListener("click", () => {
      panel.seats = info.seats.map(() => null);
      changed();
    });
    window.rowdynLineup = { panel, place };
    changed();
  }

  start();
})();
