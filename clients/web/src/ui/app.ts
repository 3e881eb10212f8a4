// The dashboard: header, datasets and jobs on the left, the viewer in the
// middle, picks, results and the selected job on the right; keyboard
// shortcuts; the token; hooks for the end-to-end test (window.__asbuilt).
import { AsbuiltClient, type Vec3 } from "../api/client";
import type { ApiError } from "../api/errors";
import { browserResumeStore, Uploader } from "../api/uploader";
import { DatasetKind, type Dataset } from "../gen/asbuilt/v1/datasets";
import { JobState, JobType, type Job } from "../gen/asbuilt/v1/jobs";
import { PickGroups, toGlobal, type SeedTarget } from "../picks/pick_groups";
import { classLegend, classSchemeOf, hexCss, type ColorMode } from "../viewer/colors";
import { DEVIATION_BANDS, EXTRA_COLOR, MISSING_COLOR, deviationMm, deviationText, geometryLines, parseBimReport, sortComponents, typeLabel, type BimComponent, type BimSortKey } from "../results/bim_report";
import { Viewer } from "../viewer/viewer";
import { DatasetsPanel } from "./datasets_panel";
import { clear, h } from "./dom";
import * as fmt from "./format";
import { inputDataset, JobsPanel } from "./jobs_panel";
import { helpDialog, tokenDialog } from "./modal";
import { PicksPanel } from "./picks_panel";
import { ViewController, type BimFrame, type ViewStatus } from "./view_controller";

type Tool = "orbit" | "pipe" | SeedTarget;

const TOKEN_KEY = "asbuilt.token";
const COLOR_MODES: [ColorMode, string][] = [["height", "Height"], ["intensity", "Intensity"], ["rgb", "RGB"], ["segment", "Segment"], ["class", "Class"]];

export class App {
  private client: AsbuiltClient;
  private readonly picks = new PickGroups();
  private readonly viewer: Viewer;
  private readonly view: ViewController;
  private readonly datasets: DatasetsPanel;
  private readonly jobs: JobsPanel;
  private readonly toasts = h("div", { class: "toasts" });
  private readonly statusBar = h("div", { class: "statusbar", "data-testid": "statusbar" });
  private readonly resultsBox = h("div", { class: "results", "data-testid": "results" });
  private readonly toolButtons = new Map<Tool, HTMLButtonElement>();
  private readonly colorSelect = h("select", { class: "select", title: "Colour (1–5)", "data-testid": "color-mode" });
  private readonly serverBadge = h("span", { class: "server-badge" }, "connecting…");
  private readonly viewerTitle = h("div", { class: "viewer-title" }, "No dataset open");
  private readonly legend = h("div", { class: "legend", "data-testid": "legend" });
  private bimSort: { key: BimSortKey; descending: boolean } = { key: "deviation", descending: true };
  private tool: Tool = "orbit";
  private picksPanel: PicksPanel | null = null;
  private readonly viewport: HTMLElement;
  private token: string;

  constructor(root: HTMLElement) {
    this.token = localStorage.getItem(TOKEN_KEY) ?? "";
    this.client = this.makeClient();
    const viewport = h("div", { class: "viewport", "data-testid": "viewport" });
    this.viewer = new Viewer(viewport);
    viewport.append(
      h("div", { class: "viewport-empty" }, h("div", { class: "viewport-empty-card" },
        h("div", { class: "big" }, "No point cloud open"),
        h("div", {}, "Choose a cloud on the left, or drop a scan into the Datasets panel."),
        h("div", { class: "steps" },
          h("div", {}, "1. ", h("kbd", {}, "P"), " and click on a pipe (twice along it is better)"),
          h("div", {}, "2. ", h("kbd", {}, "N"), " for the next pipe, then ", h("kbd", {}, "Enter"), " to fit"),
          h("div", {}, "3. Watch the job, then download STEP or IFC"),
          h("div", {}, h("kbd", {}, "?"), " all shortcuts")))),
    );
    viewport.append(this.legend);
    this.viewport = viewport;
    this.view = new ViewController(this.client, this.viewer, this.picks);
    this.view.onStatus = (s) => this.showStatus(s);
    this.view.onError = (e) => this.error(e);
    this.viewer.onPick = (_hit, local) => this.picked(local);
    this.viewer.onSolidClick = (guid) => this.selectComponent(guid, false);
    this.datasets = new DatasetsPanel(this.client, () => new Uploader(this.client, browserResumeStore()), {
      open: (d) => void this.open(d),
      notify: (m, k) => this.notify(m, k),
      // Nothing to ask for: asbuiltd builds an uploaded cloud's view in the
      // background (StackOptions::prepare_views), so its first open is warm.
      uploaded: () => undefined,
      listed: (all) => this.picksPanel?.setDesigns(all.filter((d) => d.kind === DatasetKind.DESIGN_MODEL).map((d) => ({ id: d.id, name: d.name }))),
    });
    this.jobs = new JobsPanel(this.client, {
      notify: (m, k) => this.notify(m, k),
      datasetName: (id) => this.datasets.dataset(id)?.name ?? id,
      finished: (j) => this.jobFinished(j),
      showResults: (j) => void this.showResults(j),
    });
    root.append(this.layout(viewport));
    this.showStatus(null);
    this.renderResults();
    document.addEventListener("keydown", (e) => this.key(e));
    this.exposeTestHooks();
  }

  private makeClient(): AsbuiltClient {
    return new AsbuiltClient({ baseUrl: "", token: this.token });
  }

  async start(): Promise<void> {
    // A dataset named in the URL (?dataset=ds_...) opens at once, beside the
    // other start-up calls: its first points need nothing else.
    const wanted = new URLSearchParams(location.search).get("dataset");
    const opening = wanted ? this.open({ id: wanted, name: wanted }) : Promise.resolve();
    try {
      const version = await this.client.version();
      this.serverBadge.textContent = `asbuiltd ${version}`;
      this.serverBadge.classList.add("ok");
    } catch (e) {
      this.serverBadge.textContent = "server unreachable";
      this.serverBadge.classList.add("bad");
      this.error(e as Error);
      return;
    }
    await Promise.all([this.datasets.refresh(), this.jobs.refresh(), opening]);
    const d = wanted ? this.datasets.dataset(wanted) : undefined;
    if (d) {
      this.viewerTitle.textContent = d.name;
      this.view.setClassScheme(classSchemeOf(d));
      this.renderLegend();
    }
  }

  private layout(viewport: HTMLElement): HTMLElement {
    const tokenButton = h("button", { class: "btn ghost small", title: "API token" }, "Token");
    tokenButton.addEventListener("click", () => void this.askToken(""));
    const help = h("button", { class: "btn ghost small", title: "Keyboard shortcuts (?)" }, "?");
    help.addEventListener("click", helpDialog);
    const header = h("header", { class: "topbar" }, h("div", { class: "brand" }, h("span", { class: "logo" }, "◆"), h("span", {}, "AsBuilt"), h("span", { class: "brand-sub" }, "Scan to model")), h("div", { class: "topbar-right" }, this.serverBadge, tokenButton, help));
    const toolbar = this.toolbar();
    const picksPanel = new PicksPanel(this.picks, { fitPipes: () => void this.fitPipes(), measure: () => void this.measure(), bimUpdate: (d) => void this.bimUpdate(d), seedMode: (t) => this.setTool(t) });
    this.picksPanel = picksPanel;
    const left = h("aside", { class: "sidebar left" }, this.datasets.element, this.jobs.element);
    const center = h("main", { class: "center" }, h("div", { class: "viewer-head" }, this.viewerTitle, toolbar), viewport, this.statusBar);
    const right = h(
      "aside",
      { class: "sidebar right" },
      picksPanel.element,
      h("section", { class: "panel results-panel" }, h("header", { class: "panel-head" }, h("h2", {}, "Results")), this.resultsBox),
      h("section", { class: "panel grow" }, h("header", { class: "panel-head" }, h("h2", {}, "Job")), this.jobs.detail),
    );
    return h("div", { class: "app" }, header, h("div", { class: "workspace" }, left, center, right), this.toasts);
  }

  private toolbar(): HTMLElement {
    const tools: [Tool, string, string][] = [["orbit", "Orbit", "O"], ["pipe", "Pipe", "P"], ["ground", "Ground", "G"], ["component", "Component", "C"]];
    const group = h("div", { class: "seg" });
    for (const [tool, label, key] of tools) {
      const b = h("button", { class: "seg-btn", title: tool === "pipe" ? "Pick points on a pipe (P)" : `${label} (${key})`, "data-testid": `tool-${tool}` }, label, h("kbd", {}, key));
      b.addEventListener("click", () => this.setTool(tool));
      this.toolButtons.set(tool, b);
      group.append(b);
    }
    for (const [mode, label] of COLOR_MODES) this.colorSelect.append(h("option", { value: mode }, label));
    this.colorSelect.addEventListener("change", () => this.setColor(this.colorSelect.value as ColorMode));
    const frame = h("button", { class: "btn small", title: "Frame all (F)" }, "Frame");
    frame.addEventListener("click", () => this.view.frameAll());
    this.setTool("orbit");
    return h("div", { class: "toolbar" }, group, this.colorSelect, frame);
  }

  private setTool(tool: Tool): void {
    this.tool = tool;
    for (const [t, b] of this.toolButtons) b.classList.toggle("active", t === tool);
    this.viewer.picking = tool !== "orbit";
    this.viewer.renderer.domElement.style.cursor = tool === "orbit" ? "grab" : "crosshair";
  }

  private setColor(mode: ColorMode): void {
    const layer = this.view.layer;
    if (!layer) return;
    if (!layer.availableModes().includes(mode)) {
      this.notify(`This cloud has no ${mode} channel`);
      this.colorSelect.value = layer.mode;
      return;
    }
    layer.setMode(mode);
    this.colorSelect.value = mode;
    this.renderLegend();
    this.viewer.requestRender();
  }

  private async open(d: Pick<Dataset, "id" | "name"> & { provenance?: Dataset["provenance"] }): Promise<void> {
    this.datasets.select(d.id);
    this.viewport.classList.add("has-cloud");
    this.viewerTitle.textContent = d.name;
    try {
      await this.view.open(d);
      const layer = this.view.layer!;
      for (const option of Array.from(this.colorSelect.options)) option.disabled = !layer.availableModes().includes(option.value as ColorMode);
      this.colorSelect.value = layer.mode;
      this.renderResults();
      this.renderLegend();
    } catch (e) {
      this.error(e as Error);
    }
  }

  private picked(local: Vec3): void {
    const pick = { local, global: toGlobal(this.view.origin, local) };
    try {
      if (this.tool === "pipe") this.picks.addPipePick(pick);
      else if (this.tool === "ground" || this.tool === "component") {
        this.picks.setSeed(this.tool, pick);
        this.setTool(this.tool === "ground" && !this.picks.seed("component") ? "component" : "orbit");
      }
    } catch (e) {
      this.notify((e as Error).message, "error");
    }
  }

  private currentDataset(): string | null {
    return this.view.status?.datasetId ?? null;
  }

  private async fitPipes(): Promise<void> {
    const id = this.currentDataset();
    if (!id) return this.notify("Open a point cloud first", "error");
    try {
      const job = await this.client.submitFitPipes(id, this.picks.fitPipesObjects(), `fit ${this.picks.objects.length} pipe(s)`);
      this.notify(`Submitted fit_pipes (${job.id})`);
      this.jobs.add(job);
    } catch (e) {
      this.error(e as Error);
    }
  }

  private async measure(): Promise<void> {
    const id = this.currentDataset();
    if (!id) return this.notify("Open a point cloud first", "error");
    try {
      const { ground, component } = this.picks.measureSeeds();
      const job = await this.client.submitMeasure(id, ground, component, "measure");
      this.notify(`Submitted measure (${job.id})`);
      this.jobs.add(job);
    } catch (e) {
      this.error(e as Error);
    }
  }

  private async bimUpdate(designId: string | null): Promise<void> {
    const id = this.currentDataset();
    if (!id) return this.notify("Open the scan first", "error");
    if (!designId) return this.notify("Upload a design model (IFC) first", "error");
    try {
      const job = await this.client.submitBimUpdate(id, designId, "bim update");
      this.notify(`Submitted bim_update (${job.id})`);
      this.jobs.add(job);
    } catch (e) {
      this.error(e as Error);
    }
  }

  private jobFinished(job: Job): void {
    const label = job.state === JobState.SUCCEEDED ? "succeeded" : job.state === JobState.FAILED ? `failed: ${job.error?.reason ?? ""}` : "was cancelled";
    this.notify(`Job ${job.id} ${label}`, job.state === JobState.FAILED ? "error" : "info");
    if (job.state === JobState.SUCCEEDED && job.id === this.jobs.selectedId) void this.showResults(job, true);
    void this.datasets.refresh();
  }

  private async showResults(job: Job, frame = false): Promise<void> {
    const current = this.currentDataset();
    // bim_update's components also go over its own classes.ply (design frame).
    const ownOutput = current !== null && this.datasets.dataset(current)?.provenance?.jobId === job.id;
    if (inputDataset(job) !== current && !(job.type === JobType.BIM_UPDATE && ownOutput)) return;
    try {
      if (job.type === JobType.FIT_PIPES) await this.view.showFitResults(job);
      else if (job.type === JobType.MEASURE) await this.view.showMeasureResults(job);
      else if (job.type === JobType.BIM_UPDATE) await this.view.showBimResults(job, inputDataset(job) === current ? "scan" : "design");
      else return;
      if (frame) this.view.frameResults();
      this.renderResults();
      this.renderLegend();
    } catch (e) {
      this.error(e as Error);
    }
  }

  // A component chosen in the viewer or the table (null: none); from the
  // table the camera also goes to it.
  private selectComponent(guid: string | null, focus: boolean): void {
    const c = this.view.selectComponent(guid);
    if (c && focus) this.view.focusComponent(c);
    this.renderResults();
  }

  // Colour keys over the viewport: the classes in class mode, the deviation
  // bands while bim_update results are drawn.
  private renderLegend(): void {
    clear(this.legend);
    const layer = this.view.layer;
    const item = (css: string, text: string, extra = "") => h("div", { class: "legend-item" }, h("span", { class: `legend-swatch${extra}`, style: `background:${css};border-color:${css}` }), text);
    if (layer && layer.mode === "class") {
      const box = h("div", { class: "legend-box", "data-testid": "class-legend" }, h("div", { class: "legend-title" }, layer.classScheme === "mep" ? "Scan classes" : "Classes"));
      for (const e of classLegend(layer.classScheme)) box.append(item(e.css, e.name));
      this.legend.append(box);
    }
    if (this.view.results?.bim) {
      const box = h("div", { class: "legend-box", "data-testid": "deviation-legend" }, h("div", { class: "legend-title" }, "Deviation"));
      for (const b of DEVIATION_BANDS) box.append(item(hexCss(b.color), b.label));
      box.append(item(hexCss(MISSING_COLOR), "missing (design)", " wire"), item(hexCss(EXTRA_COLOR), "extra (not in design)"));
      this.legend.append(box);
    }
    this.legend.style.display = this.legend.childElementCount ? "" : "none";
  }

  private renderResults(): void {
    const scrolled = this.resultsBox.querySelector(".bim-table-wrap")?.scrollTop ?? 0;
    clear(this.resultsBox);
    const r = this.view.results;
    this.resultsBox.classList.toggle("bim", !!r?.bim);
    if (!r) {
      this.resultsBox.append(h("div", { class: "empty" }, "Fitted pipes appear here and on the points when a job finishes."));
      return;
    }
    if (r.bim) {
      this.renderBimResults(r.bim.report.components, r.bim.report.summary, r.bim.selected, r.jobId);
      // Keep the table where it was, but bring the selected row into it
      // (scrolling only the table: the counts and the card stay in view).
      const wrap = this.resultsBox.querySelector<HTMLElement>(".bim-table-wrap");
      const row = wrap?.querySelector<HTMLElement>("tr.selected");
      if (wrap) {
        wrap.scrollTop = scrolled;
        if (row && (row.offsetTop < wrap.scrollTop || row.offsetTop + row.offsetHeight > wrap.scrollTop + wrap.clientHeight)) {
          wrap.scrollTop = row.offsetTop - wrap.clientHeight / 2;
        }
      }
      return;
    }
    if (r.dimensions.length || r.edges) {
      const dims = h("table", { class: "result-table" }, h("tr", {}, h("th", {}, "Dimension"), h("th", {}, "Measured")));
      for (const d of r.dimensions) dims.append(h("tr", { "data-testid": "dimension-row" }, h("td", {}, d.name), h("td", { class: "mono" }, d.text)));
      this.resultsBox.append(dims, h("div", { class: "row-dim" }, `${r.edges} edges drawn`), h("div", { class: "id" }, `from ${r.jobId}`));
      return;
    }
    const table = h("table", { class: "result-table" }, h("tr", {}, h("th", {}, "Object"), h("th", {}, "Size"), h("th", {}, "OD fit")));
    for (const p of r.pipes) {
      const refused = p.verdict.startsWith("refused");
      table.append(
        h("tr", { class: refused ? "refused" : "", "data-testid": "result-row", "data-id": p.id, "data-size": p.size ?? "" }, h("td", {}, p.id), h("td", {}, refused ? p.verdict : (p.size ?? "unsnapped")), h("td", { class: "mono" }, p.radius !== null ? fmt.millimetres(2 * p.radius) : "—")),
      );
    }
    this.resultsBox.append(table, h("div", { class: "id" }, `from ${r.jobId}`));
  }

  // bim_update: the counts, the selected component (design vs as built),
  // and every component in a table sortable by deviation (or status, type).
  private renderBimResults(components: BimComponent[], summary: { confirmed: number; corrected: number; missing: number; extra: number; meanDeviation: number | null; maxDeviation: number | null }, selected: string | null, jobId: string): void {
    const counts = h("div", { class: "bim-counts" });
    for (const k of ["confirmed", "corrected", "missing", "extra"] as const) counts.append(h("span", { class: `bim-status ${k}`, "data-testid": `bim-count-${k}` }, `${summary[k]} ${k}`));
    this.resultsBox.append(counts, h("div", { class: "row-dim" }, `mean ${deviationText(summary.meanDeviation)} · max ${deviationText(summary.maxDeviation)}`));
    const chosen = components.find((c) => c.guid === selected);
    if (chosen) this.resultsBox.append(this.componentCard(chosen));
    const head = (key: BimSortKey, label: string) => {
      const active = this.bimSort.key === key;
      const th = h("th", { class: `sortable${active ? " active" : ""}`, "data-testid": `sort-${key}`, title: "Sort" }, label, active ? (this.bimSort.descending ? " ▾" : " ▴") : "");
      th.addEventListener("click", () => {
        this.bimSort = { key, descending: active ? !this.bimSort.descending : key === "deviation" };
        this.renderResults();
      });
      return th;
    };
    const table = h("table", { class: "result-table bim-table" }, h("tr", {}, head("guid", "Component"), head("type", "Type"), head("status", "Status"), head("deviation", "Dev. mm")));
    for (const c of sortComponents(components, this.bimSort.key, this.bimSort.descending)) {
      const row = h("tr", { class: c.guid === selected ? "selected" : "", "data-testid": "bim-row", "data-guid": c.guid, "data-status": c.status, "data-deviation": c.deviation ?? "" },
        h("td", { class: "ellipsis", title: c.guid }, c.name || c.guid), h("td", {}, typeLabel(c)), h("td", {}, h("span", { class: `bim-status ${c.status}` }, c.status)), h("td", { class: "mono num" }, deviationMm(c.deviation)));
      row.addEventListener("click", () => this.selectComponent(c.guid === selected ? null : c.guid, c.guid !== selected));
      table.append(row);
    }
    this.resultsBox.append(h("div", { class: "bim-table-wrap" }, table), h("div", { class: "id" }, `from ${jobId}`));
  }

  private componentCard(c: BimComponent): HTMLElement {
    // "DESIGN 1.400 m · 120 × 240 mm" then the axis (or centre), global.
    const lines = (title: string, text: string[]) =>
      h("div", { class: "card-geom" }, h("div", {}, h("span", { class: "card-label" }, title), " ", text[text.length - 1]), ...text.slice(0, -1).map((t) => h("div", { class: "mono" }, t)));
    const flags = [c.inferred ? "position inferred from neighbours" : "", c.sizeDiffers ? "size differs from design" : "", c.corrections ? `${c.corrections} correction(s) from design priors` : ""].filter(Boolean);
    return h("div", { class: "component-card", "data-testid": "component-card" },
      h("div", { class: "card-head" }, h("b", {}, c.name || typeLabel(c)), h("span", { class: `bim-status ${c.status}` }, c.status)),
      h("div", { class: "mono id", "data-testid": "component-guid" }, c.guid),
      h("div", {}, `${typeLabel(c)} · deviation `, h("b", { "data-testid": "component-deviation" }, deviationText(c.deviation)), c.confidence !== null && c.status !== "missing" && c.status !== "extra" ? ` · match ${(c.confidence * 100).toFixed(0)} %` : ""),
      lines("Design", geometryLines(c.design)),
      lines("As built", geometryLines(c.asBuilt)),
      flags.length ? h("div", { class: "row-dim" }, flags.join(" · ")) : null,
    );
  }

  private showStatus(s: ViewStatus | null): void {
    clear(this.statusBar);
    if (!s) {
      this.statusBar.append(h("span", {}, "Open a point cloud from the list on the left."));
      return;
    }
    const o = this.view.origin;
    this.statusBar.append(
      h("span", {}, h("b", {}, fmt.count(s.loadedPoints)), ` of ${fmt.count(s.totalPoints)} points`),
      h("span", {}, `${s.loadedTiles} / ${s.tiles} tiles${s.budgetCapped ? " · capped: slow renderer" : ""}`),
      h("span", { "data-testid": "view-state" }, s.firstPointsMs !== null ? `first points ${(s.firstPointsMs / 1000).toFixed(2)} s${s.builtNow ? " (view built)" : ""}` : s.waitingForView ? "the server is preparing this cloud's view (once per upload, ~1 s per million points)…" : "loading view…"),
      h("span", { class: "mono" }, `origin ${o.map((v) => v.toFixed(3)).join(", ")}`),
    );
  }

  notify(message: string, kind: "error" | "info" = "info"): void {
    const toast = h("div", { class: `toast ${kind}`, "data-testid": `toast-${kind}` }, message);
    this.toasts.append(toast);
    setTimeout(() => toast.remove(), kind === "error" ? 9000 : 4000);
  }

  private error(e: Error): void {
    const api = e as ApiError;
    if (api.unauthenticated) {
      void this.askToken(api.message);
      return;
    }
    this.notify(e.message, "error");
  }

  private async askToken(reason: string): Promise<void> {
    const token = await tokenDialog(this.token, reason);
    if (token === null) return;
    this.token = token;
    if (token) localStorage.setItem(TOKEN_KEY, token);
    else localStorage.removeItem(TOKEN_KEY);
    this.client = this.makeClient();
    this.datasets.setClient(this.client);
    this.jobs.setClient(this.client);
    this.view.setClient(this.client);
    await this.start();
  }

  private key(e: KeyboardEvent): void {
    const target = e.target as HTMLElement;
    if (target.closest("input, select, textarea, .modal")) return;
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const k = e.key;
    const actions: Record<string, () => void> = {
      o: () => this.setTool("orbit"),
      p: () => this.setTool("pipe"),
      g: () => this.setTool("ground"),
      c: () => this.setTool("component"),
      n: () => void this.picks.newObject(),
      f: () => this.view.frameAll(),
      u: () => this.datasets.chooseFiles(),
      m: () => void this.measure(),
      b: () => void this.bimUpdate(this.picksPanel?.designId ?? null),
      Enter: () => void this.fitPipes(),
      Backspace: () => this.picks.undo(),
      Escape: () => this.setTool("orbit"),
      "?": helpDialog,
      "+": () => this.pointSize(1),
      "=": () => this.pointSize(1),
      "-": () => this.pointSize(-1),
    };
    const mode = COLOR_MODES[Number(k) - 1];
    const action = actions[k.length === 1 ? k.toLowerCase() : k] ?? actions[k] ?? (mode ? () => this.setColor(mode[0]) : undefined);
    if (!action) return;
    e.preventDefault();
    action();
  }

  private pointSize(step: number): void {
    const layer = this.view.layer;
    if (!layer) return;
    layer.pointSize = Math.min(12, Math.max(1, layer.pointSize + step * 0.5));
    this.viewer.requestRender();
  }

  // For tests and benchmarks: read state, and project world points to the
  // page so a test can click where a known point is drawn (the click itself
  // goes through the real pointer handling and picking).
  private exposeTestHooks(): void {
    (window as unknown as { __asbuilt: unknown }).__asbuilt = {
      status: () => this.view.status && { ...this.view.status, loadedPoints: this.view.loader?.loadedPoints ?? 0, loadedTiles: this.view.loader?.loaded.size ?? 0 },
      results: () => this.view.results && { ...this.view.results, bim: undefined, components: this.view.results.bim?.report.components.length ?? 0, selected: this.view.results.bim?.selected ?? null, cylinders: this.viewer.cylinderCount, solids: this.viewer.solidCount },
      // Draws a bim_update report.json as a finished job's would be (the
      // end-to-end test has no bim_update job on its rack scan).
      showBimReport: (text: string, frame: BimFrame) => {
        this.view.drawBimReport(parseBimReport(text), "report.json", frame);
        this.view.frameResults();
        this.renderResults();
        this.renderLegend();
      },
      frameResults: () => this.view.frameResults(),
      // Where a drawn bim_update component is on the page (a test clicks there).
      componentOnPage: (guid: string) => {
        const s = this.viewer.solidClickPoint(guid);
        if (!s) return null;
        const rect = this.viewer.renderer.domElement.getBoundingClientRect();
        return { x: rect.left + s.x, y: rect.top + s.y };
      },
      picks: () => this.picks.objects.map((o) => ({ id: o.id, picks: o.picks.map((p) => p.global) })),
      origin: () => this.view.origin,
      projectGlobal: (g: Vec3) => {
        const s = this.viewer.project(this.view.toLocal(g));
        if (!s) return null;
        const rect = this.viewer.renderer.domElement.getBoundingClientRect();
        return { x: rect.left + s.x, y: rect.top + s.y };
      },
      pickAtGlobal: (g: Vec3) => {
        const s = this.viewer.project(this.view.toLocal(g));
        const hit = s && this.viewer.pickAt(s.x, s.y);
        return hit ? toGlobal(this.view.origin, hit.local) : null;
      },
      // Where a click lands on a point of segment `objectId` near `near`
      // (global): the first candidate the viewer's own picking resolves to
      // that segment, as page coordinates; null when none is pickable.
      clickableOn: (objectId: number, near: Vec3, radius: number) => {
        const layer = this.view.layer;
        if (!layer) return null;
        const rect = this.viewer.renderer.domElement.getBoundingClientRect();
        for (const local of layer.pointsOfObject(objectId, this.view.toLocal(near), radius, 40)) {
          const s = this.viewer.project(local);
          if (!s || s.x < 0 || s.y < 0 || s.x > rect.width || s.y > rect.height) continue;
          const hit = this.viewer.pickAt(s.x, s.y);
          if (hit && layer.objectIdAt(hit.layer, hit.index) === objectId) return { x: rect.left + s.x, y: rect.top + s.y };
        }
        return null;
      },
      setView: (position: Vec3, target: Vec3) => this.viewer.setView(this.view.toLocal(position), this.view.toLocal(target)),
      jobState: (id: string) => this.jobs.job(id)?.state,
    };
  }
}
