// One open dataset in the viewer: its LOD view streamed into a PointLayer,
// the pick markers, and a finished job's results drawn over the points.
import type { AsbuiltClient, Vec3 } from "../api/client";
import type { Dataset } from "../gen/asbuilt/v1/datasets";
import type { Job } from "../gen/asbuilt/v1/jobs";
import { LodLoader, type TilePart } from "../viewer/lod_loader";
import { PointLayer } from "../viewer/point_layer";
import type { Viewer } from "../viewer/viewer";
import type { PickGroups } from "../picks/pick_groups";
import { isRefused, parseFitReport, sizeLabel, type PipeResult } from "../results/fit_report";
import { dimensionText, parseMeasureReport } from "../results/measure_report";
import { applyTransform, deviationText, invertRigid, parseBimReport, typeLabel, type BimComponent, type BimReport } from "../results/bim_report";
import { componentCentre, componentSolid } from "../results/bim_solids";
import { classSchemeOf, type ClassScheme } from "../viewer/colors";
import { escapeHtml } from "./dom";
import { objectColor } from "./picks_panel";

export interface ViewStatus {
  datasetId: string;
  name: string;
  totalPoints: number;
  loadedPoints: number;
  tiles: number;
  loadedTiles: number;
  openedAt: number;       // performance.now() when open() was called
  firstPointsMs: number | null;  // from open() to the first frame with points
  indexMs: number | null;
  builtNow: boolean;
  budgetCapped: boolean;  // the renderer was too slow for more points
  waitingForView: boolean;  // the index is slow in coming: the server is still building the view
}

// An index that takes longer than this is being built (an upload that just
// finished): the status bar says so instead of a bare "loading".
const SLOW_INDEX_MS = 1500;

const SLOW_FRAME_MS = 400;
const MIN_CAPPED_POINTS = 250_000;

export interface DrawnResult {
  jobId: string;
  pipes: { id: string; size: string | null; radius: number | null; verdict: string }[];
  dimensions: { name: string; text: string }[];
  edges: number;
  bim?: { report: BimReport; frame: BimFrame; selected: string | null };
}

// Where bim_update's design-frame geometry is drawn: over the scan it
// registered (through the inverse of scan_to_design), or over its own
// classes.ply, which is in the design's frame already.
export type BimFrame = "scan" | "design";

export class ViewController {
  loader: LodLoader | null = null;
  layer: PointLayer | null = null;
  status: ViewStatus | null = null;
  results: DrawnResult | null = null;
  private updateTimer = 0;
  onStatus: (s: ViewStatus) => void = () => {};
  onError: (e: Error) => void = () => {};
  private firstPending = false;
  private shownPipes: PipeResult[] = [];
  private measuredPoints: Vec3[] = [];

  constructor(
    private client: AsbuiltClient,
    readonly viewer: Viewer,
    private readonly picks: PickGroups,
  ) {
    viewer.onCameraChange = () => this.scheduleUpdate();
    viewer.onRender = () => this.rendered();
    picks.onChange(() => this.drawPicks());
  }

  setClient(client: AsbuiltClient): void {
    this.client = client;
  }

  get origin(): Vec3 {
    return this.loader?.index ? this.loader.origin : [0, 0, 0];
  }

  async open(dataset: Pick<Dataset, "id" | "name"> & { provenance?: Dataset["provenance"] }): Promise<void> {
    this.close();
    this.status = { datasetId: dataset.id, name: dataset.name, totalPoints: 0, loadedPoints: 0, tiles: 0, loadedTiles: 0, openedAt: performance.now(), firstPointsMs: null, indexMs: null, builtNow: false, budgetCapped: false, waitingForView: false };
    this.onStatus(this.status);
    const status = this.status;
    setTimeout(() => {
      if (this.status !== status || status.indexMs !== null) return;
      status.waitingForView = true;
      this.onStatus(status);
    }, SLOW_INDEX_MS);
    const loader = new LodLoader(this.client, dataset.id, { addTilePart: (p) => this.addPart(p) });
    this.loader = loader;
    loader.onError = (e) => this.onError(e as Error);
    loader.onIdle = () => this.publish();
    const index = await loader.open();
    if (this.loader !== loader) return;
    const origin = loader.origin;
    const b = index.bounds!;
    const min: Vec3 = [b.min!.x - origin[0], b.min!.y - origin[1], b.min!.z - origin[2]];
    const max: Vec3 = [b.max!.x - origin[0], b.max!.y - origin[1], b.max!.z - origin[2]];
    this.layer = new PointLayer([min[2], max[2]], index.channels);
    this.layer.setClassScheme(classSchemeOf(dataset));
    this.viewer.setLayer(this.layer);
    this.viewer.frame(min, max);
    Object.assign(this.status, { totalPoints: index.pointCount, tiles: index.tiles.length, indexMs: performance.now() - this.status.openedAt, builtNow: index.builtNow, waitingForView: false });
    this.publish();
    this.drawPicks();
    void loader.update(this.viewer.cameraView());
  }

  close(): void {
    this.loader?.dispose();
    this.loader = null;
    this.viewer.setLayer(null);
    this.layer = null;
    this.status = null;
    this.results = null;
    this.shownPipes = [];
    this.measuredPoints = [];
    this.viewer.clearResults();
    this.picks.clear();
  }

  // The palette of the class mode, once the dataset's provenance is known.
  setClassScheme(scheme: ClassScheme): void {
    this.layer?.setClassScheme(scheme);
    this.viewer.requestRender();
  }

  frameAll(): void {
    const index = this.loader?.index;
    if (!index) return;
    const o = this.origin;
    const b = index.bounds!;
    this.viewer.frame([b.min!.x - o[0], b.min!.y - o[1], b.min!.z - o[2]], [b.max!.x - o[0], b.max!.y - o[1], b.max!.z - o[2]]);
  }

  private addPart(part: TilePart): void {
    if (!this.layer || !this.status) return;
    this.layer.addTilePart(part);
    if (this.status.firstPointsMs === null) this.firstPending = true;
    this.viewer.requestRender();
  }

  private rendered(): void {
    // Frames held back over 400 ms: stop adding points (the budget becomes
    // what is loaded), so orbiting stays usable on a slow renderer.
    const loader = this.loader;
    if (loader && this.viewer.frameDelayMs > SLOW_FRAME_MS && loader.loadedPoints >= MIN_CAPPED_POINTS && loader.budgetPoints > loader.loadedPoints) {
      loader.capBudget(loader.loadedPoints);
      if (this.status) this.status.budgetCapped = true;
      this.publish();
    }
    if (this.firstPending && this.status && this.status.firstPointsMs === null) {
      this.firstPending = false;
      this.status.firstPointsMs = performance.now() - this.status.openedAt;
      this.publish();
    }
  }

  private publish(): void {
    if (!this.status || !this.loader) return;
    this.status.loadedPoints = this.loader.loadedPoints;
    this.status.loadedTiles = this.loader.loaded.size;
    this.onStatus(this.status);
  }

  private scheduleUpdate(): void {
    if (!this.loader?.index) return;
    clearTimeout(this.updateTimer);
    this.updateTimer = window.setTimeout(() => {
      if (this.loader) void this.loader.update(this.viewer.cameraView()).then(() => this.publish());
    }, 150);
  }

  toLocal(g: Vec3): Vec3 {
    const o = this.origin;
    return [g[0] - o[0], g[1] - o[1], g[2] - o[2]];
  }

  drawPicks(): void {
    const markers: { local: Vec3; color: number; label?: string }[] = [];
    for (const o of this.picks.objects) {
      o.picks.forEach((p, i) => markers.push({ local: p.local, color: objectColor(o.id), label: i === 0 ? escapeHtml(o.id) : undefined }));
    }
    const ground = this.picks.seed("ground");
    const component = this.picks.seed("component");
    if (ground) markers.push({ local: ground.local, color: 0x8ce99a, label: "ground" });
    if (component) markers.push({ local: component.local, color: 0xffa8a8, label: "component" });
    this.viewer.setMarkers(markers);
  }

  // Draws a finished fit_pipes job's cylinders (nominal size labels) and its
  // refused picks (with the reason).
  async showFitResults(job: Job): Promise<void> {
    const report = job.artifacts.find((a) => a.name === "report.json");
    if (!report) return;
    const bytes = await this.client.downloadArtifact(job.id, "report.json");
    const pipes = parseFitReport(new TextDecoder().decode(bytes));
    this.viewer.clearResults();
    this.measuredPoints = [];
    for (const p of pipes) this.drawPipe(p);
    this.shownPipes = pipes;
    this.results = {
      jobId: job.id,
      pipes: pipes.map((p) => ({ id: p.id, size: p.nominal?.size ?? null, radius: p.radius, verdict: p.verdict })),
      dimensions: [],
      edges: 0,
    };
  }

  // Draws a finished measure job's wireframe: each edge with its length
  // (dashed and marked "≥" when an end is not a corner).
  async showMeasureResults(job: Job): Promise<void> {
    if (!job.artifacts.some((a) => a.name === "report.json")) return;
    const bytes = await this.client.downloadArtifact(job.id, "report.json");
    const m = parseMeasureReport(new TextDecoder().decode(bytes));
    this.viewer.clearResults();
    this.shownPipes = [];
    const points: Vec3[] = [];
    for (const e of m.edges) {
      const a = this.toLocal(e.start), b = this.toLocal(e.end);
      this.viewer.addEdge(a, b, 0x74c0fc, e.open);
      points.push(a, b);
      const mid: Vec3 = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
      this.viewer.addLabel(mid, `${e.open ? "≥ " : ""}${escapeHtml(dimensionText(e.length, "m", e.uncertainty))}`, "result-label dimension");
    }
    this.measuredPoints = points;
    this.results = {
      jobId: job.id,
      pipes: [],
      dimensions: m.dimensions.map((d) => ({ name: d.name, text: dimensionText(d.value, d.unit, d.uncertainty) })),
      edges: m.edges.length,
    };
  }

  // Draws a finished bim_update job's components over the cloud, coloured
  // by deviation (missing ones as grey wireframes at their design place,
  // extra ones magenta); a click on one selects it (selectComponent).
  async showBimResults(job: Job, frame: BimFrame): Promise<void> {
    if (!job.artifacts.some((a) => a.name === "report.json")) return;
    const bytes = await this.client.downloadArtifact(job.id, "report.json");
    this.drawBimReport(parseBimReport(new TextDecoder().decode(bytes)), job.id, frame);
  }

  drawBimReport(report: BimReport, jobId: string, frame: BimFrame): void {
    this.viewer.clearResults();
    this.shownPipes = [];
    const toLocal = this.bimToLocal(report, frame);
    const points: Vec3[] = [];
    for (const c of report.components) {
      const d = componentSolid(c, toLocal);
      this.viewer.addSolid(c.guid, d.solid, d.color, d.wireframe);
      points.push(componentCentre(c, toLocal));
    }
    this.measuredPoints = points;
    this.results = { jobId, pipes: [], dimensions: [], edges: 0, bim: { report, frame, selected: null } };
  }

  private bimToLocal(report: BimReport, frame: BimFrame): (design: Vec3) => Vec3 {
    const designToScan = frame === "scan" ? invertRigid(report.scanToDesign) : null;
    return (g: Vec3) => this.toLocal(designToScan ? applyTransform(designToScan, g) : g);
  }

  // Selects one drawn component (null: none): highlighted, labelled with
  // its guid, status and deviation.
  selectComponent(guid: string | null): BimComponent | null {
    const bim = this.results?.bim;
    if (!bim) return null;
    const c = guid ? bim.report.components.find((k) => k.guid === guid) ?? null : null;
    bim.selected = c?.guid ?? null;
    this.viewer.highlightSolid(bim.selected);
    this.viewer.clearLabels("bim-label");
    if (c) {
      const at = componentCentre(c, this.bimToLocal(bim.report, bim.frame));
      const status = `<span class="bim-status ${c.status}">${c.status}</span>`;
      this.viewer.addLabel(at, `<b>${escapeHtml(c.name || c.guid)}</b> ${escapeHtml(typeLabel(c))} ${status} ${escapeHtml(deviationText(c.deviation))}`, "result-label bim-label");
    }
    return c;
  }

  // Brings one component into view (2 m around it).
  focusComponent(c: BimComponent): void {
    const bim = this.results?.bim;
    if (!bim) return;
    const m = componentCentre(c, this.bimToLocal(bim.report, bim.frame));
    this.viewer.frame([m[0] - 1, m[1] - 1, m[2] - 1], [m[0] + 1, m[1] + 1, m[2] + 1]);
  }

  // Frames the fitted cylinders (and refused picks) of the shown results.
  frameResults(): void {
    const points: Vec3[] = [...this.measuredPoints];
    for (const p of this.shownPipes) {
      for (const s of p.segments) points.push(this.toLocal(s.start), this.toLocal(s.end));
      for (const q of p.picks) points.push(this.toLocal(q));
    }
    if (points.length === 0) return;
    const min: Vec3 = [Infinity, Infinity, Infinity];
    const max: Vec3 = [-Infinity, -Infinity, -Infinity];
    for (const q of points) for (let a = 0; a < 3; a++) (min[a] = Math.min(min[a], q[a] - 0.3)), (max[a] = Math.max(max[a], q[a] + 0.3));
    this.viewer.frame(min, max);
  }

  private drawPipe(p: PipeResult): void {
    const color = objectColor(p.id);
    if (isRefused(p) || p.radius === null) {
      const at = p.picks[0];
      if (at) this.viewer.addLabel(this.toLocal(at), `<b>${escapeHtml(p.id)}</b> ${escapeHtml(p.verdict)}`, "result-label refused");
      return;
    }
    for (const s of p.segments) this.viewer.addCylinder(this.toLocal(s.start), this.toLocal(s.end), p.radius, color);
    const first = p.segments[0];
    if (first) {
      const mid: Vec3 = [(first.start[0] + first.end[0]) / 2, (first.start[1] + first.end[1]) / 2, (first.start[2] + first.end[2]) / 2 + p.radius];
      const flagged = p.verdict.startsWith("flagged") ? ` <span class="flag">${escapeHtml(p.verdict)}</span>` : "";
      this.viewer.addLabel(this.toLocal(mid), `<b>${escapeHtml(p.id)}</b> ${escapeHtml(sizeLabel(p))}${flagged}`, "result-label");
    }
  }
}
